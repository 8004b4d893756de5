#pragma once
// What one collision's outcome is made of, for the solvers (impact.hpp) and for the lab-frame
// collision rule (outcome.hpp) alike: the bodies' velocities and spins, the regime of the contact
// and the energy terms of the paper's eqs. (1)–(3).
#include <string_view>

#include "contact/vec3.hpp"

namespace stickslip::collision {

enum class Regime { gross_sliding, stick_slip, sticking };
std::string_view to_string(Regime r);
Regime regime_from_string(std::string_view s);  // throws contact::ParameterError

// Kinematic state of the two bodies (j unused for a wall, which does not move in this frame).
struct BodyState {
  Vec3 v_i, v_j, omega_i, omega_j;
};

// Energy terms of the paper's eqs. (1)–(3), in units of m|G|² (speeds scaled by |G|, spins by 2|G|/d).
struct EnergyTerms {
  double delta_translational = 0.0;  // measured post − pre, both bodies
  double delta_rotational = 0.0;     // measured post − pre
  double delta_total = 0.0;          // ΔE (post − pre, ≤ 0)
  double exchange = 0.0;             // E_exch = η₂ |Ω_ij · (n̂ × G)|, zero without pre-collision spin
  double theta = 0.0;                // Θ = E_exch / |ΔE|  (0 when ΔE = 0)
  double delta_total_formula = 0.0;  // eq. (3) from the pre-collision state, e_n and β (wall: reduced mass m)
  double tangential_loss = 0.0;      // −(tangential term of eq. (3)) ≥ 0: the paper's Fig. 5a ΔE
};

}  // namespace stickslip::collision
