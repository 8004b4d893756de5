#include "bulk/soft/soft_engine.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

namespace stickslip::bulk {

using contact::ContactKind;
using contact::EndRule;

// ---------------------------------------------------------------------------------------------
// Set-up

SoftEngine::SoftEngine(const Scene& scene, const Particles* initial) : scene_(scene) {
  pair_c_ = scene_.coefficients(ContactKind::pair);
  wall_c_ = scene_.coefficients(ContactKind::wall);
  const double d = scene_.law.diameter;
  search_.base_length = scene_.base_length;
  search_.skin = scene_.skin;
  search_.cutoff = d + scene_.skin;
  search_.columns = static_cast<int>(std::floor(scene_.base_length / search_.cutoff));
  if (!initial) return;  // filled by read_state
  state_ = *initial;
  n_ = state_.size();
  const double m = scene_.law.mass;
  f_.assign(n_, Vec3{0, 0, -m * scene_.gravity});  // the lattice has no contacts at t = 0
  torque_.assign(n_, Vec3{});
  wall_history_.assign(n_, Vec3{});
  top_history_.assign(n_, Vec3{});
  wall_touch_.assign(n_, kApart);
  top_touch_.assign(n_, kApart);
  wall_record_.assign(n_, -1);
  top_record_.assign(n_, -1);
  rebuild_neighbors();
}

StageGrid SoftEngine::grid(int stage) const {
  const Stage& st = scene_.stages[stage];
  const double dt = scene_.dt(st);
  StageGrid g;
  g.quantum = dt;
  g.quanta = std::llround(st.duration / dt);
  g.sample_every = std::max(1L, std::lround(scene_.sample_interval / dt));
  g.max_chunk = 2000;
  return g;
}

namespace {
std::string blow_up_cause(const Scene& s) {
  return fmt::format("; likely cause: the step is too large for k_n = {:g} (steps_per_tc too small) or k_n is too "
                     "small for these impact speeds (overlap ~ v_n/omega_0)",
                     s.law.k_n);
}
}  // namespace

void SoftEngine::report_deep_overlap() const {
  const std::string other = deep_overlap_j_ >= 0            ? "particle " + std::to_string(deep_overlap_j_)
                            : deep_overlap_j_ == kBottomWall ? std::string("the bottom wall")
                                                             : std::string("the top wall");
  throw BlowUp(fmt::format("the bed blew up at t = {:.9g}: particle {} overlaps {} by {:.4g} d (more than {:g} d){}",
                           deep_overlap_t_, deep_overlap_i_, other, deep_overlap_ / scene_.law.diameter,
                           kMaxOverlapFraction, blow_up_cause(scene_)));
}

void SoftEngine::check_overlaps(double t) {
  const double d = scene_.law.diameter, R = 0.5 * d, deep = kMaxOverlapFraction * d;
  for (std::size_t e = 0; e < pairs_.size(); ++e) {
    const double r = norm(x_[pairs_.owner[e]] - x_[pairs_.partner[e]] + pairs_.shift[e]);
    if (d - r > deep) note_overlap(pairs_.owner[e], pairs_.partner[e], d - r, t);
  }
  const double z_wall = scene_.wall_position(t);
  for (int i : wall_candidates_)
    if (R - (x_[i].z - z_wall) > deep) note_overlap(i, kBottomWall, R - (x_[i].z - z_wall), t);
  if (deep_overlap_i_ >= 0) report_deep_overlap();
}

void SoftEngine::check_positions(double t) const {
  const double d = scene_.law.diameter;
  const double z_lo = scene_.wall_min() - d, z_hi = scene_.top_wall_height + d;
  for (int i = 0; i < n_; ++i) {
    const Vec3& x = x_[i];
    if (std::isfinite(x.x) && std::isfinite(x.y) && x.z >= z_lo && x.z <= z_hi) continue;
    throw BlowUp(fmt::format("the bed blew up at t = {:.9g}: particle {} is at ({:g}, {:g}, {:g}), {}{}", t, i, x.x, x.y,
                             x.z,
                             std::isfinite(x.x + x.y + x.z) ? "outside the box between the walls" : "not a finite position",
                             blow_up_cause(scene_)));
  }
}

void SoftEngine::rebuild_neighbors() {
  wrap_periodic(x_, scene_.base_length);
  search_.build(x_, pairs_, scratch_);
  std::swap(pairs_, scratch_);
  x_build_ = x_;
  ++builds_;
  // A particle can touch the bottom wall before the next build only if it is within skin/2 of
  // the wall's highest position now; likewise for the top wall.
  const double R = 0.5 * scene_.law.diameter, half_skin = 0.5 * scene_.skin;
  wall_candidates_.clear();
  double top = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < n_; ++i) {
    if (x_[i].z - R - half_skin < scene_.wall_max()) wall_candidates_.push_back(i);
    top = std::max(top, x_[i].z);
  }
  top_wall_active_ = top + R + half_skin > scene_.top_wall_height;
}

