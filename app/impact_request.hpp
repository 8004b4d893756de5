#pragma once
// The options of `stickslip impact` as given, turned into the impact solver's inputs and its JSON
// output: one function for the command line and the Python module, so both refuse the same inputs
// with the same words and print the same fields.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "collision/solver/impact.hpp"
#include "common/provenance.hpp"

namespace stickslip::app {

struct ImpactRequest {
  contact::LsdParameters law;        // kappa, mu, e_n, gamma_t_ratio, k_n as given
  std::string end_rule = "overlap";  // overlap | force
  std::optional<double> gamma_n;     // given: the LAMMPS convention (overrides e_n), whatever its value
  std::string contact = "pair", integrator = "reference";
  collision::ImpactSetup setup;            // angle_deg, speed
  collision::IntegratorSettings settings;  // steps_per_tc, phase, rtol
  std::vector<double> spin_i, spin_j;      // empty, or 3 numbers
};

// The solver's inputs; throws ParameterError naming the first bad option.
collision::ImpactSetup setup_of(const ImpactRequest& r);
collision::IntegratorSettings settings_of(const ImpactRequest& r);

// The impact solved and written as `stickslip impact` prints it (README "impact output"), with the
// code version and the command that asked for it.
nlohmann::json impact_json(const ImpactRequest& r, const Provenance& inv);

}  // namespace stickslip::app
