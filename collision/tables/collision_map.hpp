#pragma once
// The collision map of one scene: for a pair and a wall contact of one LSD law, e_n(γ), β(γ) and the
// regime as functions of the impact angle γ ∈ [0°, 90°] (tan γ = |v_s|/v_n). An event-driven bed
// applies each binary collision instantly with it:
//   const auto g = contact_point_velocity(pre, n, kind, d);          // outcome.hpp
//   const auto p = map.at(kind, g.angle_deg());                      // e_n, β, regime
//   post = apply_collision(pre, n, p.e_n, p.beta, kind, m, d);
// The outcome does not depend on k_n, |G|, m or d (frozen normal, Tiwari, Bose & Kumaran,
// arXiv:2509.00474), so one map serves every collision of the scene. The two series are resolved
// once, at construction; evaluation is an accelerated Steffen interpolation (angle_series.hpp).
// A map of the DEM's own collision (velocity Verlet at dt = t_c/N) is also resolved in the
// first-touch phase P of the collision within a step (phase_series.hpp): at(kind, γ, P) is the
// outcome of a contact that starts at that phase, not a mean over phases.
// Not safe for concurrent evaluation from several threads: copy the map per thread.
#include <cstddef>
#include <string>

#include "collision/tables/angle_series.hpp"
#include "collision/tables/phase_series.hpp"
#include "collision/solver/impact.hpp"
#include "collision/tables/table.hpp"
#include "contact/lsd_parameters.hpp"

namespace stickslip::collision {

// γ nodes of an in-memory build (compute_table's grid for one scene).
// Near grazing β depends on μ cot γ, so the spacing also shrinks with 90° − γ: node spacing
// min(step, grazing_fraction·(90° − γ)) from γ = 0 up to 90° − grazing_gap, then the γ = 90° limit β = −1.
struct MapGrid {
  double step_deg = 0.25;
  double grazing_fraction = 0.02;
  double grazing_gap_deg = 0.01;
  double refine_window_deg = 0.5;  // added nodes ±window around each regime boundary (bisected to 1e-9°) …
  double refine_step_deg = 0.05;   // … at this spacing, and the boundary itself
  int phase_nodes = 16;            // verlet: first-touch phase nodes per step to start from (phase_series.hpp) …
  double phase_tolerance = 1e-2;   // … each interval bisected while linear interpolation misses β or e_n by more …
  double min_phase_width = 1e-4;   // … down to this width …
  int max_phase_nodes = 1024;      // … and at most this many nodes per contact kind (~80 kB each)
};

// The closest node to grazing incidence is 90° − gap: grid.grazing_gap_deg, or tenfold smaller until
// both contact kinds of the law are gross sliding there (down to kMinGrazingGapDeg). Throws
// contact::ParameterError naming "mu" when they still stick there (μ ≳ 1e7 at κ = 3/4).
inline constexpr double kMinGrazingGapDeg = 1e-6;
double map_grazing_gap_deg(const contact::LsdParameters& law, const MapGrid& grid = {});

// The table grid of a map's γ nodes (one series per contact kind), e.g. to write it as a CSV (for a
// verlet integrator the CSV holds the phase-averaged series of `stickslip table`, not the map).
TableGrid map_table_grid(const contact::LsdParameters& law, const IntegratorSettings& integrator,
                         const MapGrid& grid = {});

class CollisionMap {
 public:
  // From compute_table with the law's κ, μ, e_n, end rule, γ_t/γ_n and k_n, for pair and wall; for a
  // verlet integrator the solver at each phase node on the same γ nodes and reference regimes.
  // Needs damping_input = restitution (the tables' e_n target). Throws contact::ParameterError.
  static CollisionMap build(const contact::LsdParameters& law, const IntegratorSettings& integrator,
                            const MapGrid& grid = {});
  // The same with its own integrator for each contact kind (a DEM's one dt is a different number of
  // steps per t_c for pair and wall contacts).
  static CollisionMap build(const contact::LsdParameters& law, const IntegratorSettings& pair_integrator,
                            const IntegratorSettings& wall_integrator, const MapGrid& grid = {});
  // From a CSV written by `stickslip table` holding the law's series for pair and wall; refuses a
  // table made with another γ_t/γ_n, and a verlet table (its rows are means over phases, which no
  // contact of the DEM has). Regimes from the rows (AngleSeries::from_node_regimes).
  // Throws std::runtime_error (unreadable file) or contact::ParameterError (series absent).
  static CollisionMap from_csv(const std::string& table_path, const contact::LsdParameters& law);

  const PhaseSeries& phased(contact::ContactKind kind) const {
    return kind == contact::ContactKind::pair ? pair_ : wall_;
  }
  // The one series of a map that does not depend on the phase; throws std::logic_error for a verlet map.
  const AngleSeries& series(contact::ContactKind kind) const;
  // The outcome of a collision at impact angle γ whose first touch falls at fraction `phase` of a step
  // (ignored unless the map is phase-resolved).
  AngleSeries::Point at(contact::ContactKind kind, double angle_deg, double phase = 0.0) const {
    return phased(kind).at(angle_deg, phase);
  }
  bool phase_resolved() const { return pair_.phase_resolved() || wall_.phase_resolved(); }

  // How the map was made: source, integrator, steps, grid, law and code version, for output headers.
  const std::string& provenance() const { return provenance_; }
  double build_cpu_seconds() const { return build_cpu_seconds_; }  // CPU time of all threads

 private:
  CollisionMap(PhaseSeries pair, PhaseSeries wall, std::string provenance, double cpu_seconds);
  PhaseSeries pair_, wall_;
  std::string provenance_;
  double build_cpu_seconds_ = 0.0;
};

// The collision maps of this process, built once per law and settings (collision_map_cache.cpp): the
// points of a sweep that share a law share one build (~0.1 s of CPU, most of an event run's start).
// Keyed by every field of the law, of both integrators and of the grid, compared bit for bit, so a map
// is reused only where CollisionMap::build would make the same one. Thread-safe (sweep points run on
// threads; two threads asking for one key wait for one build); each caller gets its own copy, which it
// may evaluate on its thread. A build that throws is not kept: the next call tries again.
CollisionMap shared_collision_map(const contact::LsdParameters& law, const IntegratorSettings& pair_integrator,
                                  const IntegratorSettings& wall_integrator, const MapGrid& grid = {});
// The builds shared_collision_map has made in this process (for tests and benchmarks).
std::size_t shared_collision_map_builds();
// The most maps kept; past it the oldest is dropped (a reference map is ~10 kB, a phase-resolved one
// at most ~160 kB).
inline constexpr std::size_t kCollisionMapCacheSize = 64;

}  // namespace stickslip::collision