// ---------------------------------------------------------------------------------------------
// Contact records (sampling stages only)

int SoftEngine::open_contact(int i, int j, const Vec3& normal, const collision::BodyState& pre, const Vec3& slip,
                             double t_start) {
  int id;
  if (!free_active_.empty()) {
    id = free_active_.back();
    free_active_.pop_back();
  } else {
    id = static_cast<int>(active_.size());
    active_.emplace_back();
  }
  ActiveContact& a = active_[id];
  a = begin_contact(i, j, normal, pre, slip, t_start);
  a.in_use = true;
  active_list_.push_back(id);
  opened_.push_back(id);  // checked for overlaps at the end of the step (mark_overlapping_contacts)
  return id;
}

// Binary: no other contact of i or j exerts force while this one does. Run at the end of a step,
// after the contacts that ended in it (last force a step ago) are closed, for the contacts that
// began in it (first force now): a contact beginning on the step another of the same particle
// ends does not overlap it.
void SoftEngine::mark_overlapping_contacts() {
  for (int id : opened_) {
    ContactRecord& a = active_[id].rec;
    for (int other : active_list_) {
      if (other == id) continue;
      ContactRecord& o = active_[other].rec;
      const bool shares = o.i == a.i || o.i == a.j || (o.j >= 0 && (o.j == a.i || o.j == a.j));
      if (shares) {
        o.binary = false;
        a.binary = false;
      }
    }
  }
  opened_.clear();
}

void SoftEngine::close_contact(int id, const collision::BodyState& post, double t_end, ContactLog& log) {
  ActiveContact& a = active_[id];
  a.rec.post = post;
  a.rec.t_end = t_end;
  if (log.count_ended()) {
    finish_contact(a, scene_);
    log.keep(a.rec);
  }
  a.in_use = false;
  a.phases.clear();
  free_active_.push_back(id);
  active_list_.erase(std::find(active_list_.begin(), active_list_.end(), id));
}

// ---------------------------------------------------------------------------------------------
// The time step

