// `stickslip impact`'s options into the solver's inputs and its JSON (impact_request.hpp).
#include "app/impact_request.hpp"

#include "collision/solver/impact_json.hpp"

namespace stickslip::app {

namespace {
Vec3 spin_of(const char* name, const std::vector<double>& v) {
  if (v.empty()) return {};
  if (v.size() != 3)
    throw ParameterError(name, std::to_string(v.size()) + " numbers", "3 numbers (the spin's x, y, z)");
  return {v[0], v[1], v[2]};
}
}  // namespace

collision::ImpactSetup setup_of(const ImpactRequest& r) {
  collision::ImpactSetup setup = r.setup;
  setup.law = r.law;
  setup.law.end_rule = contact::end_rule_from_string(r.end_rule);
  if (r.gamma_n) {
    setup.law.damping_input = contact::DampingInput::gamma_per_unit_mass;
    setup.law.gamma_n = *r.gamma_n;  // validated with the law: negative or non-finite values are refused
  }
  setup.contact = contact::contact_kind_from_string(r.contact);
  setup.spin_i = spin_of("spin_i", r.spin_i);
  setup.spin_j = spin_of("spin_j", r.spin_j);
  return setup;
}

collision::IntegratorSettings settings_of(const ImpactRequest& r) {
  collision::IntegratorSettings settings = r.settings;
  settings.integrator = collision::integrator_from_string(r.integrator);
  return settings;
}

nlohmann::json impact_json(const ImpactRequest& r, const Provenance& inv) {
  // Both resolved before the solve: the first refusal names the option whatever its order.
  const collision::ImpactSetup setup = setup_of(r);
  const collision::IntegratorSettings settings = settings_of(r);
  nlohmann::json j = collision::to_json(collision::solve_impact(setup, settings));
  j["code_version"] = inv.version;
  j["command"] = inv.command_line;
  return j;
}

}  // namespace stickslip::app
