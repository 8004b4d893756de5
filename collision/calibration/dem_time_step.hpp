#pragma once
// The time step a law needs in a soft DEM: the largest dt = t_c/N on a ladder of N for which the
// DEM's own collision (velocity Verlet, verlet.cpp) stays within a tolerance of the reference
// solver in β and e_n at every sampled impact angle and every sampled first-touch phase (a DEM
// meets all phases). The error of Verlet is not monotone in N near events, so a step counts only
// when it and the next two finer rungs all pass.
#include <functional>
#include <string_view>
#include <vector>

#include "collision/solver/impact.hpp"

namespace stickslip::collision {

struct DtSearchOptions {
  double tolerance = 0.01;                           // on |β − β_ref| and |e_n − e_n,ref|
  double min_angle_deg = 1.0, max_angle_deg = 89.0;  // the angle range checked (the data's)
  int angles = 24;                                   // uniform over the range, ends included
  int phases = 16;                                   // first touch at k/phases of a step, k = 0 … phases − 1
  double max_steps_per_tc = 1e4;
};

void validate(const DtSearchOptions& o);  // throws ParameterError

struct DtRung {
  double steps_per_tc = 0.0;
  double max_beta_error = 0.0, max_e_n_error = 0.0;  // over angles and phases
  double worst_angle_deg = 0.0;                      // where the larger of the two was largest
  bool stable = true;                                // false: below Verlet's stability limit, not run
};

struct DtSearchResult {
  DtSearchOptions options;
  bool reached = false;        // some N ≤ max_steps_per_tc passes (with its next two rungs)
  double steps_per_tc = 0.0;   // that smallest N
  double t_c = 0.0;            // of the law and contact (at law.k_n, law.mass)
  double dt = 0.0;             // t_c/N
  std::vector<DtRung> ladder;  // every rung evaluated, in increasing N
  double wall_seconds = 0.0;
};

// The ladder 10, 14, 20, 30, 50, 70, 100, … (1, 1.4, 2, 3, 5, 7 per decade) up to max_steps_per_tc.
std::vector<double> steps_ladder(double max_steps_per_tc);

// Called between two pieces of a long calibration (calibration.hpp, calibrate): stage, done, total.
using CalibrationProgress = std::function<void(std::string_view stage, long done, long total)>;

// progress("time step", rung, rungs) after each rung.
DtSearchResult required_steps_per_tc(const contact::LsdParameters& law, contact::ContactKind contact,
                                     const DtSearchOptions& options, const CalibrationProgress& progress = {});

}  // namespace stickslip::collision