namespace {
// v += k f (twice if Final: the previous step's second half-kick, then this step's first),
// f = 0, x += dt v — over flat arrays of 3N doubles, restrict so that it vectorises.
// Built for AVX2 and the baseline, chosen at load time (the same IEEE operations: bitwise the same
// results on either path).
#define STICKSLIP_CLONES __attribute__((target_clones("avx2", "default")))
template <bool Final>
void kick_and_drift_impl(int n3, double kick, double dt, double* __restrict v, double* __restrict x,
                    double* __restrict f) {
  for (int k = 0; k < n3; ++k) {
    double vk = v[k];
    if constexpr (Final) vk += kick * f[k];
    vk += kick * f[k];
    v[k] = vk;
    f[k] = 0.0;
    x[k] += dt * vk;
  }
}
STICKSLIP_CLONES void kick_and_drift_first(int n3, double kick, double dt, double* __restrict v,
                                           double* __restrict x, double* __restrict f) {
  kick_and_drift_impl<false>(n3, kick, dt, v, x, f);
}
STICKSLIP_CLONES void kick_and_drift_final(int n3, double kick, double dt, double* __restrict v,
                                           double* __restrict x, double* __restrict f) {
  kick_and_drift_impl<true>(n3, kick, dt, v, x, f);
}
template <bool Final>
void kick_and_drift(int n3, double kick, double dt, double* v, double* x, double* f) {
  if constexpr (Final)
    kick_and_drift_final(n3, kick, dt, v, x, f);
  else
    kick_and_drift_first(n3, kick, dt, v, x, f);
}
template <bool Final>
void kick_only_impl(int n3, double kick, double* __restrict w, double* __restrict t) {
  for (int k = 0; k < n3; ++k) {
    double wk = w[k];
    if constexpr (Final) wk += kick * t[k];
    wk += kick * t[k];
    w[k] = wk;
    t[k] = 0.0;
  }
}
STICKSLIP_CLONES void kick_only_first(int n3, double kick, double* __restrict w, double* __restrict t) {
  kick_only_impl<false>(n3, kick, w, t);
}
STICKSLIP_CLONES void kick_only_final(int n3, double kick, double* __restrict w, double* __restrict t) {
  kick_only_impl<true>(n3, kick, w, t);
}
template <bool Final>
void kick_only(int n3, double kick, double* w, double* t) {
  if constexpr (Final)
    kick_only_final(n3, kick, w, t);
  else
    kick_only_first(n3, kick, w, t);
}
STICKSLIP_CLONES void kick_final(int n3, double kick, double* __restrict v, const double* __restrict f) {
  for (int k = 0; k < n3; ++k) v[k] += kick * f[k];
}
// Has any particle moved more than √limit2 since the last neighbour build?
STICKSLIP_CLONES bool moved_beyond(int n, const double* __restrict x, const double* __restrict xb, double limit2) {
  long beyond = 0;
  for (int i = 0; i < n; ++i) {
    const double dx = x[3 * i] - xb[3 * i], dy = x[3 * i + 1] - xb[3 * i + 1], dz = x[3 * i + 2] - xb[3 * i + 2];
    beyond |= static_cast<long>(dx * dx + dy * dy + dz * dz > limit2);
  }
  return beyond != 0;
}
}  // namespace

