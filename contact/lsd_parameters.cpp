#include "contact/lsd_parameters.hpp"

#include <cmath>
#include <numbers>

namespace stickslip::contact {

namespace {
std::string format_value(double v) { return ParameterError::format(v); }
}  // namespace

std::string_view to_string(EndRule r) { return r == EndRule::overlap ? "overlap" : "force"; }
std::string_view to_string(DampingInput d) {
  return d == DampingInput::restitution ? "restitution" : "gamma_per_unit_mass";
}
std::string_view to_string(ContactKind k) { return k == ContactKind::pair ? "pair" : "wall"; }

EndRule end_rule_from_string(std::string_view s) {
  if (s == "overlap") return EndRule::overlap;
  if (s == "force") return EndRule::force;
  throw ParameterError("end_rule", std::string(s), "overlap | force");
}

DampingInput damping_input_from_string(std::string_view s) {
  if (s == "restitution") return DampingInput::restitution;
  if (s == "gamma_per_unit_mass") return DampingInput::gamma_per_unit_mass;
  throw ParameterError("damping_input", std::string(s), "restitution | gamma_per_unit_mass");
}

ContactKind contact_kind_from_string(std::string_view s) {
  if (s == "pair") return ContactKind::pair;
  if (s == "wall") return ContactKind::wall;
  throw ParameterError("contact", std::string(s), "pair | wall");
}

void validate(const LsdParameters& p) {
  auto require = [](const char* name, double v, bool ok, const char* allowed) {
    if (!std::isfinite(v) || !ok) throw ParameterError(name, v, allowed);
  };
  require("k_n", p.k_n, p.k_n > 0, "finite, > 0");
  require("kappa", p.kappa, p.kappa > 0, "finite, > 0");
  // The convention's own damping field is range-checked; the other one is unused but still
  // recorded in every output, so it must at least be finite.
  if (p.damping_input == DampingInput::restitution) {
    require("e_n", p.e_n, p.e_n > 0 && p.e_n <= 1, "(0, 1]");
    require("gamma_n", p.gamma_n, true, "finite (unused with damping_input = restitution)");
  } else {
    require("gamma_n", p.gamma_n, p.gamma_n >= 0, "finite, >= 0 and below critical damping");
    require("e_n", p.e_n, true, "finite (unused with damping_input = gamma_per_unit_mass)");
  }
  require("gamma_t_ratio", p.gamma_t_ratio, p.gamma_t_ratio >= 0, "finite, >= 0");
  require("mu", p.mu, p.mu >= 0, "finite, >= 0");
  require("mass", p.mass, p.mass > 0, "finite, > 0");
  require("diameter", p.diameter, p.diameter > 0, "finite, > 0");
  if (p.damping_input == DampingInput::gamma_per_unit_mass) {
    // The lightest contact (the pair, m_eff = m/2) has the largest ω_0 and so the smallest ζ;
    // the wall (m_eff = m) must still be underdamped for a contact to end under the overlap rule.
    const double zeta_wall = p.gamma_n / (2.0 * std::sqrt(p.k_n / p.mass));
    if (zeta_wall >= 1.0)
      throw ParameterError("gamma_n", p.gamma_n,
                           "below critical damping of the wall contact, gamma_n < 2*sqrt(k_n/m) = " +
                               format_value(2.0 * std::sqrt(p.k_n / p.mass)));
  }
}

double damping_ratio_for_restitution(double e_n) {
  const double l = std::log(e_n);
  return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

double restitution_overlap_rule(double zeta) {
  return std::exp(-std::numbers::pi * zeta / std::sqrt(1.0 - zeta * zeta));
}

double force_rule_phase(double zeta) {
  const double s = std::sqrt(1.0 - zeta * zeta);
  return std::numbers::pi - std::atan2(2.0 * zeta * s, 1.0 - 2.0 * zeta * zeta);
}

double restitution_force_rule(double zeta) {
  const double s = std::sqrt(1.0 - zeta * zeta);
  const double phase = force_rule_phase(zeta);
  return std::exp(-zeta / s * phase) * (zeta / s * std::sin(phase) - std::cos(phase));
}

ContactCoefficients coefficients(const LsdParameters& p, ContactKind kind) {
  ContactCoefficients c;
  c.effective_mass = kind == ContactKind::pair ? 0.5 * p.mass : p.mass;
  c.k_n = p.k_n;
  c.k_t = p.kappa * p.k_n;
  const double omega_0 = std::sqrt(p.k_n / c.effective_mass);
  c.gamma_n = p.damping_input == DampingInput::restitution
                  ? 2.0 * damping_ratio_for_restitution(p.e_n) * omega_0  // γ_n = 2ζω_0
                  : p.gamma_n;
  c.gamma_t = p.gamma_t_ratio * c.gamma_n;
  c.mu = p.mu;
  c.radius_i = 0.5 * p.diameter;
  c.radius_j = kind == ContactKind::pair ? 0.5 * p.diameter : 0.0;
  return c;
}

ContactTimescales timescales(const LsdParameters& p, ContactKind kind) {
  const ContactCoefficients c = coefficients(p, kind);
  ContactTimescales t;
  t.omega_0 = std::sqrt(c.k_n / c.effective_mass);
  t.damping_ratio = c.gamma_n / (2.0 * t.omega_0);
  t.omega_d = t.omega_0 * std::sqrt(1.0 - t.damping_ratio * t.damping_ratio);
  t.contact_duration_overlap = std::numbers::pi / t.omega_d;
  t.contact_duration_force = force_rule_phase(t.damping_ratio) / t.omega_d;
  t.restitution_overlap = restitution_overlap_rule(t.damping_ratio);
  t.restitution_force = restitution_force_rule(t.damping_ratio);
  t.omega_t_over_omega_0 = std::sqrt(p.kappa * (1.0 + kInertiaFactor) / kInertiaFactor);
  return t;
}

}  // namespace stickslip::contact
