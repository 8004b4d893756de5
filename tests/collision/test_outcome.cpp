// The instantaneous collision map apply_collision against its inverse measure(), the conservation
// laws, eq. (3) of Tiwari, Bose & Kumaran, arXiv:2509.00474, and the impact solvers' post states.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "collision/solver/outcome.hpp"
#include "tests/collision/impact_fixtures.hpp"

namespace {
using namespace stickslip;
using namespace stickslip::collision;
using contact::ContactKind;

constexpr double kMass = 1.3, kDiameter = 0.8;  // not 1: the algebra must carry m and d
const double kInertia = contact::kInertiaFactor * kMass * 0.25 * kDiameter * kDiameter;

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  const Vec3 v{g(rng), g(rng), g(rng)};
  return v / norm(v);
}

Vec3 random_vec(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}

struct Case {
  BodyState pre;
  Vec3 n;
  ContactKind kind;
  double e_n, beta;
};

// A random approaching contact with spins of the order of |G|/R; n̂ flipped when separating.
Case random_case(std::mt19937_64& rng, ContactKind kind) {
  Case c;
  c.kind = kind;
  c.pre = {random_vec(rng, 1.0), random_vec(rng, 1.0), random_vec(rng, 2.0 / kDiameter),
           random_vec(rng, 2.0 / kDiameter)};
  if (kind == ContactKind::wall) c.pre.v_j = c.pre.omega_j = Vec3{};
  c.n = random_unit(rng);
  if (contact_point_velocity(c.pre, c.n, kind, kDiameter).normal < 0) c.n = -c.n;
  std::uniform_real_distribution<double> u(0, 1);
  c.e_n = 0.05 + 0.95 * u(rng);
  c.beta = -1 + 2 * u(rng);
  return c;
}

double kinetic(const BodyState& b, ContactKind kind) {
  const double e = 0.5 * kMass * norm2(b.v_i) + 0.5 * kInertia * norm2(b.omega_i);
  return kind == ContactKind::pair ? e + 0.5 * kMass * norm2(b.v_j) + 0.5 * kInertia * norm2(b.omega_j) : e;
}

// Σ m r × v + I ω about the contact point, r_i = −R n̂, r_j = +R n̂ (r_i − r_j = −d n̂).
Vec3 angular_momentum(const BodyState& b, const Vec3& n, ContactKind kind) {
  const double R = 0.5 * kDiameter;
  Vec3 L = kMass * cross(-R * n, b.v_i) + kInertia * b.omega_i;
  if (kind == ContactKind::pair) L += kMass * cross(R * n, b.v_j) + kInertia * b.omega_j;
  return L;
}

double max_abs_diff(const Vec3& a, const Vec3& b) {
  return std::max({std::abs(a.x - b.x), std::abs(a.y - b.y), std::abs(a.z - b.z)});
}

double max_abs_diff(const BodyState& a, const BodyState& b) {
  return std::max({max_abs_diff(a.v_i, b.v_i), max_abs_diff(a.v_j, b.v_j), max_abs_diff(a.omega_i, b.omega_i),
                   max_abs_diff(a.omega_j, b.omega_j)});
}

TEST(Outcome, MeasureInvertsApplyCollision) {
  std::mt19937_64 rng(7);
  for (ContactKind kind : {ContactKind::pair, ContactKind::wall}) {
    for (int i = 0; i < 2000; ++i) {
      const Case c = random_case(rng, kind);
      const BodyState post = apply_collision(c.pre, c.n, c.e_n, c.beta, kind, kMass, kDiameter);
      const Outcome o = measure(c.pre, post, c.n, kind, kMass, kDiameter);
      SCOPED_TRACE(testing::Message() << to_string(kind) << " case " << i << " gamma " << o.angle_deg);
      // e_n and β are ratios of v_n and v_s to their pre values: round-off of order ε|G| in the
      // velocities becomes ε|G|/v_n in e_n (grazing) and ε|G|/|v_s| in β (near head-on).
      const auto g0 = contact_point_velocity(c.pre, c.n, kind, kDiameter);
      const auto g1 = contact_point_velocity(post, c.n, kind, kDiameter);
      EXPECT_NEAR(o.e_n, c.e_n, 1e-13 * std::max(1.0, o.speed / g0.normal));
      EXPECT_NEAR(o.beta, c.beta, 1e-13 * std::max(1.0, o.speed / norm(g0.slip)));
      // v_s' stays on the pre-collision slip line: no component across k̂.
      EXPECT_LT(norm(g1.slip + c.beta * g0.slip), 1e-13 * o.speed);
      if (kind == ContactKind::wall) {
        EXPECT_EQ(post.v_j.x, 0.0);
        EXPECT_EQ(post.omega_j.z, 0.0);
      }
    }
  }
}