template <class Law, bool Sampling>
void SoftEngine::advance_steps(long steps, RunClock& clock, ContactLog& log) {
  constexpr bool kRotation = Law::friction;
  const Stage& stage = scene_.stages[clock.stage];
  const double dt = scene_.dt(stage), half_dt = 0.5 * dt;
  const double m = scene_.law.mass, d = scene_.law.diameter, R = 0.5 * d;
  const double inv_m = 1.0 / m, inv_I = 1.0 / (contact::kInertiaFactor * m * R * R);
  const double d2 = d * d, half_skin2 = 0.25 * scene_.skin * scene_.skin;
  const Vec3 weight{0.0, 0.0, -m * scene_.gravity};
  const Vec3 down{0.0, 0.0, -1.0}, up{0.0, 0.0, 1.0};
  const double H = scene_.top_wall_height;
  const double deep_overlap = kMaxOverlapFraction * d;  // top wall (its loop is rare); see check_overlaps

  struct Ending {
    int id;
    int i, j;  // j < 0: wall
  };
  std::vector<Ending> ending;

  // Touch bookkeeping shared by the pair and wall loops. Returns false if the contact exerts no
  // force this step (force rule: it has ended while the spheres still overlap).
  auto track = [&](std::uint8_t& touch, int& record, Vec3& history, const contact::ContactCoefficients& c,
                   const contact::ContactState& s, int i, int j, const Vec3& v_other) -> bool {
    if constexpr (Law::end_rule == EndRule::force) {
      if (touch == kEndedOverlapping) return false;
      if (touch == kTouching && Law::contact_ended(c, s)) {
        touch = kEndedOverlapping;
        history = Vec3{};
        if constexpr (Sampling)
          if (record >= 0) {
            ending.push_back({record, i, j});
            record = -1;
          }
        return false;
      }
    }
    if (touch == kApart) {
      touch = kTouching;
      if constexpr (Sampling) {
        const auto k = contact::contact_kinematics(c, s);
        collision::BodyState pre{v_[i] - (j < 0 ? v_other : Vec3{}), j >= 0 ? v_[j] : Vec3{}, w_[i],
                                 j >= 0 ? w_[j] : Vec3{}};
        // The first force acts at this step, over the half-kicks around it: from clock − dt/2.
        record = open_contact(i, j, s.normal, pre, k.slip_velocity, clock.time - half_dt);
      }
    }
    return true;
  };
  auto log_step = [&](int record, const contact::ContactCoefficients& c, const contact::ContactState& s,
                      const contact::ContactForce& cf) {
    if constexpr (Sampling) {
      if (record < 0) return;
      log_contact_step(active_[record], dt, cf.sliding, cf.normal_force,
                       [&] { return contact::contact_kinematics(c, s).slip_velocity; });
    }
  };
  auto separate = [&](std::uint8_t& touch, int& record, Vec3& history, int i, int j) {
    if (touch == kApart) return;
    if constexpr (kRotation) history = Vec3{};
    if constexpr (Sampling)
      if (record >= 0) {
        ending.push_back({record, i, j});
        record = -1;
      }
    touch = kApart;
  };

  // Kick-drift-kick, with the second half-kick of step n fused into the loop of the first
  // half-kick of step n+1 (the same two additions in the same order: bitwise the same as two
  // loops, so chunking never changes the trajectory), the force reset fused in as well.
  // The particle loops run over the Vec3 arrays as flat arrays of 3N doubles (Vec3 is three
  // packed doubles) through restrict pointers, so that they vectorise.
  static_assert(sizeof(Vec3) == 3 * sizeof(double));
  const int n3 = 3 * n_;
  const double kick_v = half_dt * inv_m, kick_w = half_dt * inv_I, weight_z = weight.z;
  auto kick_drift = [&](auto final_kick_first) -> double {
    constexpr bool kFinal = decltype(final_kick_first)::value;
    kick_and_drift<kFinal>(n3, kick_v, dt, &v_[0].x, &x_[0].x, &f_[0].x);
    double* f = &f_[0].x;
    for (int i = 0; i < n_; ++i) f[3 * i + 2] = weight_z;
    if constexpr (kRotation) kick_only<kFinal>(n3, kick_w, &w_[0].x, &torque_[0].x);
    return moved_beyond(n_, &x_[0].x, &x_build_[0].x, half_skin2) ? 2.0 * half_skin2 : 0.0;
  };

  for (long step = 0; step < steps; ++step) {
    const double max_disp2 = step == 0 ? kick_drift(std::false_type{}) : kick_drift(std::true_type{});
    ++clock.step_in_stage;
    clock.time = clock.stage_start_time + static_cast<double>(clock.step_in_stage) * dt;
    if (max_disp2 > half_skin2) {
      check_positions(clock.time);
      check_overlaps(clock.time);
      rebuild_neighbors();
    }

    // Forces at the new positions and half-step velocities.
    // Pair loop over the list entries directly (owner i, partner j): in a dilute bed most
    // particles have no partner, so there is no per-particle loop here.
    const int* partner = pairs_.partner.data();
    const int* owner = pairs_.owner.data();
    const int n_entries = static_cast<int>(pairs_.size());
    for (int e = 0; e < n_entries; ++e) {
      const int i = owner[e], j = partner[e];
      const Vec3 sep = x_[i] - x_[j] + pairs_.shift[e];  // r_i − r_j
      const double r2 = norm2(sep);
      if (r2 >= d2) {
        if (pairs_.touch[e] != kApart) separate(pairs_.touch[e], pairs_.record[e], pairs_.history[e], i, j);
        continue;
      }
      const double r = std::sqrt(r2);
      const contact::ContactState s{(-1.0 / r) * sep, d - r, v_[i] - v_[j], w_[i], w_[j]};
      if (!track(pairs_.touch[e], pairs_.record[e], pairs_.history[e], pair_c_, s, i, j, Vec3{})) continue;
      const contact::ContactForce cf = Law::evaluate(pair_c_, s, pairs_.history[e], dt);
      f_[i] += cf.force_on_i;
      f_[j] -= cf.force_on_i;
      if constexpr (kRotation) {
        torque_[i] += cf.torque_on_i;
        torque_[j] += cf.torque_on_j;
      }
      log_step(pairs_.record[e], pair_c_, s, cf);
    }

    // Bottom wall: moving plane z_w(t), normal from the particle to the wall = −ẑ.
    const double z_wall = scene_.wall_position(clock.time);
    const Vec3 v_wall{0.0, 0.0, scene_.wall_velocity(clock.time)};
    for (int i : wall_candidates_) {
      const double gap = x_[i].z - z_wall;
      if (gap >= R) {
        if (wall_touch_[i] != kApart) separate(wall_touch_[i], wall_record_[i], wall_history_[i], i, kBottomWall);
        continue;
      }
      const contact::ContactState s{down, R - gap, v_[i] - v_wall, w_[i], Vec3{}};
      if (!track(wall_touch_[i], wall_record_[i], wall_history_[i], wall_c_, s, i, kBottomWall, v_wall)) continue;
      const contact::ContactForce cf = Law::evaluate(wall_c_, s, wall_history_[i], dt);
      f_[i] += cf.force_on_i;
      if constexpr (kRotation) torque_[i] += cf.torque_on_i;
      log_step(wall_record_[i], wall_c_, s, cf);
    }
    // Top wall at H: only while a particle can reach it (decided at each neighbour build).
    if (top_wall_active_) {
      for (int i = 0; i < n_; ++i) {
        const double gap = H - x_[i].z;
        if (gap >= R) {
          if (top_touch_[i] != kApart) separate(top_touch_[i], top_record_[i], top_history_[i], i, kTopWall);
          continue;
        }
        if (R - gap > deep_overlap) [[unlikely]]
          note_overlap(i, kTopWall, R - gap, clock.time);
        const contact::ContactState s{up, R - gap, v_[i], w_[i], Vec3{}};
        if (!track(top_touch_[i], top_record_[i], top_history_[i], wall_c_, s, i, kTopWall, Vec3{})) continue;
        const contact::ContactForce cf = Law::evaluate(wall_c_, s, top_history_[i], dt);
        f_[i] += cf.force_on_i;
        if constexpr (kRotation) torque_[i] += cf.torque_on_i;
        log_step(top_record_[i], wall_c_, s, cf);
      }
    }

    if constexpr (Sampling) {
      // Contacts that ended this step (found apart; their last force acted a step ago): the
      // post-collision state is the half-step velocity now, which holds the whole of that last
      // force and nothing of this step's forces (a contact of the same particle beginning now
      // does not leak into it). With no other force it is the impact solver's post state.
      for (const Ending& en : ending) {
        const Vec3 vw = en.j == kBottomWall ? v_wall : Vec3{};
        collision::BodyState post{v_[en.i] - vw, en.j >= 0 ? v_[en.j] : Vec3{}, w_[en.i],
                                  en.j >= 0 ? w_[en.j] : Vec3{}};
        close_contact(en.id, post, clock.time - half_dt, log);  // found apart now: last force a step ago
      }
      ending.clear();
      mark_overlapping_contacts();
    }
    ++clock.total_steps;
    if (deep_overlap_i_ >= 0) [[unlikely]]
      report_deep_overlap();
  }
  check_overlaps(clock.time);
  // Second half-kick of the chunk's last step (fix nve/sphere final_integrate).
  if (steps > 0) {
    kick_final(n3, kick_v, &v_[0].x, &f_[0].x);
    if constexpr (kRotation) kick_final(n3, kick_w, &w_[0].x, &torque_[0].x);
  }
  particle_steps_ += static_cast<double>(steps) * n_;
}

