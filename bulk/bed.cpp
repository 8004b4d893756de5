#include "bulk/bed.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>

namespace stickslip::bulk {

using contact::ContactKind;
using contact::EndRule;

// ---------------------------------------------------------------------------------------------
// Set-up

void Bed::init_coefficients() {
  pair_c_ = contact::coefficients(scene_.law, ContactKind::pair);
  wall_c_ = contact::coefficients(scene_.law, ContactKind::wall);
  if (scene_.law.damping_input == contact::DampingInput::gamma_per_unit_mass && scene_.gamma_n_wall >= 0.0) {
    wall_c_.gamma_n = scene_.gamma_n_wall;
    wall_c_.gamma_t = scene_.law.gamma_t_ratio * wall_c_.gamma_n;
  }
  const double d = scene_.law.diameter;
  search_.base_length = scene_.base_length;
  search_.skin = scene_.skin;
  search_.cutoff = d + scene_.skin;
  search_.columns = static_cast<int>(std::floor(scene_.base_length / search_.cutoff));
}

Bed::Bed(const Scene& scene) : scene_(scene) {
  validate(scene_);
  init_coefficients();
  n_ = static_cast<int>(scene_.particle_count());
  const double L = scene_.base_length, d = scene_.law.diameter, R = 0.5 * d;
  const int per_row = static_cast<int>(std::floor(L / scene_.initial_spacing));
  const double spacing = L / per_row;
  std::mt19937_64 rng(scene_.seed);
  std::uniform_real_distribution<double> jitter(-0.5, 0.5);
  std::normal_distribution<double> gauss(0.0, 1.0);
  x_.resize(n_);
  v_.assign(n_, Vec3{});
  w_.assign(n_, Vec3{});
  const double free_gap = 0.5 * (scene_.initial_spacing - d);
  for (int p = 0; p < n_; ++p) {
    const int layer = p / (per_row * per_row), in_layer = p % (per_row * per_row);
    const int ix = in_layer % per_row, iy = in_layer / per_row;
    x_[p] = {(ix + 0.5) * spacing + free_gap * jitter(rng), (iy + 0.5) * spacing + free_gap * jitter(rng),
             scene_.wall_max() + R + free_gap + layer * scene_.initial_spacing + free_gap * jitter(rng)};
  }
  // Velocities: Gaussian, zero mean, rms speed initial_speed U_0. Spins: Gaussian, zero mean,
  // scaled so that KE_T/KE_R = K_o (none when μ = 0: the scene has no rotation).
  const double u0 = scene_.base_velocity() > 0 ? scene_.base_velocity() : 1.0;
  Vec3 mean_v, mean_w;
  for (int p = 0; p < n_; ++p) {
    v_[p] = {gauss(rng), gauss(rng), gauss(rng)};
    w_[p] = {gauss(rng), gauss(rng), gauss(rng)};
    mean_v += v_[p];
    mean_w += w_[p];
  }
  mean_v = mean_v / n_;
  mean_w = mean_w / n_;
  double ke_t = 0, ke_r = 0;
  const double m = scene_.law.mass, inertia = contact::kInertiaFactor * m * R * R;
  for (int p = 0; p < n_; ++p) {
    if (n_ > 1) {
      v_[p] -= mean_v;
      w_[p] -= mean_w;
    }
    ke_t += 0.5 * m * norm2(v_[p]);
    ke_r += 0.5 * inertia * norm2(w_[p]);
  }
  const double target_t = 0.5 * m * n_ * std::pow(scene_.initial_speed * u0, 2);
  const double sv = ke_t > 0 ? std::sqrt(target_t / ke_t) : 0.0;
  const bool rotation = scene_.law.mu > 0.0;
  const double sw = rotation && ke_r > 0 ? std::sqrt(target_t / scene_.initial_energy_ratio / ke_r) : 0.0;
  for (int p = 0; p < n_; ++p) {
    v_[p] *= sv;
    w_[p] *= sw;
  }
  f_.assign(n_, Vec3{0, 0, -m * scene_.gravity});  // the lattice has no contacts at t = 0
  torque_.assign(n_, Vec3{});
  wall_history_.assign(n_, Vec3{});
  top_history_.assign(n_, Vec3{});
  wall_touch_.assign(n_, kApart);
  top_touch_.assign(n_, kApart);
  wall_record_.assign(n_, -1);
  top_record_.assign(n_, -1);
  sampler_.init(scene_, planned_samples());
  clock_.next_checkpoint = scene_.checkpoint_interval > 0 ? scene_.checkpoint_interval
                                                          : std::numeric_limits<double>::infinity();
  rebuild_neighbors();
}

long Bed::stage_steps(int stage) const {
  const Stage& st = scene_.stages[stage];
  return std::llround(st.duration / scene_.dt(st));
}

long Bed::planned_steps() const {
  long n = 0;
  for (int s = 0; s < static_cast<int>(scene_.stages.size()); ++s) n += stage_steps(s);
  return n;
}

long Bed::sample_every(int stage) const {
  return std::max(1L, std::lround(scene_.sample_interval / scene_.dt(scene_.stages[stage])));
}

long Bed::planned_samples() const {
  long n = 0;
  for (int s = 0; s < static_cast<int>(scene_.stages.size()); ++s)
    if (scene_.stages[s].sample) n += stage_steps(s) / sample_every(s);
  return n;
}

void Bed::rebuild_neighbors() {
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

int Bed::open_contact(int i, int j, const Vec3& normal, const collision::BodyState& pre, const Vec3& slip) {
  int id;
  if (!free_active_.empty()) {
    id = free_active_.back();
    free_active_.pop_back();
  } else {
    id = static_cast<int>(active_.size());
    active_.emplace_back();
  }
  ActiveContact& a = active_[id];
  a = ActiveContact{};
  a.in_use = true;
  a.rec.i = i;
  a.rec.j = j;
  // The first force acts at this step, over the half-kicks around it: from clock − dt/2.
  a.rec.t_start = clock_.time - 0.5 * scene_.dt(scene_.stages[clock_.stage]);
  a.rec.normal = normal;
  a.rec.pre = pre;
  const double s = norm(slip);
  a.slip_direction = s > 0 ? slip / s : Vec3{};
  active_list_.push_back(id);
  opened_.push_back(id);  // checked for overlaps at the end of the step (mark_overlapping_contacts)
  return id;
}

// Binary: no other contact of i or j exerts force while this one does. Run at the end of a step,
// after the contacts that ended in it (last force a step ago) are closed, for the contacts that
// began in it (first force now): a contact beginning on the step another of the same particle
// ends does not overlap it.
void Bed::mark_overlapping_contacts() {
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

void Bed::close_contact(int id, const collision::BodyState& post) {
  ActiveContact& a = active_[id];
  a.rec.post = post;
  a.rec.t_end = clock_.time - 0.5 * scene_.dt(scene_.stages[clock_.stage]);  // found apart now: last force a step ago
  ++contacts_ended_;
  if (static_cast<long>(records_.size()) < scene_.max_contact_records) {
    finish_contact(a, scene_);
    records_.push_back(a.rec);
  }
  a.in_use = false;
  a.phases.clear();
  free_active_.push_back(id);
  active_list_.erase(std::find(active_list_.begin(), active_list_.end(), id));
}

double Bed::median_pair_beta() const {
  std::vector<double> b;
  for (const auto& r : records_)
    if (r.binary && r.j >= 0) b.push_back(r.beta);
  if (b.empty()) return -1.0;
  std::nth_element(b.begin(), b.begin() + b.size() / 2, b.end());
  return b[b.size() / 2];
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
void Bed::advance(long steps) {
  constexpr bool kRotation = Law::friction;
  const Stage& stage = scene_.stages[clock_.stage];
  const double dt = scene_.dt(stage), half_dt = 0.5 * dt;
  const double m = scene_.law.mass, d = scene_.law.diameter, R = 0.5 * d;
  const double inv_m = 1.0 / m, inv_I = 1.0 / (contact::kInertiaFactor * m * R * R);
  const double d2 = d * d, half_skin2 = 0.25 * scene_.skin * scene_.skin;
  const Vec3 weight{0.0, 0.0, -m * scene_.gravity};
  const Vec3 down{0.0, 0.0, -1.0}, up{0.0, 0.0, 1.0};
  const double H = scene_.top_wall_height;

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
        record = open_contact(i, j, s.normal, pre, k.slip_velocity);
      }
    }
    return true;
  };
  auto log_step = [&](int record, const contact::ContactCoefficients& c, const contact::ContactState& s,
                      const contact::ContactForce& cf) {
    if constexpr (Sampling) {
      if (record < 0) return;
      ActiveContact& a = active_[record];
      ++a.steps;
      const double t1 = a.steps * dt;
      collision::log_phase(a.phases, t1 - dt, t1, cf.sliding);
      if (cf.normal_force < 0.0 && a.repulsive_end == 0.0) a.repulsive_end = t1 - dt;
      if (!a.slip_reversed && dot(contact::contact_kinematics(c, s).slip_velocity, a.slip_direction) < 0.0) {
        a.slip_reversed = true;
        a.slip_reversal_time = t1;
      }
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
    ++clock_.step_in_stage;
    clock_.time = clock_.stage_start_time + static_cast<double>(clock_.step_in_stage) * dt;
    if (max_disp2 > half_skin2) rebuild_neighbors();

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
    const double z_wall = scene_.wall_position(clock_.time);
    const Vec3 v_wall{0.0, 0.0, scene_.wall_velocity(clock_.time)};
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
        close_contact(en.id, post);
      }
      ending.clear();
      mark_overlapping_contacts();
    }
    ++clock_.total_steps;
  }
  // Second half-kick of the chunk's last step (fix nve/sphere final_integrate).
  if (steps > 0) {
    kick_final(n3, kick_v, &v_[0].x, &f_[0].x);
    if constexpr (kRotation) kick_final(n3, kick_w, &w_[0].x, &torque_[0].x);
  }
  particle_steps_ += static_cast<double>(steps) * n_;
}

