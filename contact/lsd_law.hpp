#pragma once
// The linear spring–dashpot contact law: the one evaluator that the impact solver and the
// bed's pair loop both call. It knows nothing of neighbour search or time integration.
//
// Conventions (docs/model.md#sign-conventions, docs/model.md#the-lsd-law):
//   n̂ points from the centre of i to the centre of j (for a wall: from the particle to the wall);
//   overlap δ = R_i + R_j − |r_ij| (wall: R_i − distance to the wall plane);
//   v_ij = v_i − v_j (wall: v_i − v_wall); normal approach rate v_n = v_ij·n̂;
//   slip velocity of the contact point v_s = v_ij − v_n n̂ + (R_i ω_i + R_j ω_j) × n̂.
//   Normal force on i:   −n̂ (k_n δ + m_eff γ_n v_n)                    (F_n > 0 is repulsive)
//   Tangential on i:     F_t = −k_t ξ − m_eff γ_t v_s, |F_t| ≤ μ|F_n| (Coulomb cap, history reset)
//   Torques:             τ_i = R_i n̂ × F_t,  τ_j = R_j n̂ × F_t;      force on j = −force on i.
//
// Features a scene does not use are compiled out: LsdLaw<friction, tangential_damping, rule>.
#include <cmath>
#include <type_traits>
#include <utility>

#include "contact/lsd_parameters.hpp"
#include "contact/vec3.hpp"

namespace stickslip::contact {

// Geometry and motion of one contact at one instant.
struct ContactState {
  Vec3 normal;             // n̂, unit
  double overlap = 0.0;    // δ
  Vec3 relative_velocity;  // v_ij
  Vec3 omega_i;
  Vec3 omega_j;  // zero for a wall
};

struct ContactKinematics {
  double normal_velocity = 0.0;  // v_n = v_ij·n̂ (> 0 approaching)
  Vec3 slip_velocity;            // v_s, in the tangent plane
};

struct ContactForce {
  Vec3 force_on_i;  // force on j is −force_on_i
  Vec3 torque_on_i;
  Vec3 torque_on_j;
  double normal_force = 0.0;  // signed F_n (> 0 repulsive); the force rule clamps it to ≥ 0
  Vec3 tangential_force;
  bool sliding = false;  // the Coulomb cap was active
};

// v_n and v_s of the contact point.
inline ContactKinematics contact_kinematics(const ContactCoefficients& c, const ContactState& s) {
  ContactKinematics k;
  k.normal_velocity = dot(s.relative_velocity, s.normal);
  const Vec3 tangential = s.relative_velocity - k.normal_velocity * s.normal;
  k.slip_velocity = tangential + cross(c.radius_i * s.omega_i + c.radius_j * s.omega_j, s.normal);
  return k;
}

// Signed normal force magnitude k_n δ + m_eff γ_n v_n; the force rule never lets it turn attractive.
template <EndRule Rule>
inline double normal_force(const ContactCoefficients& c, double overlap, double normal_velocity) {
  const double f = c.k_n * overlap + c.effective_mass * c.gamma_n * normal_velocity;
  if constexpr (Rule == EndRule::force) return f > 0.0 ? f : 0.0;
  return f;
}

// LAMMPS gran/hooke/history history update: accumulate v_s dt, then drop the normal component
// so the spring stays in the current tangent plane.
inline void advance_tangential_history(Vec3& history, const Vec3& slip_velocity, const Vec3& normal, double dt) {
  history += dt * slip_velocity;
  history -= dot(history, normal) * normal;
}

// Trial (uncapped) tangential force −k_t ξ − m_eff γ_t v_s.
template <bool TangentialDamping>
inline Vec3 tangential_trial_force(const ContactCoefficients& c, const Vec3& history, const Vec3& slip_velocity) {
  Vec3 f = -c.k_t * history;
  if constexpr (TangentialDamping) f -= (c.effective_mass * c.gamma_t) * slip_velocity;
  return f;
}

// Coulomb cap |F_t| ≤ μ|F_n|: when exceeded, scale the force onto the cap and reset the history
// so that spring + damper give exactly the capped force. Returns true when the cap was active.
template <bool TangentialDamping>
inline bool coulomb_cap(const ContactCoefficients& c, double normal_force_value, const Vec3& slip_velocity,
                        Vec3& history, Vec3& tangential_force) {
  const double cap = c.mu * (normal_force_value < 0.0 ? -normal_force_value : normal_force_value);
  const double f2 = norm2(tangential_force);
  if (f2 <= cap * cap) return false;
  const double scale = cap / std::sqrt(f2);
  tangential_force *= scale;
  // ξ = −(F_t + m_eff γ_t v_s)/k_t so that −k_t ξ − m_eff γ_t v_s = F_t at the cap.
  Vec3 damper;
  if constexpr (TangentialDamping) damper = (c.effective_mass * c.gamma_t) * slip_velocity;
  history = -(tangential_force + damper) / c.k_t;
  return true;
}

template <bool Friction, bool TangentialDamping, EndRule Rule>
struct LsdLaw {
  static_assert(Friction || !TangentialDamping, "tangential damping needs the tangential law");
  static constexpr bool friction = Friction;
  static constexpr bool tangential_damping = TangentialDamping;
  static constexpr EndRule end_rule = Rule;