// ---------------------------------------------------------------------------------------------
// The engine interface

void SoftEngine::advance(long quanta, RunClock& clock, ContactLog& log, bool sampling) {
  contact::with_lsd_law(scene_.law, [&](auto law) {
    if (sampling)
      advance_steps<decltype(law), true>(quanta, clock, log);
    else
      advance_steps<decltype(law), false>(quanta, clock, log);
  });
}

void SoftEngine::end_stage() {
  for (int id : active_list_) {
    active_[id].in_use = false;
    free_active_.push_back(id);
  }
  active_list_.clear();
  for (auto& r : pairs_.record) r = -1;
  std::fill(wall_record_.begin(), wall_record_.end(), -1);
  std::fill(top_record_.begin(), top_record_.end(), -1);
}

std::string SoftEngine::integrator() const {
  return "velocity Verlet with rotation, LAMMPS fix nve/sphere order (half-kick, drift, forces with the "
         "tangential history advanced at half-step velocities, half-kick)";
}

std::string SoftEngine::time_step_text() const {
  std::string o;
  for (std::size_t i = 0; i < scene_.stages.size(); ++i) {
    const Stage& st = scene_.stages[i];
    fmt::format_to(std::back_inserter(o), "{}{}: dt = t_c/{:.10g} = {:.10g} for {:.10g}{}", i ? "; " : "", st.name,
                   st.steps_per_tc, scene_.dt(st), st.duration, st.sample ? " (sampled)" : "");
  }
  return o;
}

