#include "collision/solver/outcome.hpp"

#include <cmath>
#include <numbers>

namespace stickslip::collision {

using contact::ContactKind;

namespace {
// j's share of the relative motion: 1 for a pair, 0 for a wall (which is ignored).
double partner(ContactKind kind) { return kind == ContactKind::pair ? 1.0 : 0.0; }
}  // namespace

double ContactPointVelocity::angle_deg() const { return std::atan2(norm(slip), normal) * 180.0 / std::numbers::pi; }

ContactPointVelocity contact_point_velocity(const BodyState& s, const Vec3& n, ContactKind kind, double diameter) {
  const double R = 0.5 * diameter, pj = partner(kind);
  const Vec3 v = s.v_i - pj * s.v_j;
  ContactPointVelocity c;
  c.normal = dot(v, n);
  c.slip = v - c.normal * n + cross(R * s.omega_i + (pj * R) * s.omega_j, n);
  return c;
}

BodyState apply_collision(const BodyState& pre, const Vec3& n, double e_n, double beta, ContactKind kind, double mass,
                          double diameter) {
  const bool pair = kind == ContactKind::pair;
  const double R = 0.5 * diameter;
  const double inertia = contact::kInertiaFactor * mass * R * R;  // I = m d²/10
  const double I_hat = contact::kInertiaFactor;
  const double m_eff = pair ? 0.5 * mass : mass;
  const double m_t = m_eff * I_hat / (1.0 + I_hat);  // tangential effective mass m/7 (pair), 2m/7 (wall)
  const ContactPointVelocity g = contact_point_velocity(pre, n, kind, diameter);
  // Δv_n = J_n/m_eff and Δv_s = J_t/m_t: the translational and rotational shares of the relative change.
  const Vec3 J = (-(1.0 + e_n) * m_eff * g.normal) * n + (-(1.0 + beta) * m_t) * g.slip;
  const Vec3 dv = J / mass;
  // n̂ × J_n = 0 exactly in algebra but not in floating point: β = −1 (smooth, no tangential impulse)
  // leaves the spins exactly as they were.
  const Vec3 dw = beta == -1.0 ? Vec3{} : (R / inertia) * cross(n, J);
  BodyState post = pre;
  post.v_i += dv;
  post.omega_i += dw;
  if (pair) {
    post.v_j -= dv;
    post.omega_j += dw;  // the same torque R n̂ × F_t acts on both spheres
  }
  return post;
}

Outcome measure(const BodyState& pre, const BodyState& post, const Vec3& n, ContactKind kind, double mass,
                double diameter) {
  const bool pair = kind == ContactKind::pair;
  const double R = 0.5 * diameter;
  const double inertia = contact::kInertiaFactor * mass * R * R;
  const ContactPointVelocity g0 = contact_point_velocity(pre, n, kind, diameter);
  const ContactPointVelocity g1 = contact_point_velocity(post, n, kind, diameter);
  Outcome o;
  o.e_n = -g1.normal / g0.normal;
  const double slip2 = norm2(g0.slip);
  o.beta = slip2 > 0 ? -dot(g1.slip, g0.slip) / slip2 : -1.0;
  o.angle_deg = g0.angle_deg();
  o.speed = g0.speed();

  auto kinetic = [&](const BodyState& b, double& tr, double& rot) {
    tr = 0.5 * mass * norm2(b.v_i) + (pair ? 0.5 * mass * norm2(b.v_j) : 0.0);
    rot = 0.5 * inertia * norm2(b.omega_i) + (pair ? 0.5 * inertia * norm2(b.omega_j) : 0.0);
  };
  double tr0, rot0, tr1, rot1;
  kinetic(pre, tr0, rot0);
  kinetic(post, tr1, rot1);
  const double speed = o.speed > 0 ? o.speed : 1.0;
  const double unit = mass * speed * speed;  // energies in units of m|G|²
  EnergyTerms& e = o.energy;
  e.delta_translational = (tr1 - tr0) / unit;
  e.delta_rotational = (rot1 - rot0) / unit;
  e.delta_total = e.delta_translational + e.delta_rotational;
  // Eqs. (1)–(3), normalised: g = v_s/|G| (= n̂ × G up to a rotation by 90° about n̂, same norm),
  // Ω_ij = R(ω_i + ω_j)/|G|. E_exch = η₂ |Ω_ij · (n̂ × g)|, η₂ = ½(1+β) Î/(1+Î) for a pair. A wall
  // has infinite mass: the reduced mass is m instead of m/2, the tangential impulse and so η₂ are
  // doubled, and eq. (3) has ½ where the pair has ¼.
  const double I_hat = contact::kInertiaFactor;
  const double reduced = pair ? 0.5 : 1.0;  // reduced mass over m
  const double eta2 = reduced * (1.0 + o.beta) * I_hat / (1.0 + I_hat);
  const Vec3 gs = g0.slip / speed;
  const Vec3 Omega = (R / speed) * (pre.omega_i + (pair ? pre.omega_j : Vec3{}));
  e.exchange = eta2 * std::abs(dot(Omega, cross(n, gs)));
  e.theta = e.delta_total != 0.0 ? e.exchange / std::abs(e.delta_total) : 0.0;
  const double gn = g0.normal / speed;
  e.tangential_loss = I_hat / (1 + I_hat) * 0.5 * reduced * (1 - o.beta * o.beta) * norm2(gs);
  e.delta_total_formula = -0.5 * reduced * (1 - o.e_n * o.e_n) * gn * gn - e.tangential_loss;
  return o;
}

}  // namespace stickslip::collision
