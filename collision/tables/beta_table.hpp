#pragma once
// The β of the impact solver whose collisions a bed's contacts reproduce, against the impact angle,
// for the plot of a bed's β against it (a bed run's beta_table.csv). For velocity Verlet β depends on
// the first-touch phase of the contact within a step, so each row is the mean over 16 phases
// (phase = (k + 0.5)/16) with the spread max − min; the other integrators have no phase (one solve).
#include <vector>

#include "collision/solver/impact.hpp"
#include "contact/lsd_parameters.hpp"

namespace stickslip::collision {

struct BetaTableRow {
  double angle_deg = 0.0;
  double beta_pair = 0.0, beta_pair_spread = 0.0;  // mean over the phases, max − min
  double beta_wall = 0.0, beta_wall_spread = 0.0;
};

// Touch phases per row: 16 when the pair contact's integrator is velocity Verlet, else 1.
int beta_table_phases(const IntegratorSettings& pair);

// γ = 1°, 3°, …, 89°: 45 rows of `law` with `pair` for pair contacts and `wall` for wall contacts.
std::vector<BetaTableRow> beta_table_rows(const contact::LsdParameters& law, const IntegratorSettings& pair,
                                          const IntegratorSettings& wall);

}  // namespace stickslip::collision
