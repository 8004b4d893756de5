#pragma once
// Parameters of the linear spring–dashpot (LSD) law and the per-contact coefficients
// derived from them (docs/model.md#the-lsd-law). Equal solid spheres, I = m d²/10.
#include <string>
#include <string_view>

#include "common/parameter_error.hpp"

namespace stickslip::contact {

// When a contact ends (docs/model.md#contact-end-rules).
enum class EndRule {
  overlap,  // ends when the overlap returns to zero; F_n may turn attractive, |F_n| caps friction
  force,    // F_n clamped ≥ 0; ends when the repulsive force would vanish (raises e_n slightly)
};

// How the normal damping is specified.
enum class DampingInput {
  restitution,          // e_n is the target of every contact: γ_n calibrated for the contact's own m_eff
  gamma_per_unit_mass,  // γ_n given directly (LAMMPS gran/hooke/history): pair and wall then differ in e_n
};

enum class ContactKind { pair, wall };

std::string_view to_string(EndRule r);
std::string_view to_string(DampingInput d);
std::string_view to_string(ContactKind k);
EndRule end_rule_from_string(std::string_view s);            // throws ParameterError
ContactKind contact_kind_from_string(std::string_view s);    // throws ParameterError
DampingInput damping_input_from_string(std::string_view s);  // throws ParameterError

// The one refusal type of the code base (common/parameter_error.hpp), under its old name.
using ParameterError = stickslip::ParameterError;

struct LsdParameters {
  double k_n = 1.0e8;        // normal stiffness [m g / d]
  double kappa = 2.0 / 7.0;  // k_t / k_n
  double e_n = 0.95;         // target normal restitution (DampingInput::restitution)
  double gamma_n = 0.0;      // normal damping per unit effective mass [1/time] (gamma_per_unit_mass)
  DampingInput damping_input = DampingInput::restitution;
  double gamma_t_ratio = 0.0;  // γ_t / γ_n
  double mu = 0.5;             // Coulomb friction coefficient (0 allowed)
  EndRule end_rule = EndRule::overlap;
  double mass = 1.0;      // particle mass m
  double diameter = 1.0;  // particle diameter d
};

// Throws ParameterError for the first invalid field.
void validate(const LsdParameters& p);

// Everything one contact evaluation needs, precomputed per contact kind.
struct ContactCoefficients {
  double k_n = 0.0;
  double k_t = 0.0;
  double gamma_n = 0.0;  // normal damping per unit effective mass [1/time]
  double gamma_t = 0.0;  // tangential damping per unit effective mass [1/time]
  double mu = 0.0;
  double effective_mass = 0.0;  // m_i m_j / (m_i + m_j); a wall has infinite mass → m_i
  double radius_i = 0.0;        // centre of i to contact point
  double radius_j = 0.0;        // centre of j to contact point (0 for a wall: it does not spin)
};

// Solid-sphere inertia factor Î = 4I/(m d²) = 2/5.
inline constexpr double kInertiaFactor = 0.4;

ContactCoefficients coefficients(const LsdParameters& p, ContactKind kind);

// Derived time scales and restitution of one contact kind (closed forms: docs/model.md#the-lsd-law).
struct ContactTimescales {
  double omega_0 = 0.0;                   // √(k_n/m_eff)
  double damping_ratio = 0.0;             // ζ = γ_n/(2ω_0)
  double omega_d = 0.0;                   // ω_0 √(1 − ζ²)
  double contact_duration_overlap = 0.0;  // π/ω_d
  double contact_duration_force = 0.0;    // first time k_n δ + m_eff γ_n δ̇ = 0
  double restitution_overlap = 0.0;       // e_n of a frictionless contact, overlap rule
  double restitution_force = 0.0;         // e_n of a frictionless contact, force rule
  double omega_t_over_omega_0 = 0.0;      // √(κ (1+Î)/Î) = √(7κ/2) for solid spheres
  double contact_duration(EndRule r) const {
    return r == EndRule::overlap ? contact_duration_overlap : contact_duration_force;
  }
  double restitution(EndRule r) const { return r == EndRule::overlap ? restitution_overlap : restitution_force; }
};

ContactTimescales timescales(const LsdParameters& p, ContactKind kind);

// ζ = −ln e / √(π² + ln² e): damping ratio whose overlap-rule restitution is e.
double damping_ratio_for_restitution(double e_n);
// e_n = exp(−πζ/√(1−ζ²)) (overlap rule).
double restitution_overlap_rule(double damping_ratio);
// Force rule: the force k_n δ + m γ_n δ̇ vanishes at ω_d t* = π − atan2(2ζ√(1−ζ²), 1 − 2ζ²);
// e_n = −δ̇(t*)/δ̇(0) = exp(−ζω_0 t*) [ζ/√(1−ζ²) sin ω_d t* − cos ω_d t*].
double force_rule_phase(double damping_ratio);  // ω_d t*
double restitution_force_rule(double damping_ratio);

}  // namespace stickslip::contact