// ---------------------------------------------------------------------------------------------
// The stage plan

template <class Law>
bool Bed::run_with(const std::function<void(const Bed&)>& on_checkpoint,
                   const std::function<void(const Progress&)>& on_progress, double stop_at_time) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  auto last_report = t0;
  const double total_time = scene_.total_time();
  const long planned = planned_steps(), steps_at_start = clock_.total_steps;
  const int stages = static_cast<int>(scene_.stages.size());
  while (clock_.stage < stages) {
    const Stage& stage = scene_.stages[clock_.stage];
    const double dt = scene_.dt(stage);
    const long n_stage = stage_steps(clock_.stage);
    if (clock_.step_in_stage >= n_stage) {
      // Stage over: contacts in progress are not recorded across a change of dt.
      for (int id : std::vector<int>(active_list_)) {
        active_[id].in_use = false;
        free_active_.push_back(id);
      }
      active_list_.clear();
      for (auto& r : pairs_.record) r = -1;
      std::fill(wall_record_.begin(), wall_record_.end(), -1);
      std::fill(top_record_.begin(), top_record_.end(), -1);
      clock_.stage_start_time += static_cast<double>(n_stage) * dt;
      clock_.time = clock_.stage_start_time;
      clock_.step_in_stage = 0;
      ++clock_.stage;
      continue;
    }
    const long every = sample_every(clock_.stage);
    long chunk = std::min<long>(n_stage - clock_.step_in_stage, 2000);
    if (stage.sample) chunk = std::min(chunk, every - clock_.step_in_stage % every);
    if (std::isfinite(clock_.next_checkpoint))
      chunk = std::min(chunk, std::max(1L, static_cast<long>(std::ceil((clock_.next_checkpoint - clock_.time) / dt - 1e-9))));
    if (stop_at_time > 0)
      chunk = std::min(chunk, std::max(1L, static_cast<long>(std::ceil((stop_at_time - clock_.time) / dt - 1e-9))));
    if (stage.sample)
      advance<Law, true>(chunk);
    else
      advance<Law, false>(chunk);
    if (stage.sample && clock_.step_in_stage % every == 0 && sampler_.samples < planned_samples())
      sampler_.add(x_, v_, w_, wall_z(), scene_.base_velocity(), scene_.law.diameter);
    if (clock_.time >= clock_.next_checkpoint - 1e-12 * std::max(1.0, clock_.time)) {
      clock_.next_checkpoint += scene_.checkpoint_interval;
      if (on_checkpoint) on_checkpoint(*this);
    }
    const auto now = clock::now();
    if (on_progress && now - last_report > std::chrono::seconds(1)) {
      last_report = now;
      on_progress({clock_.time, total_time, clock_.stage, clock_.total_steps, planned,
                   clock_.total_steps - steps_at_start, std::chrono::duration<double>(now - t0).count()});
    }
    if (stop_at_time > 0 && clock_.time >= stop_at_time - 1e-12 * std::max(1.0, stop_at_time)) return false;
  }
  return true;
}