collision::IntegratorSettings SoftEngine::map_integrator(contact::ContactKind kind) const {
  double steps_per_tc = scene_.stages.back().steps_per_tc;
  for (const auto& st : scene_.stages)
    if (st.sample) steps_per_tc = st.steps_per_tc;
  return verlet_at_scene_dt(scene_, steps_per_tc, kind);
}

void SoftEngine::summarize(nlohmann::json& j, double wall_seconds) const {
  j["neighbor_builds"] = builds_;
  j["particle_steps_per_second"] = wall_seconds > 0 ? particle_steps_ / wall_seconds : 0.0;
}

double SoftEngine::total_energy(const RunClock& clock) const {
  const double m = scene_.law.mass, d = scene_.law.diameter, R = 0.5 * d;
  const double inertia = contact::kInertiaFactor * m * R * R;
  double e = 0;
  for (int i = 0; i < n_; ++i) e += 0.5 * m * norm2(v_[i]) + 0.5 * inertia * norm2(w_[i]) + m * scene_.gravity * x_[i].z;
  for (int i = 0; i < n_; ++i)
    for (int k = pairs_.offsets[i]; k < pairs_.offsets[i + 1]; ++k) {
      const double r = norm(x_[i] - x_[pairs_.partner[k]] + pairs_.shift[k]);
      if (r < d) e += 0.5 * pair_c_.k_n * (d - r) * (d - r);
    }
  const double zw = scene_.wall_position(clock.time);
  for (int i = 0; i < n_; ++i) {
    const double gap = x_[i].z - zw;
    if (gap < R) e += 0.5 * wall_c_.k_n * (R - gap) * (R - gap);
    const double top = scene_.top_wall_height - x_[i].z;
    if (top < R) e += 0.5 * wall_c_.k_n * (R - top) * (R - top);
  }
  return e;
}

// Per particle: x, v, ω, f, torque, x at the last build, the initial copy (7 × 24 B), wall and top
// histories, touch flags and records (~60 B), 8 list entries of 61 B and the search scratch.
double SoftEngine::estimated_state_bytes(const Scene& scene) {
  return static_cast<double>(scene.particle_count()) * (168 + 60 + 8 * 61 * 2 + 24);
}

// ---------------------------------------------------------------------------------------------
// The soft DEM's state, for checkpoints (the run's part: bulk/bed/checkpoint.cpp)

