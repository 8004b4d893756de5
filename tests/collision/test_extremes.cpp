// Stiff and extreme cases of the impact solver (README "Stiff and extreme cases").
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <tuple>

#include "collision/solver/impact.hpp"
#include "collision/solver/integrators.hpp"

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
  EXPECT_NEAR(n_min,
              std::sqrt(3.5) * M_PI / 2 / std::sqrt(1 - std::pow(contact::damping_ratio_for_restitution(0.95), 2)),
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

// e_n -> 0: zeta -> 1 and the contact lasts t_c = pi/(omega_0 sqrt(1 - zeta^2)) = sqrt(pi^2 + ln^2 e_n)/omega_0.
// Velocity Verlet's normal mode oscillates only for omega_0 dt < 2(1 - zeta) (integrators.hpp): beyond it
// the discrete overlap decays without crossing zero and the contact never ended (e_n = 1e-6 at 100 steps
// per t_c ran 50 t_c and threw "did not end", no parameter named). Refused by name below the bound;
// above it the contact ends after the discrete closed form pi/theta steps.
TEST(Extremes, VerletWhoseNormalModeCannotEndIsRefusedByName) {
  const double e_n = 1e-6, l = std::log(e_n), zeta = contact::damping_ratio_for_restitution(e_n);
  const double n_min = std::sqrt(M_PI * M_PI + l * l) / (2.0 * (1.0 - zeta));  // omega_0 t_c / (2(1 - zeta))
  auto s = base(0.75, 0.5, e_n, 0.0);
  EXPECT_NEAR(verlet_min_steps_per_tc(s) / n_min, 1.0, 1e-12);
  EXPECT_NEAR(n_min, 284.58, 0.01);
  for (double n : {30.0, 100.0, 0.999 * n_min}) {
    try {
      solve_impact(s, verlet(n, 0.0));
      FAIL() << "N = " << n << " accepted";
    } catch (const contact::ParameterError& e) {
      EXPECT_EQ(e.name(), "steps_per_tc");
      EXPECT_NE(std::string(e.what()).find("2(1 - zeta); e_n = 1e-06"), std::string::npos) << e.what();
    }
  }
  // Head-on and frictionless, from first touch at a step (phase 0): the overlap is back to zero after
  // the closed form's pi/theta steps, also close to the bound where that is many contact times.
  s.law.mu = 0.0;
  for (double n : {1.01 * n_min, 2.0 * n_min, 1e4}) {
    const auto r = solve_impact(s, verlet(n, 0.0));
    const auto c = contact::coefficients(s.law, s.contact);
    const double steps = verlet_normal_steps(c, r.nominal_tc / n);
    EXPECT_NEAR(r.contact_duration / (r.nominal_tc / n), steps, 1.0) << "N = " << n;
    EXPECT_TRUE(std::isfinite(r.e_n) && r.e_n >= 0.0 && r.e_n < 1e-3) << "N = " << n << ": " << r.e_n;
  }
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

// γ → 0+ with γ_t = 0, overlap rule: the contact sticks but for an instant at t*, where the vanishing
// cap resets the spring, so β₀ = −cos(ω_t t*) cos(ω_t (t_c − t*)) (README: 0.998948 for κ = 2/7,
// −0.3192 for κ = 3/4 at e_n = 0.95). Angles 1e-12° … 1e-300° used to give 0.99964, 0.9999999, −1.
TEST(Extremes, SmallAnglesReportTheClosedFormLimit) {
  for (const auto& [kappa, mu, documented] : {std::tuple{2.0 / 7, 0.5, 0.998948}, std::tuple{0.75, 10.0, -0.3192}}) {
    const auto ts = contact::timescales(base(kappa, mu).law, contact::ContactKind::pair);
    const double w_t = ts.omega_t_over_omega_0 * ts.omega_0;
    const double t_star = ts.contact_duration_force, t_c = ts.contact_duration_overlap;
    const double beta0 = -std::cos(w_t * t_star) * std::cos(w_t * (t_c - t_star));
    EXPECT_NEAR(beta0, documented, 0.5e-4 * std::abs(documented) + 5e-7);
    for (double angle : {0.0, 1e-8, 1e-12, 1e-14, 1e-20, 1e-300}) {
      const auto r = solve_impact(base(kappa, mu, 0.95, angle), {});
      EXPECT_NEAR(r.beta, beta0, 1e-12) << kappa << " at " << angle;
      EXPECT_GT(r.beta_limit_angle_deg, angle);
      EXPECT_NEAR(r.e_n, 0.95, 1e-12);
    }
    // ... and it is the limit of the resolved solver: |β(γ) − β₀| shrinks with γ.
    const double d3 = std::abs(solve_impact(base(kappa, mu, 0.95, 1e-3), {}).beta - beta0);
    const double d5 = std::abs(solve_impact(base(kappa, mu, 0.95, 1e-5), {}).beta - beta0);
    EXPECT_LT(d5, 1e-7) << kappa;
    EXPECT_LT(d3, 1e-5) << kappa;
  }
  // With a tangential dashpot and under the force rule the limit has no simple cosine form; it is
  // still the resolved solver's limit.
  for (auto rule : {contact::EndRule::overlap, contact::EndRule::force}) {
    auto s = base(0.75, 10, 0.95, 0.0);
    s.law.gamma_t_ratio = 1.0;
    s.law.end_rule = rule;
    const double beta0 = solve_impact(s, {}).beta;
    s.angle_deg = 1e-5;
    EXPECT_NEAR(solve_impact(s, {}).beta, beta0, 1e-7);
  }
}

// A strongly overdamped tangential dashpot: e^{−aτ} cosh(w_d τ) was 0 · inf = NaN (β = null).
TEST(Extremes, OverdampedTangentialDashpotAgreesWithCvode) {
  IntegratorSettings bdf;
  bdf.integrator = Integrator::cvode_bdf;
  for (double ratio : {5e3, 1e4, 1e5}) {
    auto s = base(2.0 / 7, 0.5, 0.95, 30);
    s.law.gamma_t_ratio = ratio;
    const auto ref = solve_impact(s, {});
    ASSERT_TRUE(std::isfinite(ref.beta)) << ratio;
    EXPECT_NEAR(ref.beta, solve_impact(s, bdf).beta, 1e-8) << ratio;
    EXPECT_NEAR(ref.e_n, 0.95, 1e-12);
  }
}

// The outcome depends on neither |G| nor k_n: at the ends of the double range it is the default's
// (--speed 1e-170 gave −1, --speed 1e155 and --kn 1e308 gave null); times scale as 1/√k_n.
TEST(Extremes, OutcomeIsScaleFreeOverTheWholeDoubleRange) {
  const auto ref = solve_impact(base(2.0 / 7, 0.5, 0.95, 30), {});
  for (double speed : {1e-170, 1e-300, 1e155, 1e300}) {
    auto s = base(2.0 / 7, 0.5, 0.95, 30);
    s.speed = speed;
    const auto r = solve_impact(s, {});
    EXPECT_NEAR(r.beta, ref.beta, 1e-13) << speed;
    EXPECT_NEAR(r.e_n, ref.e_n, 1e-13) << speed;
    EXPECT_NEAR(r.post.v_i.x / speed, ref.post.v_i.x, 1e-13) << speed;
  }
  for (double k_n : {1e-300, 1e308}) {
    auto s = base(2.0 / 7, 0.5, 0.95, 30);
    s.law.k_n = k_n;
    const auto r = solve_impact(s, {});
    EXPECT_NEAR(r.beta, ref.beta, 1e-13) << k_n;
    EXPECT_NEAR(r.contact_duration / ref.contact_duration, std::sqrt(1e8) / std::sqrt(k_n),
                1e-13 * std::sqrt(1e8) / std::sqrt(k_n));
    for (auto integ : {Integrator::cvode_bdf, Integrator::verlet}) {
      IntegratorSettings is;
      is.integrator = integ;
      auto s1 = s;
      s1.law.k_n = 1e8;
      EXPECT_NEAR(solve_impact(s, is).beta, solve_impact(s1, is).beta, 1e-12) << k_n;
    }
  }
}

// κ = 1e308 and γ_t/γ_n = 1e308 hung (the reference samples the fastest tangential motion).
TEST(Extremes, UnresolvableTangentialRatesAreRefusedByName) {
  for (auto [kappa, ratio, name] : {std::tuple{1e308, 0.0, "kappa"}, std::tuple{1e12, 0.0, "kappa"},
                                    std::tuple{0.75, 1e308, "gamma_t_ratio"}, std::tuple{0.75, 1e7, "gamma_t_ratio"}}) {
    auto s = base(kappa);
    s.law.gamma_t_ratio = ratio;
    try {
      solve_impact(s, {});
      ADD_FAILURE() << name << " accepted";
    } catch (const ParameterError& e) {
      EXPECT_EQ(e.name(), name) << e.what();
      EXPECT_NE(std::string(e.what()).find("samples per contact"), std::string::npos) << e.what();
    }
  }
  auto s = base(1e4);  // far beyond real materials, still resolved
  EXPECT_TRUE(std::isfinite(solve_impact(s, {}).beta));
}

}  // namespace
