// β of the impact solver against the impact angle, per contact kind (beta_table.hpp).
#include "collision/tables/beta_table.hpp"

#include <algorithm>

namespace stickslip::collision {

int beta_table_phases(const IntegratorSettings& pair) { return pair.integrator == Integrator::verlet ? 16 : 1; }

namespace {

struct PhaseMean {
  double mean, spread;
};

// The mean and spread of β over `phases` first-touch phases (k + 0.5)/phases of one contact.
PhaseMean beta_over_phases(const ImpactSetup& setup, IntegratorSettings is, int phases) {
  double sum = 0, lo = 1e9, hi = -1e9;
  for (int k = 0; k < phases; ++k) {
    is.phase = (k + 0.5) / phases;
    const double b = solve_impact(setup, is).beta;
    sum += b;
    lo = std::min(lo, b);
    hi = std::max(hi, b);
  }
  return {sum / phases, hi - lo};
}

}  // namespace

std::vector<BetaTableRow> beta_table_rows(const contact::LsdParameters& law, const IntegratorSettings& pair,
                                          const IntegratorSettings& wall) {
  const int phases = beta_table_phases(pair);
  std::vector<BetaTableRow> rows;
  for (double angle = 1.0; angle < 90.0; angle += 2.0) {
    ImpactSetup setup;
    setup.law = law;
    setup.angle_deg = angle;
    setup.contact = contact::ContactKind::pair;
    const PhaseMean p = beta_over_phases(setup, pair, phases);
    setup.contact = contact::ContactKind::wall;
    const PhaseMean w = beta_over_phases(setup, wall, phases);
    rows.push_back({angle, p.mean, p.spread, w.mean, w.spread});
  }
  return rows;
}

}  // namespace stickslip::collision
