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
// Not safe for concurrent evaluation from several threads: copy the map per thread.
#include <string>

#include "collision/angle_series.hpp"
#include "collision/impact.hpp"
#include "collision/table.hpp"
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
  int verlet_phases = 16;          // verlet: mean over first-touch phases (p + 0.5)/phases of a step
};

// The table grid a map is built from (one series per contact kind), e.g. to write it as a CSV.
TableGrid map_table_grid(const contact::LsdParameters& law, const IntegratorSettings& integrator,
                         const MapGrid& grid = {});

class CollisionMap {
 public:
  // From compute_table with the law's κ, μ, e_n, end rule, γ_t/γ_n and k_n, for pair and wall.
  // Needs damping_input = restitution (the tables' e_n target). Throws contact::ParameterError.
  static CollisionMap build(const contact::LsdParameters& law, const IntegratorSettings& integrator,
                            const MapGrid& grid = {});
  // The same with its own integrator for each contact kind (a DEM's one dt is a different number of
  // steps per t_c for pair and wall contacts).
  static CollisionMap build(const contact::LsdParameters& law, const IntegratorSettings& pair_integrator,
                            const IntegratorSettings& wall_integrator, const MapGrid& grid = {});
  // From a CSV written by `stickslip table` holding the law's series for pair and wall; refuses a
  // table made with another γ_t/γ_n. Regimes from the rows (AngleSeries::from_node_regimes).
  // Throws std::runtime_error (unreadable file) or contact::ParameterError (series absent).
  static CollisionMap from_csv(const std::string& table_path, const contact::LsdParameters& law);

  const AngleSeries& series(contact::ContactKind kind) const {
    return kind == contact::ContactKind::pair ? pair_ : wall_;
  }
  AngleSeries::Point at(contact::ContactKind kind, double angle_deg) const { return series(kind).at(angle_deg); }

  // How the map was made: source, integrator, steps, grid, law and code version, for output headers.
  const std::string& provenance() const { return provenance_; }
  double build_cpu_seconds() const { return build_cpu_seconds_; }  // CPU time of all threads

 private:
  CollisionMap(AngleSeries pair, AngleSeries wall, std::string provenance, double cpu_seconds);
  AngleSeries pair_, wall_;
  std::string provenance_;
  double build_cpu_seconds_ = 0.0;
};

}  // namespace stickslip::collision
