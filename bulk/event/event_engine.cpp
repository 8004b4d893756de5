#include "bulk/event/event_engine.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <iterator>
#include <limits>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "bulk/sampling/sampler.hpp"
#include "collision/solver/outcome.hpp"
#include "stickslip/version.hpp"

namespace stickslip::bulk {

using contact::ContactKind;
using event::EventType;
using event::kNever;

namespace {

// The exact map, or the DEM's at dt = t_c/N (t_c of tc_contact, the soft engine's own step).
collision::IntegratorSettings map_settings(const Scene& s, ContactKind kind) {
  if (s.event_map == EventMap::verlet) return verlet_at_scene_dt(s, s.event_map_steps_per_tc, kind);
  return {};
}

collision::CollisionMap make_map(const Scene& s) {
  if (s.law.damping_input != contact::DampingInput::restitution)
    throw contact::ParameterError("law.damping_input", std::string(contact::to_string(s.law.damping_input)),
                                  "restitution with engine = event (the collision map is made for target e_n)");
  if (!s.event_table.empty()) return collision::CollisionMap::from_csv(s.event_table, s.law);
  return collision::shared_collision_map(s.law, map_settings(s, ContactKind::pair), map_settings(s, ContactKind::wall));
}

}  // namespace

EventEngine::EventEngine(const Scene& scene, const Particles* initial)
    : scene_(scene), map_(make_map(scene)), wall_(event::VibratingWall::of(scene)) {
  radius_ = 0.5 * scene_.law.diameter;
  horizon_ = 2.0 * scene_.total_time() + 1.0;
  tc_pair_ = contact::timescales(scene_.law, ContactKind::pair).contact_duration(scene_.law.end_rule);
  tc_wall_ = contact::timescales(scene_.law, ContactKind::wall).contact_duration(scene_.law.end_rule);
  if (map_.phase_resolved()) phase_step_ = scene_.contact_time() / scene_.event_map_steps_per_tc;
  const CellGrid cells = cells_of(scene_);
  columns_ = cells.columns;
  column_width_ = scene_.base_length / columns_;
  layers_ = cells.layers;
  stride_ = layers_ + 2;
  layer_height_ = scene_.law.diameter;
  const SampleUnits units = sample_units(scene_);  // as the Sampler takes them
  inv_u0_ = units.inv_u0;
  spin_scale_ = units.spin_scale;
  if (initial) start(*initial);
}

// The soft DEM evaluates contacts on the grid t_k = k dt: a contact that starts at t between two grid
// times is first felt at ceil(t/dt) dt, with the overlap (1 − P) dt v_n of a first touch at phase
// P = frac(t/dt) (verlet.cpp). A function of the collision time only, so a restart repeats it bitwise.
double EventEngine::first_touch_phase(double now) const {
  if (phase_step_ == 0.0) return 0.0;
  const double x = now / phase_step_;
  return x - std::floor(x);
}

// Per particle: the flight record (64 B), the synchronized x, v, ω (72 B), last collision, cell, list
// link and crossing direction (17 B), the held-back samples (24 B), the event counter (8 B), the
// crossing slot and tree node (56 B) and an event list (24 B) of ~8 events of 40 B; plus 4 B per cell.
double EventEngine::estimated_state_bytes(const Scene& scene) {
  const CellGrid g = cells_of(scene);
  return static_cast<double>(scene.particle_count()) * (64 + 72 + 17 + 24 + 8 + 56 + 24 + 8 * 40) +
         4.0 * g.columns * g.columns * g.layers;
}

EventEngine::CellGrid EventEngine::cells_of(const Scene& scene) {
  const double d = scene.law.diameter;
  CellGrid c;
  c.columns = std::max(1, static_cast<int>(std::floor(scene.base_length / d)));
  // Layers of height h = d (the smallest that keeps partners in neighbouring cells) up to the
  // height that holds the bed: 64 d, or 16 times the height of the bed packed into layers
  // (N d³/L²) for deeper beds, and never above the lid; one open-ended layer above.
  const double packed =
      static_cast<double>(scene.particle_count()) * d * d * d / (scene.base_length * scene.base_length);
  const double layered = std::min(scene.top_wall_height, std::max(64.0 * d, 16.0 * packed));
  c.layers = std::max(1, static_cast<int>(std::ceil(layered / d)));
  return c;
}

void EventEngine::start(const Particles& initial) {
  ++state_version_;
  n_ = initial.size();
  flight_.assign(n_, Flight{});
  for (int i = 0; i < n_; ++i) {
    flight_[i].r = initial.position[i];
    flight_[i].v = initial.velocity[i];
  }
  spins() = initial.spin;
  last_collision_.assign(n_, -std::numeric_limits<double>::infinity());
  cell_.assign(n_, 0);
  crossing_direction_.assign(n_, 0);
  previous_.assign(n_, -1);
  reset_cells();
  calendar_ = event::EventCalendar(static_cast<std::size_t>(n_));
  run_bin_.assign(n_, -1);
  run_count_.assign(n_, 0);
  run_vz_.assign(n_, 0.0);
  run_vz2_.assign(n_, 0.0);
  spill_.clear();
  spill_totals_[0] = spill_totals_[1] = spill_totals_[2] = 0.0;
  run_block_ = -1;
  const double L = scene_.base_length;
  for (int i = 0; i < n_; ++i) {
    flight_[i].r.x -= L * std::floor(flight_[i].r.x / L);
    flight_[i].r.y -= L * std::floor(flight_[i].r.y / L);
    insert_into_cell(i, cell_of(flight_[i].r.x, flight_[i].r.y, flight_[i].r.z));
  }
  for (int i = 0; i < n_; ++i) predict(i, 0.0);
}

// ---------------------------------------------------------------------------------------------
// Columns and free flight

// Cell c = (column) · layers + layer, column = c_y · columns + c_x: a column's layers are adjacent.
int EventEngine::cell_of(double x, double y, double z) const {
  const int cx = std::clamp(static_cast<int>(std::floor(x / column_width_)), 0, columns_ - 1);
  const int cy = std::clamp(static_cast<int>(std::floor(y / column_width_)), 0, columns_ - 1);
  const double layer = std::clamp(std::floor(z / layer_height_), 0.0, static_cast<double>(layers_ - 1));
  return cell_at(cy * columns_ + cx, static_cast<int>(layer));
}

void EventEngine::reset_cells() {
  head_.assign(cell_count(), -1);
  occupied_.assign((cell_count() + 7) / 8 + 8, 0);
}

std::uint32_t EventEngine::occupied3(int cell) const {
  // cell ≥ 1 (the ghost below a first layer is the lowest cell scanned) and the padding holds the load.
  const unsigned first = static_cast<unsigned>(cell - 1);
  std::uint64_t word;
  std::memcpy(&word, occupied_.data() + first / 8, sizeof word);
  return static_cast<std::uint32_t>(word >> (first % 8)) & 7u;
}

void EventEngine::insert_into_cell(int i, int cell) {
  cell_[i] = cell;
  previous_[i] = -1;
  flight_[i].next = head_[cell];
  if (flight_[i].next >= 0) previous_[flight_[i].next] = i;
  head_[cell] = i;
  occupied_[static_cast<unsigned>(cell) / 8] |= static_cast<std::uint8_t>(1u << (cell % 8));
}

void EventEngine::remove_from_cell(int i) {
  if (previous_[i] >= 0)
    flight_[previous_[i]].next = flight_[i].next;
  else
    head_[cell_[i]] = flight_[i].next;
  if (flight_[i].next >= 0) previous_[flight_[i].next] = previous_[i];
  if (head_[cell_[i]] < 0)
    occupied_[static_cast<unsigned>(cell_[i]) / 8] &= static_cast<std::uint8_t>(~(1u << (cell_[i] % 8)));
}

void EventEngine::bring_to(int i, double t) {
  flight_[i].r = event::position_at(flight_[i].r, flight_[i].v, flight_[i].t, t, scene_.gravity);
  flight_[i].v = event::velocity_at(flight_[i].v, flight_[i].t, t, scene_.gravity);
  flight_[i].t = t;
}

// Next crossing of a cell boundary from the particle's stored state: its time and direction.
// Column sides: flights are straight lines in x and y. Layer ceiling (k + 1) h, rising: the smaller
// root of ½gτ² − v_z τ + D = 0, τ = 2D/(v_z + √(v_z² − 2gD)) (none if the apex stays below);
// layer floor k h: the positive root of D + v_z τ − ½gτ² = 0 (fall_time in prediction.cpp). A
// function of the stored state only, so that the direction found when the crossing is processed is
// the one that was scheduled; a state a round-off beyond the boundary it is moving to crosses at once.
namespace {
struct NextCrossing {
  double time = kNever;
  int direction = 0;
};
NextCrossing next_crossing(const Vec3& x, const Vec3& v, double t, int cx, int cy, int layer, int layers, double width,
                           double height, double g) {
  NextCrossing c;
  // Written with selects rather than branches on the sign of the velocity (unpredictable).
  auto consider = [&](double position, double velocity, int cell, int plus, int minus) {
    if (velocity == 0.0) return;
    const bool up = velocity > 0;
    const double when = t + std::max(0.0, ((up ? cell + 1 : cell) * width - position) / velocity);
    const bool earlier = when < c.time;
    c.time = earlier ? when : c.time;
    c.direction = earlier ? (up ? plus : minus) : c.direction;
  };
  consider(x.x, v.x, cx, 0, 1);
  consider(x.y, v.y, cy, 2, 3);
  if (layer + 1 < layers && v.z > 0.0) {
    const double D = std::max(0.0, (layer + 1) * height - x.z);
    const double disc = v.z * v.z - 2.0 * g * D;
    if (disc > 0.0) {
      const double when = t + 2.0 * D / (v.z + std::sqrt(disc));
      if (when < c.time) c = {when, 4};
    }
  }
  if (layer > 0) {
    const double D = std::max(0.0, x.z - layer * height);
    const double sq = std::sqrt(v.z * v.z + 2.0 * g * D);
    double tau;
    if (v.z > 0.0)
      tau = g > 0.0 ? (v.z + sq) / g : kNever;
    else if (D == 0.0)
      tau = v.z < 0.0 || g > 0.0 ? 0.0 : kNever;
    else
      tau = 2.0 * D / (sq - v.z);  // v_z = g = 0: 2D/0 = kNever
    if (t + tau < c.time) c = {t + tau, 5};
  }
  return c;
}
}  // namespace

// ---------------------------------------------------------------------------------------------
// Prediction

[[gnu::always_inline]] inline void EventEngine::predict_pair_with(int i, int cell, double shift_x, double shift_y,
                                                                  double now, const Vec3& ri, const Vec3& vi) {
  const double g = scene_.gravity, d = scene_.law.diameter;
  for (int j = head_[cell]; j >= 0; j = flight_[j].next) {
    if (j == i) continue;
    Vec3 rj = event::position_at(flight_[j].r, flight_[j].v, flight_[j].t, now, g);
    rj.x += shift_x;
    rj.y += shift_y;
    const double when =
        event::predict_pair(ri - rj, vi - event::velocity_at(flight_[j].v, flight_[j].t, now, g), now, d);
    if (when != kNever) calendar_.schedule(when, EventType::pair_collision, i, j);
  }
}

void EventEngine::predict(int i, double now, int crossing) {
  const int column = column_of(cell_[i]), layer = layer_of(cell_[i]);
  const int cx = column % columns_, cy = column / columns_;
  const double L = scene_.base_length, g = scene_.gravity;
  const Vec3 ri = event::position_at(flight_[i].r, flight_[i].v, flight_[i].t, now, g),
             vi = event::velocity_at(flight_[i].v, flight_[i].t, now, g);
  // The neighbouring columns at offsets −1, 0, +1 in x and in y, and the image shifts of their
  // particles (periodic in x and y).
  int nx[3], ny[3];
  double sx[3], sy[3];
  for (int k = 0; k < 3; ++k) {
    nx[k] = cx + k - 1, ny[k] = cy + k - 1;
    sx[k] = sy[k] = 0.0;
    if (nx[k] < 0)
      nx[k] += columns_, sx[k] = -L;
    else if (nx[k] >= columns_)
      nx[k] -= columns_, sx[k] = L;
    if (ny[k] < 0)
      ny[k] += columns_, sy[k] = -L;
    else if (ny[k] >= columns_)
      ny[k] -= columns_, sy[k] = L;
    ny[k] *= columns_;
  }
  // The cells to scan as bits: bit 3k + l + 1 for layer `layer` + l (l = −1, 0, 1) of column k =
  // 3 ky + kx; only the occupied ones are set (ghost layers are empty).
  int here[9];
  double shift_x[9], shift_y[9];
  for (int k = 0; k < 9; ++k) {
    here[k] = cell_at(ny[k / 3] + nx[k % 3], layer);
    shift_x[k] = sx[k % 3];
    shift_y[k] = sy[k / 3];
  }
  static constexpr std::uint8_t kColumnOfBit[27] = {0, 0, 0, 1, 1, 1, 2, 2, 2, 3, 3, 3, 4, 4,
                                                    4, 5, 5, 5, 6, 6, 6, 7, 7, 7, 8, 8, 8};
  auto scan = [&](std::uint32_t bits) {
    while (bits) {
      const int b = std::countr_zero(bits);
      bits &= bits - 1;
      const int k = kColumnOfBit[b];
      predict_pair_with(i, here[k] + (b - 3 * k) - 1, shift_x[k], shift_y[k], now, ri, vi);
    }
  };
  auto column_bits = [&](int k) { return occupied3(here[k]) << (3 * k); };  // column k = 3 ky + kx
  if (crossing < 0) {
    std::uint32_t bits = 0;
    for (int k = 0; k < 9; ++k) bits |= column_bits(k);
    scan(bits);
    const double z = ri.z, vz = vi.z;
    // The bottom wall's prediction (~0.4 µs) is made when the particle falls into the wall's reach,
    // z < R + max z_w: most flights end in a pair collision before that.
    const double above = z - (radius_ + wall_.highest());
    if (above > 0.0) {
      const double tau = event::fall_time(above, vz, g);
      if (tau != kNever) calendar_.schedule(now + tau, EventType::wall_zone, i);
    } else {
      calendar_.schedule(event::predict_bottom_wall(z, vz, now, horizon_, radius_, g, wall_).time,
                         EventType::bottom_wall, i);
    }
    calendar_.schedule(event::predict_top_wall(z, vz, now, radius_, g, scene_.top_wall_height), EventType::top_wall, i);
  } else if (crossing == kPlusZ || crossing == kMinusZ) {
    // After a crossing only the plane of cells that entered the 3 × 3 × 3 neighbourhood is new.
    const std::uint32_t layer_bit = crossing == kPlusZ ? 4u : 1u;  // layer + 1 or layer − 1
    std::uint32_t bits = 0;
    for (int k = 0; k < 9; ++k) bits |= column_bits(k) & (layer_bit << (3 * k));
    scan(bits);
  } else {
    std::uint32_t bits = 0;
    for (int k = 0; k < 3; ++k) {
      if (crossing == kPlusX) bits |= column_bits(3 * k + 2);
      if (crossing == kMinusX) bits |= column_bits(3 * k);
      if (crossing == kPlusY) bits |= column_bits(6 + k);
      if (crossing == kMinusY) bits |= column_bits(k);
    }
    scan(bits);
  }
  schedule_next_crossing(i, cx, cy, layer);
}

void EventEngine::schedule_next_crossing(int i, int cx, int cy, int layer) {
  const NextCrossing c = next_crossing(flight_[i].r, flight_[i].v, flight_[i].t, cx, cy, layer, layers_, column_width_,
                                       layer_height_, scene_.gravity);
  crossing_direction_[i] = static_cast<std::uint8_t>(c.direction);
  calendar_.schedule_crossing(c.time, i);
}

// ---------------------------------------------------------------------------------------------
// Events

bool EventEngine::collapse_guard(int i, double now, double window) const { return now - last_collision_[i] < window; }

void EventEngine::record(int i, int j, const Vec3& normal, const collision::BodyState& pre,
                         const collision::BodyState& post, ContactKind kind, collision::Regime regime, bool binary,
                         double now, ContactLog& log) const {
  if (!log.count_ended()) return;
  ContactRecord r;
  r.i = i;
  r.j = j;
  r.t_start = r.t_end = now;
  r.normal = normal;
  r.pre = pre;
  r.post = post;
  r.binary = binary;
  r.regime = regime;
  r.sliding_fraction = std::numeric_limits<double>::quiet_NaN();  // no contact duration: not defined
  const collision::Outcome o = collision::measure(pre, post, normal, kind, scene_.law.mass, scene_.law.diameter);
  r.speed = o.speed;
  r.impact_angle_deg = o.angle_deg;
  r.e_n = o.e_n;
  r.beta = o.beta;
  set_energies(r, o.energy, o.speed, scene_);
  log.keep(r);
}

void EventEngine::collide_pair(int i, int j, double now, bool sampling, ContactLog& log) {
  bring_to(i, now);
  bring_to(j, now);
  const double d = scene_.law.diameter;
  // At contact |r_ij| = d < L/2, so the minimum image is the colliding one.
  const Vec3 r = event::minimum_image(flight_[i].r - flight_[j].r, scene_.base_length, scene_.base_length);
  const Vec3 n = (-1.0 / norm(r)) * r;  // from i to j
  const collision::BodyState pre{flight_[i].v, flight_[j].v, spins()[i], spins()[j]};
  const auto g = collision::contact_point_velocity(pre, n, ContactKind::pair, d);
  calendar_.renew(i);
  calendar_.renew(j);
  if (g.normal > 0.0) {
    const bool collapse = collapse_guard(i, now, tc_pair_) || collapse_guard(j, now, tc_pair_);
    const auto p = map_.at(ContactKind::pair, g.angle_deg(), first_touch_phase(now));
    const collision::BodyState post = collision::apply_collision(
        pre, n, collapse ? 1.0 : p.e_n, collapse ? -1.0 : p.beta, ContactKind::pair, scene_.law.mass, d);
    end_run(i);
    end_run(j);
    flight_[i].v = post.v_i;
    flight_[j].v = post.v_j;
    spins()[i] = post.omega_i;
    spins()[j] = post.omega_j;
    last_collision_[i] = last_collision_[j] = now;
    ++pair_collisions_;
    ++collisions_this_process_;
    if (collapse) ++tc_model_events_;
    if (sampling) record(i, j, n, pre, post, ContactKind::pair, p.regime, !collapse, now, log);
  }
  predict(i, now);
  predict(j, now);
}

void EventEngine::collide_wall(int i, int wall, double now, bool sampling, ContactLog& log) {
  bring_to(i, now);
  const bool bottom = wall == kBottomWall;
  const Vec3 v_wall{0.0, 0.0, bottom ? wall_.velocity(now) : 0.0};
  const Vec3 n{0.0, 0.0, bottom ? -1.0 : 1.0};  // from the particle to the wall
  const collision::BodyState pre{flight_[i].v - v_wall, Vec3{}, spins()[i], Vec3{}};
  const auto g = collision::contact_point_velocity(pre, n, ContactKind::wall, scene_.law.diameter);
  calendar_.renew(i);
  if (g.normal > 0.0) {
    const bool collapse = collapse_guard(i, now, tc_wall_);
    const auto p = map_.at(ContactKind::wall, g.angle_deg(), first_touch_phase(now));
    const collision::BodyState post =
        collision::apply_collision(pre, n, collapse ? 1.0 : p.e_n, collapse ? -1.0 : p.beta, ContactKind::wall,
                                   scene_.law.mass, scene_.law.diameter);
    end_run(i);
    flight_[i].v = post.v_i + v_wall;
    spins()[i] = post.omega_i;
    last_collision_[i] = now;
    ++wall_collisions_;
    ++collisions_this_process_;
    if (collapse) ++tc_model_events_;
    if (sampling) record(i, wall, n, pre, post, ContactKind::wall, p.regime, !collapse, now, log);
  }
  predict(i, now);
}

void EventEngine::cross(int i, double now) {
  const int column = column_of(cell_[i]);
  int layer = layer_of(cell_[i]);
  const int cx = column % columns_, cy = column / columns_;
  const int direction = crossing_direction_[i];
  bring_to(i, now);
  const double L = scene_.base_length;
  int nx = cx, ny = cy;
  switch (direction) {
    case kPlusX:
      if (++nx == columns_) nx = 0, flight_[i].r.x -= L;
      break;
    case kMinusX:
      if (--nx < 0) nx = columns_ - 1, flight_[i].r.x += L;
      break;
    case kPlusY:
      if (++ny == columns_) ny = 0, flight_[i].r.y -= L;
      break;
    case kMinusY:
      if (--ny < 0) ny = columns_ - 1, flight_[i].r.y += L;
      break;
    case kPlusZ:
      ++layer;
      break;
    default:
      --layer;
      break;
  }
  remove_from_cell(i);
  insert_into_cell(i, cell_at(ny * columns_ + nx, layer));
  ++crossings_;
  predict(i, now, direction);
}

void EventEngine::advance(long quanta, RunClock& clock, ContactLog& log, bool sampling) {
  const StageGrid g = grid(clock.stage);
  const double target = clock.stage_start_time + static_cast<double>(clock.step_in_stage + quanta) * g.quantum;
  ++state_version_;
  for (;;) {
    const auto next = calendar_.peek();
    if (!next || next->time > target) break;
    calendar_.drop_front();
    const event::Event& e = *next;
    switch (e.type) {
      case EventType::pair_collision:
        collide_pair(e.a, e.b, e.time, sampling, log);
        break;
      case EventType::bottom_wall:
        collide_wall(e.a, kBottomWall, e.time, sampling, log);
        break;
      case EventType::top_wall:
        collide_wall(e.a, kTopWall, e.time, sampling, log);
        break;
      case EventType::cell_crossing:
        cross(e.a, e.time);
        break;
      case EventType::wall_zone: {
        const Vec3 r = event::position_at(flight_[e.a].r, flight_[e.a].v, flight_[e.a].t, e.time, scene_.gravity);
        const Vec3 v = event::velocity_at(flight_[e.a].v, flight_[e.a].t, e.time, scene_.gravity);
        calendar_.schedule(event::predict_bottom_wall(r.z, v.z, e.time, horizon_, radius_, scene_.gravity, wall_).time,
                           EventType::bottom_wall, e.a);
        break;
      }
    }
    ++events_;
    ++events_this_process_;
  }
  clock.step_in_stage += quanta;
  clock.time = clock.stage_start_time + static_cast<double>(clock.step_in_stage) * g.quantum;
  clock.total_steps += quanta;
}

// ---------------------------------------------------------------------------------------------
// The run's view

StageGrid EventEngine::grid(int stage) const {
  const Stage& st = scene_.stages[stage];
  StageGrid g;
  g.quanta = st.duration > 0 ? std::max(1L, std::lround(st.duration / scene_.sample_interval)) : 0;
  g.quantum = g.quanta > 0 ? st.duration / static_cast<double>(g.quanta) : scene_.sample_interval;
  g.sample_every = 1;
  g.max_chunk = std::max(1L, std::lround(1.0 / g.quantum));  // about one time unit
  g.check_every = g.max_chunk;  // hard spheres have no step to blow up: a check per time unit finds a bug
  return g;
}

const Particles& EventEngine::particles(const RunClock& clock) const {
  if (synchronized_version_ == state_version_ && synchronized_time_ == clock.time) return synchronized_;
  synchronized_version_ = state_version_;
  synchronized_time_ = clock.time;
  const double g = scene_.gravity, L = scene_.base_length;
  synchronized_.position.resize(n_);
  synchronized_.velocity.resize(n_);
  for (int i = 0; i < n_; ++i) {
    Vec3 r = event::position_at(flight_[i].r, flight_[i].v, flight_[i].t, clock.time, g);
    // r −= L⌊r/L⌋ without the division (a particle is in its column up to round-off, −L ≤ r < 2L).
    if (r.x < 0.0)
      r.x += L;
    else if (r.x >= L)
      r.x -= L;
    if (r.y < 0.0)
      r.y += L;
    else if (r.y >= L)
      r.y -= L;
    synchronized_.position[i] = r;
    synchronized_.velocity[i] = event::velocity_at(flight_[i].v, flight_[i].t, clock.time, g);
  }
  return synchronized_;
}

// ---------------------------------------------------------------------------------------------
// Sampling: runs of samples per particle and bin (event_engine.hpp)

void EventEngine::add_run(int i, double* a, double* tot) const {
  add_samples_to_bin(a + static_cast<std::size_t>(run_bin_[i]) * kBinFields, tot[0], tot[1], tot[2], run_count_[i],
                     inv_u0_ * flight_[i].v.x, inv_u0_ * flight_[i].v.y, run_vz_[i],
                     run_vz2_[i],  // v_x, v_y constant over the run
                     spin_scale_ * spins()[i]);
}

void EventEngine::add_run(int i, Sampler& s) const {
  s.add_run(run_block_, run_bin_[i], run_count_[i], inv_u0_ * flight_[i].v.x, inv_u0_ * flight_[i].v.y, run_vz_[i],
            run_vz2_[i], spin_scale_ * spins()[i]);
}

void EventEngine::end_run(int i) {
  if (run_count_[i] == 0) return;
  add_run(i, spill_.data(), spill_totals_);
  run_count_[i] = 0;
  run_vz_[i] = run_vz2_[i] = 0.0;
}

void EventEngine::add_pending(Sampler& s) const {
  if (run_block_ < 0) return;
  s.add_sums(run_block_, spill_, spill_totals_);
  for (int i = 0; i < n_; ++i)
    if (run_count_[i] > 0) add_run(i, s);
}

void EventEngine::sample(Sampler& s, const RunClock& clock, double z_wall) {
  // The runs' v and Ω are in this engine's units: they must be the sampler's (both sample_units of the scene).
  if (s.units() != SampleUnits{inv_u0_, spin_scale_})
    throw std::logic_error("EventEngine::sample: the sampler's units are not those of the engine's scene");
  const int block = s.begin_sample();
  if (block != run_block_) {  // a new block: what is held back belongs to the last one
    add_pending(s);
    std::fill(run_count_.begin(), run_count_.end(), 0);
    std::fill(run_vz_.begin(), run_vz_.end(), 0.0);
    std::fill(run_vz2_.begin(), run_vz2_.end(), 0.0);
    spill_.assign(static_cast<std::size_t>(s.bins()) * kBinFields, 0.0);
    spill_totals_[0] = spill_totals_[1] = spill_totals_[2] = 0.0;
    run_block_ = block;
  }
  const double t = clock.time, g = scene_.gravity, width = s.bin_width();
  const int last = s.bins() - 1;
  for (int i = 0; i < n_; ++i) {
    const Flight& f = flight_[i];
    const double tau = t - f.t;
    // z and v_z as particles() and Sampler::add compute them (the same bins, bit for bit).
    const double z = f.r.z + tau * (f.v.z - 0.5 * g * tau) - z_wall;
    const int bin = std::clamp(static_cast<int>(z / width), 0, last);
    const double vz = inv_u0_ * (f.v.z - g * tau);
    if (bin != run_bin_[i]) {
      end_run(i);
      run_bin_[i] = bin;
    }
    ++run_count_[i];
    run_vz_[i] += vz;
    run_vz2_[i] += vz * vz;
  }
  s.end_sample();
}

double EventEngine::total_energy(const RunClock& clock) const {
  const double m = scene_.law.mass, inertia = contact::kInertiaFactor * m * radius_ * radius_;
  const Particles& p = particles(clock);
  double e = 0;
  for (int i = 0; i < n_; ++i)
    e += 0.5 * m * norm2(p.velocity[i]) + 0.5 * inertia * norm2(p.spin[i]) + m * scene_.gravity * p.position[i].z;
  return e;
}

collision::IntegratorSettings EventEngine::map_integrator(ContactKind kind) const { return map_settings(scene_, kind); }

std::string EventEngine::integrator() const {
  return fmt::format(
      "event-driven hard spheres: exact parabolic flights under gravity, each collision applied instantly "
      "through the collision map (e_n and beta against impact angle; {}); inelastic collapse by the TC "
      "model (a collision within t_c = {:.6g} (pair), {:.6g} (wall) of the particle's previous collision "
      "is elastic and smooth)",
      map_.provenance(), tc_pair_, tc_wall_);
}

std::string EventEngine::time_step_text() const {
  std::string o = "none (event-driven: the stages' steps_per_tc are not used by this engine); stages";
  for (std::size_t i = 0; i < scene_.stages.size(); ++i) {
    const StageGrid g = grid(static_cast<int>(i));
    fmt::format_to(std::back_inserter(o), "{}{}: {} intervals of {:.10g}{}", i ? "; " : " ", scene_.stages[i].name,
                   g.quanta, g.quantum, scene_.stages[i].sample ? " (sampled)" : "");
  }
  return o;
}

void EventEngine::summarize(nlohmann::json& j, double wall_seconds) const {
  j["collisions"] = collisions();
  j["pair_collisions"] = pair_collisions_;
  j["wall_collisions"] = wall_collisions_;
  j["cell_crossings"] = crossings_;
  j["events"] = events_;
  j["tc_model_events"] = tc_model_events_;
  j["events_per_second"] = wall_seconds > 0 ? static_cast<double>(events_this_process_) / wall_seconds : 0.0;
  j["collisions_per_second"] = wall_seconds > 0 ? static_cast<double>(collisions_this_process_) / wall_seconds : 0.0;
  j["collision_map"] = map_.provenance();
  j["steps_per_tc_note"] = "the stages' steps_per_tc are not used by the event engine (no time step)";
}

// ---------------------------------------------------------------------------------------------
// Checkpoint

namespace {
void put_event(checkpoint_io::Writer& w, const event::Event& e) {
  w.put(e.time);
  w.put(static_cast<std::uint8_t>(e.type));
  w.put(e.a);
  w.put(e.b);
  w.put(e.count_a);
  w.put(e.count_b);
}
event::Event get_event(checkpoint_io::Reader& r, int n) {
  event::Event e;
  r.get(e.time);
  const auto type = r.get<std::uint8_t>();
  if (type > static_cast<std::uint8_t>(event::kLastEventType))
    throw std::runtime_error("checkpoint is corrupt (event type)");
  e.type = static_cast<EventType>(type);
  r.get(e.a);
  r.get(e.b);
  r.get(e.count_a);
  r.get(e.count_b);
  if (e.a < event::kNoParticle || e.a >= n || e.b < event::kNoParticle || e.b >= n)
    throw std::runtime_error("checkpoint is corrupt (event particle)");
  return e;
}
}  // namespace

void EventEngine::write_state(checkpoint_io::Writer& w) const {
  w.put<std::int32_t>(n_);
  std::vector<Vec3> x(n_), v(n_);
  std::vector<double> t(n_);
  for (int i = 0; i < n_; ++i) x[i] = flight_[i].r, v[i] = flight_[i].v, t[i] = flight_[i].t;
  w.put_vector(x);
  w.put_vector(v);
  w.put_vector(spins());
  w.put_vector(t);
  w.put_vector(last_collision_);
  w.put<std::uint64_t>(head_.size());
  w.put_vector(cell_);
  w.put_vector(calendar_.counters());
  const std::vector<event::Event> events = calendar_.entries();
  w.put<std::uint64_t>(events.size());
  for (const auto& e : events) put_event(w, e);
  for (long c : {pair_collisions_, wall_collisions_, crossings_, tc_model_events_, events_}) w.put(c);
  w.put<std::int32_t>(run_block_);
  w.put_vector(run_bin_);
  w.put_vector(run_count_);
  w.put_vector(run_vz_);
  w.put_vector(run_vz2_);
  w.put_vector(spill_);
  for (double x : spill_totals_) w.put(x);
}

void EventEngine::read_state(checkpoint_io::Reader& r) {
  ++state_version_;
  n_ = r.get<std::int32_t>();
  std::vector<Vec3> x, v;
  std::vector<double> t;
  r.get_vector(x);
  r.get_vector(v);
  r.get_vector(spins());
  r.get_vector(t);
  r.get_vector(last_collision_);
  const auto n_cells = r.get<std::uint64_t>();
  if (n_cells != cell_count()) throw std::runtime_error("checkpoint is inconsistent with its scene (cells)");
  r.get_vector(cell_);
  std::vector<std::uint64_t> counters;
  r.get_vector(counters);
  const auto n_events = r.get<std::uint64_t>();
  if (n_events > (r.end - r.pos) / 29) throw std::runtime_error("checkpoint is corrupt (events)");
  std::vector<event::Event> events(n_events);
  for (auto& e : events) e = get_event(r, n_);
  for (long* c : {&pair_collisions_, &wall_collisions_, &crossings_, &tc_model_events_, &events_}) r.get(*c);
  run_block_ = r.get<std::int32_t>();
  r.get_vector(run_bin_);
  r.get_vector(run_count_);
  r.get_vector(run_vz_);
  r.get_vector(run_vz2_);
  r.get_vector(spill_);
  for (double& x : spill_totals_) r.get(x);
  const std::size_t n = static_cast<std::size_t>(n_);
  const int bins = profile_bins(scene_);
  if (run_block_ < -1 || run_block_ >= scene_.blocks || run_bin_.size() != n || run_count_.size() != n ||
      run_vz_.size() != n || run_vz2_.size() != n ||
      (spill_.size() != 0 && spill_.size() != static_cast<std::size_t>(bins) * kBinFields) ||
      (run_block_ >= 0 && spill_.empty()) ||
      std::any_of(run_bin_.begin(), run_bin_.end(), [&](std::int32_t b) { return b < -1 || b >= bins; }) ||
      std::any_of(run_count_.begin(), run_count_.end(), [](std::int32_t c) { return c < 0; }))
    throw std::runtime_error("checkpoint is inconsistent with its scene (held-back samples)");
  for (std::size_t i = 0; i < n; ++i)
    if (run_count_[i] > 0 && run_bin_[i] < 0) throw std::runtime_error("checkpoint is corrupt (held-back samples)");
  if (n_ < 0 || n != static_cast<std::size_t>(scene_.particle_count()) || x.size() != n || v.size() != n ||
      spins().size() != n || t.size() != n || last_collision_.size() != n || cell_.size() != n || counters.size() != n)
    throw std::runtime_error("checkpoint is inconsistent with its scene");
  // The cells' lists are rebuilt (their order does not matter: the calendar orders the events).
  reset_cells();
  flight_.assign(n, Flight{});
  for (std::size_t i = 0; i < n; ++i) flight_[i].r = x[i], flight_[i].v = v[i], flight_[i].t = t[i];
  previous_.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (cell_[i] < 0 || static_cast<std::uint64_t>(cell_[i]) >= n_cells || layer_of(cell_[i]) < 0 ||
        layer_of(cell_[i]) >= layers_)  // a ghost cell holds no particle
      throw std::runtime_error("checkpoint is corrupt (cells)");
    insert_into_cell(static_cast<int>(i), cell_[i]);
  }
  crossing_direction_.assign(n, 0);
  for (int i = 0; i < n_; ++i) {
    const int column = column_of(cell_[i]);
    crossing_direction_[i] = static_cast<std::uint8_t>(
        next_crossing(flight_[i].r, flight_[i].v, flight_[i].t, column % columns_, column / columns_,
                      layer_of(cell_[i]), layers_, column_width_, layer_height_, scene_.gravity)
            .direction);
  }
  calendar_.restore(events, std::move(counters));
}

}  // namespace stickslip::bulk