TEST(Outcome, PairConservesMomentumAndAngularMomentumAboutTheContactPoint) {
  std::mt19937_64 rng(11);
  for (int i = 0; i < 2000; ++i) {
    const Case c = random_case(rng, ContactKind::pair);
    const BodyState post = apply_collision(c.pre, c.n, c.e_n, c.beta, c.kind, kMass, kDiameter);
    const Vec3 p0 = kMass * (c.pre.v_i + c.pre.v_j), p1 = kMass * (post.v_i + post.v_j);
    EXPECT_LT(max_abs_diff(p0, p1), 1e-14) << i;
    EXPECT_LT(max_abs_diff(angular_momentum(c.pre, c.n, c.kind), angular_momentum(post, c.n, c.kind)), 1e-14) << i;
  }
}

TEST(Outcome, WallConservesTheParticlesAngularMomentumAboutTheContactPoint) {
  // The wall's impulse acts at the contact point: it exerts no torque about it.
  std::mt19937_64 rng(13);
  for (int i = 0; i < 2000; ++i) {
    const Case c = random_case(rng, ContactKind::wall);
    const BodyState post = apply_collision(c.pre, c.n, c.e_n, c.beta, c.kind, kMass, kDiameter);
    EXPECT_LT(max_abs_diff(angular_momentum(c.pre, c.n, c.kind), angular_momentum(post, c.n, c.kind)), 1e-14) << i;
    // and the normal momentum change is the wall's: m Δv_i·n̂ = −(1 + e_n) m v_n.
    const double vn = contact_point_velocity(c.pre, c.n, c.kind, kDiameter).normal;
    EXPECT_NEAR(dot(post.v_i - c.pre.v_i, c.n), -(1 + c.e_n) * vn, 1e-14) << i;
  }
}

TEST(Outcome, EnergyChangeIsEquationThree) {
  // ΔE = −(m_red/2)(1 − e_n²) v_n² − (Î/(1+Î))(m_red/2)(1 − β²)|v_s|², m_red = m/2 (pair) or m (wall).
  std::mt19937_64 rng(17);
  const double I_hat = contact::kInertiaFactor;
  for (ContactKind kind : {ContactKind::pair, ContactKind::wall}) {
    const double m_red = kind == ContactKind::pair ? 0.5 * kMass : kMass;
    for (int i = 0; i < 2000; ++i) {
      const Case c = random_case(rng, kind);
      const BodyState post = apply_collision(c.pre, c.n, c.e_n, c.beta, kind, kMass, kDiameter);
      const auto g = contact_point_velocity(c.pre, c.n, kind, kDiameter);
      const double closed = -0.5 * m_red * (1 - c.e_n * c.e_n) * g.normal * g.normal -
                            I_hat / (1 + I_hat) * 0.5 * m_red * (1 - c.beta * c.beta) * norm2(g.slip);
      const double dE = kinetic(post, kind) - kinetic(c.pre, kind);
      EXPECT_NEAR(dE, closed, 1e-13) << to_string(kind) << " " << i;
      EXPECT_LE(dE, 1e-15);
      const Outcome o = measure(c.pre, post, c.n, kind, kMass, kDiameter);
      const double unit = kMass * o.speed * o.speed;
      EXPECT_NEAR(o.energy.delta_total * unit, dE, 1e-13);
      EXPECT_NEAR(o.energy.delta_total_formula, o.energy.delta_total, 1e-13);
    }
  }
}

// The paper's Fig. 5a ΔE: the tangential term of eq. (3) as a loss, (Î/(1+Î))(m_red/2)(1 − β²)|v_s|²
// ((Î/(1+Î))(1 − β²)/4 |r̂ × G|² for a pair of unit mass). With e_n = 1 it is the whole loss.
TEST(Outcome, TangentialLossIsTheTangentialTermOfEquationThree) {
  std::mt19937_64 rng(23);
  const double I_hat = contact::kInertiaFactor;
  for (ContactKind kind : {ContactKind::pair, ContactKind::wall}) {
    const double m_red = kind == ContactKind::pair ? 0.5 * kMass : kMass;
    for (int i = 0; i < 500; ++i) {
      Case c = random_case(rng, kind);
      const auto g = contact_point_velocity(c.pre, c.n, kind, kDiameter);
      const double unit = kMass * (g.normal * g.normal + norm2(g.slip));
      const double closed = I_hat / (1 + I_hat) * 0.5 * m_red * (1 - c.beta * c.beta) * norm2(g.slip) / unit;
      const Outcome o = measure(c.pre, apply_collision(c.pre, c.n, c.e_n, c.beta, kind, kMass, kDiameter), c.n, kind,
                                kMass, kDiameter);
      EXPECT_NEAR(o.energy.tangential_loss, closed, 1e-12) << to_string(kind) << " " << i;
      EXPECT_GE(o.energy.tangential_loss, -1e-15);
      const Outcome elastic =
          measure(c.pre, apply_collision(c.pre, c.n, 1.0, c.beta, kind, kMass, kDiameter), c.n, kind, kMass, kDiameter);
      EXPECT_NEAR(elastic.energy.delta_total, -elastic.energy.tangential_loss, 1e-12) << to_string(kind) << " " << i;
    }
  }
}

