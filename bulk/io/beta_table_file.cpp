// beta_table.csv of a run (run_files.hpp): β of the impact solver whose collisions the engine's
// contacts reproduce (Engine::map_integrator: velocity Verlet at the sampling stage's dt for the soft
// DEM, averaged over 16 touch phases; the collision map's solver for the event engine), pair and wall,
// for the plot of the bed's β against it (and BedValidation.BinaryPairBetaMatchesTheImpactSolver).
// The rows are computed in collision/ (collision::beta_table_rows); this file only formats them.
#include <sstream>

#include "bulk/io/run_files.hpp"

namespace stickslip::bulk {

std::string beta_table_csv(const std::string& header, const EngineDescription& engine,
                           const std::vector<collision::BetaTableRow>& rows) {
  const collision::IntegratorSettings& pair = engine.pair_map;
  std::ostringstream bt;
  bt << header << "# impact solver: " << collision::to_string(pair.integrator);
  if (pair.integrator == collision::Integrator::verlet)
    bt << ", dt = t_c/" << pair.steps_per_tc << " (pair), t_c/" << engine.wall_map.steps_per_tc
       << " (wall), beta averaged over " << collision::beta_table_phases(pair) << " touch phases (phase = (k + 0.5)/"
       << collision::beta_table_phases(pair) << ")";
  bt << "\nangle_deg,beta_pair,beta_pair_spread,beta_wall,beta_wall_spread\n";
  for (const auto& r : rows)
    bt << r.angle_deg << ',' << r.beta_pair << ',' << r.beta_pair_spread << ',' << r.beta_wall << ','
       << r.beta_wall_spread << '\n';
  return bt.str();
}

}  // namespace stickslip::bulk