  // One evaluation at the state `s`, advancing the history by `dt` first (dt = 0 evaluates the
  // force of the given history: what continuous-time integrators need).
  static ContactForce evaluate(const ContactCoefficients& c, const ContactState& s, Vec3& history, double dt) {
    ContactForce out;
    const ContactKinematics k = contact_kinematics(c, s);
    out.normal_force = normal_force<Rule>(c, s.overlap, k.normal_velocity);
    out.force_on_i = -out.normal_force * s.normal;
    if constexpr (Friction) {
      advance_tangential_history(history, k.slip_velocity, s.normal, dt);
      out.tangential_force = tangential_trial_force<TangentialDamping>(c, history, k.slip_velocity);
      out.sliding = coulomb_cap<TangentialDamping>(c, out.normal_force, k.slip_velocity, history, out.tangential_force);
      out.force_on_i += out.tangential_force;
      const Vec3 lever = cross(s.normal, out.tangential_force);
      out.torque_on_i = c.radius_i * lever;
      out.torque_on_j = c.radius_j * lever;
    }
    return out;
  }

  // Whether the contact has ended at this state (only meaningful once it has begun).
  static bool contact_ended(const ContactCoefficients& c, const ContactState& s) {
    if (s.overlap <= 0.0) return true;
    if constexpr (Rule == EndRule::force) {
      const double v_n = dot(s.relative_velocity, s.normal);
      return c.k_n * s.overlap + c.effective_mass * c.gamma_n * v_n <= 0.0;
    }
    return false;
  }
};

// Calls f(LsdLaw<...>{}) with the law composed for this parameter set: friction only when μ > 0,
// tangential damping only when γ_t > 0. The choice is made once per scene, not per contact.
template <class F>
decltype(auto) with_lsd_law(const LsdParameters& p, F&& f) {
  const bool friction = p.mu > 0.0;
  const bool damping = friction && p.gamma_t_ratio > 0.0;
  auto pick_rule = [&](auto friction_tag, auto damping_tag) -> decltype(auto) {
    constexpr bool Fr = decltype(friction_tag)::value;
    constexpr bool Td = decltype(damping_tag)::value;
    if (p.end_rule == EndRule::overlap) return f(LsdLaw<Fr, Td, EndRule::overlap>{});
    return f(LsdLaw<Fr, Td, EndRule::force>{});
  };
  using T = std::true_type;
  using N = std::false_type;
  if (!friction) return pick_rule(N{}, N{});
  if (!damping) return pick_rule(T{}, N{});
  return pick_rule(T{}, T{});
}

}  // namespace stickslip::contact
