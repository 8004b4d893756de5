#pragma once
// The outcome algebra of one binary collision in the lab frame, for any unit normal n̂ (from i to j;
// for a wall from the particle to the wall, wall velocities subtracted, j ignored):
//   contact-point relative velocity G = v_ij + R(ω_i + ω_j) × n̂ = v_n n̂ + v_s   (wall: R ω_i × n̂),
//   e_n = −v_n'/v_n,  β = −v_s'·k̂/|v_s| with k̂ = v_s/|v_s|,  tan γ = |v_s|/v_n.
// measure() is the one definition of e_n, β and the energy terms of Tiwari, Bose & Kumaran,
// arXiv:2509.00474, eqs. (1)–(3); collision::measure_outcome is measure() at n̂ = +x.
// apply_collision() is its inverse: the instantaneous map of an LSD collision with given e_n, β.
#include "collision/solver/body_state.hpp"
#include "contact/lsd_parameters.hpp"
#include "contact/vec3.hpp"

namespace stickslip::collision {

// Normal approach rate and slip of the contact point (v_n > 0 approaching).
struct ContactPointVelocity {
  double normal = 0.0;  // v_n = v_ij·n̂
  Vec3 slip;            // v_s = v_ij − v_n n̂ + R(ω_i + ω_j) × n̂, tangent to n̂
  double speed() const { return std::sqrt(normal * normal + norm2(slip)); }  // |G|
  double angle_deg() const;                                                  // γ = atan2(|v_s|, v_n) in degrees
};
ContactPointVelocity contact_point_velocity(const BodyState& s, const Vec3& n, contact::ContactKind kind,
                                            double diameter);

// Post-collision state: v_n' = −e_n v_n and v_s' = −β v_s, from the impulse J = J_n n̂ + J_t on i
// (−J on j): J_n = −(1+e_n) m_eff v_n, J_t = −(1+β) m_t v_s with m_eff = m/2 (pair) or m (wall)
// and m_t = m_eff Î/(1+Î) (= m/7, 2m/7); Δv_i = J/m, Δv_j = −J/m, Δω_i = Δω_j = (R/I) n̂ × J
// (torque R n̂ × F_t on each sphere). Head-on (v_s = 0): J_t = 0 whatever β. j untouched for a wall.
// Meant for approaching contacts (v_n > 0); γ > 90° (separating) has no collision to apply.
BodyState apply_collision(const BodyState& pre, const Vec3& n, double e_n, double beta, contact::ContactKind kind,
                          double mass, double diameter);

// e_n, β, γ and the energy terms of one collision from its pre and post states.
struct Outcome {
  double e_n = 0.0;        // NaN when v_n = 0 (no collision)
  double beta = 0.0;       // −1 (smooth) when v_s = 0: β is undefined head-on
  double angle_deg = 0.0;  // γ of the pre-collision state
  double speed = 0.0;      // |G| of the pre-collision state; energies are in units of m|G|² (m if |G| = 0)
  EnergyTerms energy;
};
Outcome measure(const BodyState& pre, const BodyState& post, const Vec3& n, contact::ContactKind kind, double mass,
                double diameter);

}  // namespace stickslip::collision
