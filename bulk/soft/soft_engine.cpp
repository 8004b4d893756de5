#include "bulk/soft/soft_engine.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <limits>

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
  return fmt::format(
      "; likely cause: the step is too large for k_n = {:g} (steps_per_tc too small) or k_n is too "
      "small for these impact speeds (overlap ~ v_n/omega_0)",
      s.law.k_n);
}
}  // namespace

void SoftEngine::report_deep_overlap() const {
  const std::string other = deep_overlap_j_ >= 0             ? fmt::format("particle {}", deep_overlap_j_)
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
    throw BlowUp(
        fmt::format("the bed blew up at t = {:.9g}: particle {} is at ({:g}, {:g}, {:g}), {}{}", t, i, x.x, x.y, x.z,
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
STICKSLIP_CLONES void kick_and_drift_first(int n3, double kick, double dt, double* __restrict v, double* __restrict x,
                                           double* __restrict f) {
  kick_and_drift_impl<false>(n3, kick, dt, v, x, f);
}
STICKSLIP_CLONES void kick_and_drift_final(int n3, double kick, double dt, double* __restrict v, double* __restrict x,
                                           double* __restrict f) {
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
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const double dx = x[3 * i] - xb[3 * i], dy = x[3 * i + 1] - xb[3 * i + 1], dz = x[3 * i + 2] - xb[3 * i + 2];
    beyond |= static_cast<long>(dx * dx + dy * dy + dz * dz > limit2);
  }
  return beyond != 0;
}
}  // namespace

// One chunk of steps of one stage under Law: the step's constants, the contacts that end in the
// step, and the parts of a step, each a function. Numbers are copied to locals in the loops (a
// store through a double* could otherwise alias them and force reloads).
template <class Law, bool Sampling>
class SoftEngine::Stepper {
 public:
  Stepper(SoftEngine& e, RunClock& clock, ContactLog& log)
      : e_(e),
        clock_(clock),
        log_(log),
        dt_(e.scene_.dt(e.scene_.stages[clock.stage])),
        half_dt_(0.5 * dt_),
        d_(e.scene_.law.diameter),
        R_(0.5 * d_),
        half_skin2_(0.25 * e.scene_.skin * e.scene_.skin),
        n3_(3 * e.n_) {
    const double m = e.scene_.law.mass;
    kick_v_ = half_dt_ * (1.0 / m);
    kick_w_ = half_dt_ * (1.0 / (contact::kInertiaFactor * m * R_ * R_));
    weight_z_ = -m * e.scene_.gravity;  // the weight m g, along −ẑ
  }

  void run(long steps);

 private:
  static constexpr bool kRotation = Law::friction;
  struct Ending {
    int id;
    int i, j;  // j < 0: wall
  };

  double kick_drift(bool first_step);
  void pair_forces();
  template <int Wall>
  void wall_forces(double plane, const Vec3& v_wall);
  void close_ended_contacts(const Vec3& v_wall);
  void final_half_kick();
  bool track(std::uint8_t& touch, int& record, Vec3& history, const contact::ContactCoefficients& c,
             const contact::ContactState& s, int i, int j, const Vec3& v_other);
  void log_step(int record, const contact::ContactCoefficients& c, const contact::ContactState& s,
                const contact::ContactForce& cf);
  void separate(std::uint8_t& touch, int& record, Vec3& history, int i, int j);

  SoftEngine& e_;
  RunClock& clock_;
  ContactLog& log_;
  const double dt_, half_dt_, d_, R_, half_skin2_;
  const int n3_;
  double kick_v_ = 0.0, kick_w_ = 0.0, weight_z_ = 0.0;
  std::vector<Ending> ending_;
};

// Touch bookkeeping shared by the pair and wall loops. Returns false if the contact exerts no
// force this step (force rule: it has ended while the spheres still overlap).
template <class Law, bool Sampling>
inline bool SoftEngine::Stepper<Law, Sampling>::track(std::uint8_t& touch, int& record, Vec3& history,
                                                      const contact::ContactCoefficients& c,
                                                      const contact::ContactState& s, int i, int j,
                                                      const Vec3& v_other) {
  if constexpr (Law::end_rule == EndRule::force) {
    if (touch == kEndedOverlapping) return false;
    if (touch == kTouching && Law::contact_ended(c, s)) {
      touch = kEndedOverlapping;
      history = Vec3{};
      if constexpr (Sampling)
        if (record >= 0) {
          ending_.push_back({record, i, j});
          record = -1;
        }
      return false;
    }
  }
  if (touch == kApart) {
    touch = kTouching;
    if constexpr (Sampling) {
      const auto k = contact::contact_kinematics(c, s);
      collision::BodyState pre{e_.v_[i] - (j < 0 ? v_other : Vec3{}), j >= 0 ? e_.v_[j] : Vec3{}, e_.w_[i],
                               j >= 0 ? e_.w_[j] : Vec3{}};
      // The first force acts at this step, over the half-kicks around it: from clock − dt/2.
      record = e_.open_contact(i, j, s.normal, pre, k.slip_velocity, clock_.time - half_dt_);
    }
  }
  return true;
}

template <class Law, bool Sampling>
inline void SoftEngine::Stepper<Law, Sampling>::log_step(int record, const contact::ContactCoefficients& c,
                                                         const contact::ContactState& s,
                                                         const contact::ContactForce& cf) {
  if constexpr (Sampling) {
    if (record < 0) return;
    log_contact_step(e_.active_[record], dt_, cf.sliding, cf.normal_force,
                     [&] { return contact::contact_kinematics(c, s).slip_velocity; });
  }
}

template <class Law, bool Sampling>
inline void SoftEngine::Stepper<Law, Sampling>::separate(std::uint8_t& touch, int& record, Vec3& history, int i,
                                                         int j) {
  if (touch == kApart) return;
  if constexpr (kRotation) history = Vec3{};
  if constexpr (Sampling)
    if (record >= 0) {
      ending_.push_back({record, i, j});
      record = -1;
    }
  touch = kApart;
}

// Kick-drift-kick, with the second half-kick of step n fused into the loop of the first
// half-kick of step n+1 (the same two additions in the same order: bitwise the same as two
// loops, so chunking never changes the trajectory), the force reset fused in as well.
// The particle loops run over the Vec3 arrays as flat arrays of 3N doubles (Vec3 is three
// packed doubles) through restrict pointers, so that they vectorise. Returns a displacement²
// beyond skin²/4 if a particle moved that far since the last neighbour build, else 0.
template <class Law, bool Sampling>
double SoftEngine::Stepper<Law, Sampling>::kick_drift(bool first_step) {
  static_assert(sizeof(Vec3) == 3 * sizeof(double));
  const int n3 = n3_, n = e_.n_;
  const double kick_v = kick_v_, kick_w = kick_w_, weight_z = weight_z_, dt = dt_, half_skin2 = half_skin2_;
  if (first_step) {
    kick_and_drift<false>(n3, kick_v, dt, &e_.v_[0].x, &e_.x_[0].x, &e_.f_[0].x);
  } else {
    kick_and_drift<true>(n3, kick_v, dt, &e_.v_[0].x, &e_.x_[0].x, &e_.f_[0].x);
  }
  double* f = &e_.f_[0].x;
  for (int i = 0; i < n; ++i) f[3 * i + 2] = weight_z;
  if constexpr (kRotation) {
    if (first_step)
      kick_only<false>(n3, kick_w, &e_.w_[0].x, &e_.torque_[0].x);
    else
      kick_only<true>(n3, kick_w, &e_.w_[0].x, &e_.torque_[0].x);
  }
  return moved_beyond(n, &e_.x_[0].x, &e_.x_build_[0].x, half_skin2) ? 2.0 * half_skin2 : 0.0;
}

// Pair forces at the new positions and half-step velocities, over the list entries directly (owner
// i, partner j): in a dilute bed most particles have no partner, so there is no per-particle loop.
template <class Law, bool Sampling>
void SoftEngine::Stepper<Law, Sampling>::pair_forces() {
  const double d = d_, d2 = d * d, dt = dt_;
  PairList& pairs = e_.pairs_;
  const contact::ContactCoefficients& c = e_.pair_c_;
  std::vector<Vec3>&x = e_.x_, &v = e_.v_, &w = e_.w_, &f = e_.f_, &torque = e_.torque_;
  const int* partner = pairs.partner.data();
  const int* owner = pairs.owner.data();
  const int n_entries = static_cast<int>(pairs.size());
  for (int k = 0; k < n_entries; ++k) {
    const int i = owner[k], j = partner[k];
    const Vec3 sep = x[i] - x[j] + pairs.shift[k];  // r_i − r_j
    const double r2 = norm2(sep);
    if (r2 >= d2) {
      if (pairs.touch[k] != kApart) separate(pairs.touch[k], pairs.record[k], pairs.history[k], i, j);
      continue;
    }
    const double r = std::sqrt(r2);
    const contact::ContactState s{(-1.0 / r) * sep, d - r, v[i] - v[j], w[i], w[j]};
    if (!track(pairs.touch[k], pairs.record[k], pairs.history[k], c, s, i, j, Vec3{})) continue;
    const contact::ContactForce cf = Law::evaluate(c, s, pairs.history[k], dt);
    f[i] += cf.force_on_i;
    f[j] -= cf.force_on_i;
    if constexpr (kRotation) {
      torque[i] += cf.torque_on_i;
      torque[j] += cf.torque_on_j;
    }
    log_step(pairs.record[k], c, s, cf);
  }
}

// The contacts with one wall, a plane at height `plane` moving at v_wall: the bottom wall (normal
// from the particle to the wall −ẑ, the particles that can reach it at this neighbour build) or
// the top wall (+ẑ, at rest, every particle; its deep overlaps noted here, its loop being rare).
template <class Law, bool Sampling>
template <int Wall>
void SoftEngine::Stepper<Law, Sampling>::wall_forces(double plane, const Vec3& v_wall) {
  static_assert(Wall == kBottomWall || Wall == kTopWall);
  constexpr bool kTop = Wall == kTopWall;
  const double R = R_, dt = dt_, deep_overlap = kMaxOverlapFraction * d_;
  const Vec3 normal{0.0, 0.0, kTop ? 1.0 : -1.0};
  std::vector<std::uint8_t>& touch = kTop ? e_.top_touch_ : e_.wall_touch_;
  std::vector<int>& record = kTop ? e_.top_record_ : e_.wall_record_;
  std::vector<Vec3>& history = kTop ? e_.top_history_ : e_.wall_history_;
  const contact::ContactCoefficients& c = e_.wall_c_;
  std::vector<Vec3>&x = e_.x_, &v = e_.v_, &w = e_.w_, &f = e_.f_, &torque = e_.torque_;
  auto contact_with_wall = [&](int i) {
    const double gap = kTop ? plane - x[i].z : x[i].z - plane;
    if (gap >= R) {
      if (touch[i] != kApart) separate(touch[i], record[i], history[i], i, Wall);
      return;
    }
    if constexpr (kTop) {
      if (R - gap > deep_overlap) [[unlikely]]
        e_.note_overlap(i, kTopWall, R - gap, clock_.time);
    }
    // v − v_wall: for the wall at rest v itself (x − 0 = x, bitwise).
    const contact::ContactState s{normal, R - gap, v[i] - v_wall, w[i], Vec3{}};
    if (!track(touch[i], record[i], history[i], c, s, i, Wall, v_wall)) return;
    const contact::ContactForce cf = Law::evaluate(c, s, history[i], dt);
    f[i] += cf.force_on_i;
    if constexpr (kRotation) torque[i] += cf.torque_on_i;
    log_step(record[i], c, s, cf);
  };
  if constexpr (kTop) {
    for (int i = 0; i < e_.n_; ++i) contact_with_wall(i);
  } else {
    for (int i : e_.wall_candidates_) contact_with_wall(i);
  }
}

// Contacts that ended this step (found apart; their last force acted a step ago): the
// post-collision state is the half-step velocity now, which holds the whole of that last
// force and nothing of this step's forces (a contact of the same particle beginning now
// does not leak into it). With no other force it is the impact solver's post state.
template <class Law, bool Sampling>
void SoftEngine::Stepper<Law, Sampling>::close_ended_contacts(const Vec3& v_wall) {
  for (const Ending& en : ending_) {
    const Vec3 vw = en.j == kBottomWall ? v_wall : Vec3{};
    collision::BodyState post{e_.v_[en.i] - vw, en.j >= 0 ? e_.v_[en.j] : Vec3{}, e_.w_[en.i],
                              en.j >= 0 ? e_.w_[en.j] : Vec3{}};
    e_.close_contact(en.id, post, clock_.time - half_dt_, log_);  // found apart now: last force a step ago
  }
  ending_.clear();
  e_.mark_overlapping_contacts();
}

// Second half-kick of the chunk's last step (fix nve/sphere final_integrate).
template <class Law, bool Sampling>
void SoftEngine::Stepper<Law, Sampling>::final_half_kick() {
  kick_final(n3_, kick_v_, &e_.v_[0].x, &e_.f_[0].x);
  if constexpr (kRotation) kick_final(n3_, kick_w_, &e_.w_[0].x, &e_.torque_[0].x);
}

template <class Law, bool Sampling>
void SoftEngine::Stepper<Law, Sampling>::run(long steps) {
  const Scene& scene = e_.scene_;
  const double dt = dt_, half_skin2 = half_skin2_, H = scene.top_wall_height;
  for (long step = 0; step < steps; ++step) {
    const double max_disp2 = kick_drift(step == 0);
    ++clock_.step_in_stage;
    clock_.time = clock_.stage_start_time + static_cast<double>(clock_.step_in_stage) * dt;
    if (max_disp2 > half_skin2) {
      e_.check_positions(clock_.time);
      e_.check_overlaps(clock_.time);
      e_.rebuild_neighbors();
    }
    // Forces at the new positions and half-step velocities.
    pair_forces();
    const double z_wall = scene.wall_position(clock_.time);
    const Vec3 v_wall{0.0, 0.0, scene.wall_velocity(clock_.time)};
    wall_forces<kBottomWall>(z_wall, v_wall);
    // Top wall at H: only while a particle can reach it (decided at each neighbour build).
    if (e_.top_wall_active_) wall_forces<kTopWall>(H, Vec3{});
    if constexpr (Sampling) close_ended_contacts(v_wall);
    ++clock_.total_steps;
    if (e_.deep_overlap_i_ >= 0) [[unlikely]]
      e_.report_deep_overlap();
  }
  e_.check_overlaps(clock_.time);
  if (steps > 0) final_half_kick();
  e_.particle_steps_ += static_cast<double>(steps) * e_.n_;
}

template <class Law, bool Sampling>
void SoftEngine::advance_steps(long steps, RunClock& clock, ContactLog& log) {
  Stepper<Law, Sampling>(*this, clock, log).run(steps);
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
  for (int i = 0; i < n_; ++i)
    e += 0.5 * m * norm2(v_[i]) + 0.5 * inertia * norm2(w_[i]) + m * scene_.gravity * x_[i].z;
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