void SoftEngine::write_state(checkpoint_io::Writer& w) const {
  w.put<std::int32_t>(n_);
  w.put_vector(x_);
  w.put_vector(v_);
  w.put_vector(w_);
  w.put_vector(f_);
  w.put_vector(torque_);
  w.put_vector(x_build_);
  w.put_vector(pairs_.offsets);
  w.put_vector(pairs_.owner);
  w.put_vector(pairs_.partner);
  w.put_vector(pairs_.shift);
  w.put_vector(pairs_.history);
  w.put_vector(pairs_.touch);
  w.put_vector(pairs_.record);
  w.put_vector(wall_candidates_);
  w.put<std::uint8_t>(top_wall_active_);
  w.put_vector(wall_history_);
  w.put_vector(top_history_);
  w.put_vector(wall_touch_);
  w.put_vector(top_touch_);
  w.put_vector(wall_record_);
  w.put_vector(top_record_);
  w.put<std::uint64_t>(active_.size());
  for (const auto& a : active_) {
    checkpoint_io::put_record(w, a.rec);
    w.put(a.slip_direction);
    checkpoint_io::put_phases(w, a.phases);
    w.put(a.repulsive_end);
    w.put<std::uint8_t>(a.slip_reversed);
    w.put(a.slip_reversal_time);
    w.put(a.steps);
    w.put<std::uint8_t>(a.in_use);
  }
  w.put_vector(free_active_);
  w.put_vector(active_list_);
  w.put(builds_);
}

void SoftEngine::read_state(checkpoint_io::Reader& r) {
  n_ = r.get<std::int32_t>();
  r.get_vector(x_);
  r.get_vector(v_);
  r.get_vector(w_);
  r.get_vector(f_);
  r.get_vector(torque_);
  r.get_vector(x_build_);
  r.get_vector(pairs_.offsets);
  r.get_vector(pairs_.owner);
  r.get_vector(pairs_.partner);
  r.get_vector(pairs_.shift);
  r.get_vector(pairs_.history);
  r.get_vector(pairs_.touch);
  r.get_vector(pairs_.record);
  r.get_vector(wall_candidates_);
  top_wall_active_ = r.get<std::uint8_t>() != 0;
  r.get_vector(wall_history_);
  r.get_vector(top_history_);
  r.get_vector(wall_touch_);
  r.get_vector(top_touch_);
  r.get_vector(wall_record_);
  r.get_vector(top_record_);
  const auto n_active = r.get<std::uint64_t>();
  if (n_active > r.end - r.pos) throw std::runtime_error("checkpoint is corrupt (active contacts)");
  active_.resize(n_active);
  for (auto& a : active_) {
    checkpoint_io::get_record(r, a.rec);
    r.get(a.slip_direction);
    checkpoint_io::get_phases(r, a.phases);
    r.get(a.repulsive_end);
    a.slip_reversed = r.get<std::uint8_t>() != 0;
    r.get(a.slip_reversal_time);
    r.get(a.steps);
    a.in_use = r.get<std::uint8_t>() != 0;
  }
  r.get_vector(free_active_);
  r.get_vector(active_list_);
  r.get(builds_);
  const std::size_t n = static_cast<std::size_t>(n_);
  const std::size_t entries = pairs_.partner.size();
  if (n_ < 0 || n != static_cast<std::size_t>(scene_.particle_count()) || x_.size() != n || v_.size() != n ||
      w_.size() != n || f_.size() != n || torque_.size() != n || x_build_.size() != n ||
      pairs_.offsets.size() != n + 1 || pairs_.owner.size() != entries || pairs_.shift.size() != entries ||
      pairs_.history.size() != entries || pairs_.touch.size() != entries || pairs_.record.size() != entries ||
      wall_history_.size() != n || top_history_.size() != n || wall_touch_.size() != n || top_touch_.size() != n ||
      wall_record_.size() != n || top_record_.size() != n)
    throw std::runtime_error("checkpoint is inconsistent with its scene");
}

}  // namespace stickslip::bulk
