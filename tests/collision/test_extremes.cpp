// Stiff and extreme cases of the impact solver (README "Stiff and extreme cases").
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "collision/impact.hpp"
#include "collision/integrators.hpp"

namespace {
using namespace stickslip;
using namespace stickslip::collision;

ImpactSetup base(double kappa = 0.75, double mu = 0.5, double e_n = 0.95, double angle = 30) {
  ImpactSetup s;
  s.law.kappa = kappa;
  s.law.mu = mu;
  s.law.e_n = e_n;
  s.angle_deg = angle;
  return s;
}

IntegratorSettings verlet(double n, double phase = 0.25) {
  IntegratorSettings v;
  v.integrator = Integrator::verlet;
  v.steps_per_tc = n;
  v.phase = phase;
  return v;
}

TEST(Extremes, StiffnessRangeDoesNotChangeTheOutcome) {
  // Both solvers work in units of the contact time: k_n from 1e4 to 1e10 gives the same map.
  for (auto settings : {IntegratorSettings{}, verlet(100)}) {
    auto s = base();
    s.law.k_n = 1e4;
    const auto soft = solve_impact(s, settings);
    s.law.k_n = 1e10;
    const auto stiff = solve_impact(s, settings);
    EXPECT_NEAR(soft.beta, stiff.beta, 1e-9);
    EXPECT_NEAR(soft.e_n, stiff.e_n, 1e-9);
  }
}

TEST(Extremes, StrongDampingKeepsTheTargetUnderTheOverlapRule) {
  for (double e : {0.05, 0.2}) {
    const auto r = solve_impact(base(0.75, 0.5, e), {});
    EXPECT_NEAR(r.e_n, e, 1e-12);
    // The force rule ends the contact while δ > 0 and gives a larger e_n (0.2137 for a target 0.05).
    auto f = base(0.75, 0.5, e);
    f.law.end_rule = contact::EndRule::force;
    const auto rf = solve_impact(f, {});
    EXPECT_NEAR(rf.e_n, contact::restitution_force_rule(contact::damping_ratio_for_restitution(e)), 1e-12);
    EXPECT_GT(rf.e_n, e);
  }
}

TEST(Extremes, CriticalDampingIsRefusedWithTheLimit) {
  auto s = base();
  s.law.damping_input = contact::DampingInput::gamma_per_unit_mass;
  s.law.gamma_n = 2.0 * std::sqrt(s.law.k_n / s.law.mass);  // ζ = 1 for the wall contact
  try {
    solve_impact(s, {});
    FAIL() << "critical damping accepted";
  } catch (const contact::ParameterError& e) {
    EXPECT_EQ(e.name(), "gamma_n");
    EXPECT_NE(std::string(e.what()).find("critical"), std::string::npos);
  }
}

TEST(Extremes, FrictionLimits) {
  EXPECT_NEAR(solve_impact(base(0.75, 0.0), {}).beta, -1.0, 1e-15);
  const auto r = solve_impact(base(0.75, 1e6, 0.95, 30), {});
  EXPECT_EQ(r.regime, Regime::sticking);
  EXPECT_LT(r.sliding_fraction, 1e-6);
  EXPECT_TRUE(std::isfinite(r.beta));
}

TEST(Extremes, StiffnessRatioLimits) {
  // κ → 0: the tangential spring hardly loads, the slip is barely changed: β → −1.
  EXPECT_NEAR(solve_impact(base(1e-6), {}).beta, -1.0, 1e-4);
  const auto one = solve_impact(base(1.0), {});
  EXPECT_TRUE(std::isfinite(one.beta));
  EXPECT_GT(one.beta, -1.0);
  EXPECT_LT(one.beta, 1.0);
}

TEST(Extremes, HeadOnReportsTheGrazingLimitOfBeta) {
  const auto zero = solve_impact(base(0.75, 10, 0.95, 0.0), {});
  const auto tiny = solve_impact(base(0.75, 10, 0.95, 1e-4), {});
  EXPECT_NEAR(zero.beta, tiny.beta, 1e-6);
  EXPECT_GT(zero.beta_limit_angle_deg, 0.0);
  EXPECT_NEAR(zero.e_n, 0.95, 1e-12);
}

TEST(Extremes, NearGrazingSlides) {
  const auto r = solve_impact(base(2.0 / 7, 0.5, 0.95, 89.9999), {});
  EXPECT_EQ(r.regime, Regime::gross_sliding);
  EXPECT_NEAR(r.beta, -1.0, 1e-4);
  EXPECT_THROW(solve_impact(base(2.0 / 7, 0.5, 0.95, 90.0), {}), contact::ParameterError);
}

TEST(Extremes, VerletAboveTheStabilityLimitIsRefused) {
  const auto s = base(1.0);
  const double n_min = verlet_min_steps_per_tc(s);
  EXPECT_NEAR(n_min, std::sqrt(3.5) * M_PI / 2 / std::sqrt(1 - std::pow(contact::damping_ratio_for_restitution(0.95), 2)),
              1e-9);
  try {
    solve_impact(s, verlet(0.99 * n_min));
    FAIL() << "unstable step accepted";
  } catch (const contact::ParameterError& e) {
    EXPECT_EQ(e.name(), "steps_per_tc");
    EXPECT_NE(std::string(e.what()).find("stability"), std::string::npos);
  }
  EXPECT_NO_THROW(solve_impact(s, verlet(1.01 * n_min)));
}

TEST(Extremes, NonFiniteInputIsRefused) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  auto s = base();
  s.angle_deg = nan;
  EXPECT_THROW(solve_impact(s, {}), contact::ParameterError);
  s = base();
  s.speed = inf;
  EXPECT_THROW(solve_impact(s, {}), contact::ParameterError);
  s = base();
  s.spin_i = {0, nan, 0};
  EXPECT_THROW(solve_impact(s, {}), contact::ParameterError);
  s = base();
  s.law.k_n = inf;
  EXPECT_THROW(solve_impact(s, {}), contact::ParameterError);
  EXPECT_THROW(solve_impact(base(), verlet(nan)), contact::ParameterError);
}

}  // namespace