bool Bed::run(const std::function<void(const Bed&)>& on_checkpoint,
              const std::function<void(const Progress&)>& on_progress, double stop_at_time) {
  return contact::with_lsd_law(scene_.law, [&](auto law) {
    return run_with<decltype(law)>(on_checkpoint, on_progress, stop_at_time);
  });
}

// ---------------------------------------------------------------------------------------------
// Diagnostics

double Bed::total_energy() const {
  const double m = scene_.law.mass, d = scene_.law.diameter, R = 0.5 * d;
  const double inertia = contact::kInertiaFactor * m * R * R;
  double e = 0;
  for (int i = 0; i < n_; ++i) e += 0.5 * m * norm2(v_[i]) + 0.5 * inertia * norm2(w_[i]) + m * scene_.gravity * x_[i].z;
  for (int i = 0; i < n_; ++i)
    for (int k = pairs_.offsets[i]; k < pairs_.offsets[i + 1]; ++k) {
      const double r = norm(x_[i] - x_[pairs_.partner[k]] + pairs_.shift[k]);
      if (r < d) e += 0.5 * pair_c_.k_n * (d - r) * (d - r);
    }
  const double zw = wall_z();
  for (int i = 0; i < n_; ++i) {
    const double gap = x_[i].z - zw;
    if (gap < R) e += 0.5 * wall_c_.k_n * (R - gap) * (R - gap);
    const double top = scene_.top_wall_height - x_[i].z;
    if (top < R) e += 0.5 * wall_c_.k_n * (R - top) * (R - top);
  }
  return e;
}

Vec3 Bed::momentum() const {
  Vec3 p;
  for (const auto& v : v_) p += scene_.law.mass * v;
  return p;
}

}  // namespace stickslip::bulk