// β = −1 is the smooth sphere: no tangential impulse, so the spins stay exactly what they were (a
// frictionless bed keeps ω ≡ 0 to the last bit; its K is KE_T/0, not KE_T over round-off).
TEST(Outcome, SmoothCollisionLeavesSpinsExactlyAlone) {
  std::mt19937_64 rng(29);
  int changed = 0;
  for (ContactKind kind : {ContactKind::pair, ContactKind::wall})
    for (int i = 0; i < 2000; ++i) {
      const Case c = random_case(rng, kind);
      const BodyState post = apply_collision(c.pre, c.n, c.e_n, -1.0, kind, kMass, kDiameter);
      changed += max_abs_diff(post.omega_i, c.pre.omega_i) != 0.0 || max_abs_diff(post.omega_j, c.pre.omega_j) != 0.0;
    }
  EXPECT_EQ(changed, 0);
}

TEST(Outcome, HeadOnIgnoresBetaAndLeavesSpinsAlone) {
  // n̂ = z and spins along n̂: v_s = 0 exactly. β = 0/0 must not leak NaN into the state.
  const Vec3 n{0, 0, 1};
  const BodyState pre{{0, 0, 0.7}, {0, 0, -0.4}, {0, 0, 1.5}, {0, 0, -0.3}};
  for (ContactKind kind : {ContactKind::pair, ContactKind::wall}) {
    const BodyState a = apply_collision(pre, n, 0.9, 0.3, kind, kMass, kDiameter);
    const BodyState b = apply_collision(pre, n, 0.9, -1.0, kind, kMass, kDiameter);
    EXPECT_EQ(max_abs_diff(a, b), 0.0);
    EXPECT_EQ(max_abs_diff(a.omega_i, pre.omega_i), 0.0);
    const Outcome o = measure(pre, a, n, kind, kMass, kDiameter);
    EXPECT_NEAR(o.e_n, 0.9, 1e-15);
    EXPECT_EQ(o.beta, -1.0);  // the head-on convention
    EXPECT_EQ(o.angle_deg, 0.0);
    EXPECT_TRUE(std::isfinite(o.energy.delta_total));
    EXPECT_TRUE(std::isfinite(o.energy.theta));
  }
  // A generic normal leaves round-off slip (~1e-17): still finite.
  const Vec3 m = Vec3{1, 2, 3} / norm(Vec3{1, 2, 3});
  const BodyState tilted{0.7 * m, -0.4 * m, {}, {}};
  const BodyState post = apply_collision(tilted, m, 0.9, 0.3, ContactKind::pair, kMass, kDiameter);
  EXPECT_NEAR(dot(post.v_i - post.v_j, m), -0.9 * 1.1, 1e-15);
  EXPECT_LT(norm(post.omega_i), 1e-15);
}

TEST(Outcome, ReproducesTheImpactSolversPostState) {
  // Feed each solver's own e_n and β from its pre state: the post states must coincide (the LSD
  // contact with frozen normal is an impulse along n̂ and k̂; the map only needs its two numbers).
  std::mt19937_64 rng(23);
  IntegratorSettings reference;
  IntegratorSettings verlet;
  verlet.integrator = Integrator::verlet;
  verlet.steps_per_tc = 40;
  verlet.phase = 0.3;
  IntegratorSettings cvode;
  cvode.integrator = Integrator::cvode_bdf;
  int compared = 0;
  for (const auto& w : testing_data::kWorkedExamples) {
    for (const IntegratorSettings& is : {reference, verlet, cvode}) {
      ImpactSetup s = testing_data::make_setup(w.kappa, w.mu, w.e_n, w.angle, w.kind, w.rule);
      s.speed = 1.7;
      s.spin_i = random_vec(rng, 2.0);
      s.spin_j = random_vec(rng, 2.0);
      const ImpactResult r = solve_impact(s, is);
      const BodyState post =
          apply_collision(r.pre, Vec3{1, 0, 0}, r.e_n, r.beta, s.contact, s.law.mass, s.law.diameter);
      SCOPED_TRACE(testing::Message() << to_string(is.integrator) << " kappa " << w.kappa << " mu " << w.mu << " angle "
                                      << w.angle << " " << to_string(w.kind));
      EXPECT_LT(max_abs_diff(post, r.post), 1e-9);
      ++compared;
    }
  }
  EXPECT_EQ(compared, 21);
}

TEST(Outcome, MeasureOutcomeIsMeasureInTheSolversFrame) {
  for (const auto& w : testing_data::kWorkedExamples) {
    ImpactSetup s = testing_data::make_setup(w.kappa, w.mu, w.e_n, w.angle, w.kind, w.rule);
    s.spin_i = {0.3, -0.2, 0.5};
    const ImpactResult r = solve_impact(s, {});
    const Outcome o = measure(r.pre, r.post, Vec3{1, 0, 0}, s.contact, s.law.mass, s.law.diameter);
    EXPECT_EQ(o.e_n, r.e_n);
    EXPECT_EQ(o.beta, r.beta);
    EXPECT_EQ(o.energy.exchange, r.energy.exchange);
    EXPECT_NEAR(o.angle_deg, w.angle, 1e-12);
    EXPECT_NEAR(o.speed, s.speed, 1e-15);
  }
}

}  // namespace
