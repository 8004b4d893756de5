#include "collision/solver/impact_json.hpp"

#include <nlohmann/json.hpp>

namespace stickslip::collision {

namespace {
nlohmann::json vec(const Vec3& v) { return {v.x, v.y, v.z}; }
nlohmann::json bodies(const BodyState& b, bool pair) {
  nlohmann::json j{{"v_i", vec(b.v_i)}, {"omega_i", vec(b.omega_i)}};
  if (pair) {
    j["v_j"] = vec(b.v_j);
    j["omega_j"] = vec(b.omega_j);
  }
  return j;
}
}  // namespace

nlohmann::json to_json(const ImpactSetup& s) {
  const auto& l = s.law;
  nlohmann::json j{{"kappa", l.kappa},
                   {"mu", l.mu},
                   {"damping_input", contact::to_string(l.damping_input)},
                   {"gamma_t_ratio", l.gamma_t_ratio},
                   {"end_rule", contact::to_string(l.end_rule)},
                   {"k_n", l.k_n},
                   {"mass", l.mass},
                   {"diameter", l.diameter},
                   {"contact", contact::to_string(s.contact)},
                   {"angle_deg", s.angle_deg},
                   {"speed", s.speed},
                   {"spin_i", vec(s.spin_i)},
                   {"spin_j", vec(s.spin_j)}};
  if (l.damping_input == contact::DampingInput::restitution)
    j["e_n_target"] = l.e_n;
  else
    j["gamma_n"] = l.gamma_n;
  return j;
}

nlohmann::json to_json(const IntegratorSettings& s) {
  nlohmann::json j{{"name", to_string(s.integrator)}};
  if (s.integrator == Integrator::verlet) {
    j["steps_per_tc"] = s.steps_per_tc;
    j["phase"] = s.phase;
  } else if (s.integrator != Integrator::reference) {
    j["rtol"] = s.rtol;
    j["atol_scale"] = s.atol_scale;
  }
  return j;
}

nlohmann::json to_json(const ImpactResult& r) {
  const bool pair = r.setup.contact == contact::ContactKind::pair;
  nlohmann::json phases = nlohmann::json::array();
  for (const auto& p : r.phases) phases.push_back({{"t_start", p.t_start}, {"t_end", p.t_end}, {"sliding", p.sliding}});
  return {{"inputs", to_json(r.setup)},
          {"integrator", to_json(r.settings)},
          {"e_n", r.e_n},
          {"beta", r.beta},
          {"beta_limit_angle_deg", r.beta_limit_angle_deg},
          {"regime", to_string(r.regime)},
          {"sliding_fraction", r.sliding_fraction},
          {"contact_duration", r.contact_duration},
          {"contact_duration_over_tc", r.contact_duration_over_tc},
          {"nominal_tc", r.nominal_tc},
          {"walton_beta", walton_beta(r.setup.law.mu, r.e_n, r.setup.angle_deg)},
          {"energy",
           {{"units", "m |G|^2, G = pre-collision contact-point relative velocity"},
            {"delta_translational", r.energy.delta_translational},
            {"delta_rotational", r.energy.delta_rotational},
            {"delta_E", r.energy.delta_total},
            {"delta_E_eq3", pair ? nlohmann::json(r.energy.delta_total_formula) : nlohmann::json(nullptr)},
            {"E_exch", r.energy.exchange},
            {"theta", r.energy.theta}}},
          {"pre", bodies(r.pre, pair)},
          {"post", bodies(r.post, pair)},
          {"phases", phases},
          {"steps", r.steps},
          {"rhs_evaluations", r.rhs_evaluations},
          {"wall_seconds", r.wall_seconds}};
}

}  // namespace stickslip::collision
