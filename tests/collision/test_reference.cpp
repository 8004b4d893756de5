// The reference impact solver against the closed forms and worked examples of docs/model.md.
#include <gtest/gtest.h>

#include <cmath>

#include "collision/solver/impact.hpp"
#include "tests/collision/impact_fixtures.hpp"

namespace {
using namespace stickslip;
using namespace stickslip::collision;

ImpactResult run(double kappa, double mu, double e_n, double angle,
                 contact::ContactKind kind = contact::ContactKind::pair,
                 contact::EndRule rule = contact::EndRule::overlap) {
  return solve_impact(testing_data::make_setup(kappa, mu, e_n, angle, kind, rule), IntegratorSettings{});
}

TEST(Reference, WorkedExamplesOfDesign) {
  using contact::ContactKind;
  using contact::EndRule;
  const auto& cases = testing_data::kWorkedExamples;
  for (const auto& c : cases) {
    const auto r = run(c.kappa, c.mu, c.e_n, c.angle, c.kind, c.rule);
    SCOPED_TRACE(testing::Message() << "kappa " << c.kappa << " mu " << c.mu << " angle " << c.angle);
    EXPECT_NEAR(r.e_n, c.e_out, 5e-7);
    EXPECT_NEAR(r.beta, c.beta, 5e-7);
    EXPECT_NEAR(r.sliding_fraction, c.sliding_fraction, 5e-5);
  }
}

TEST(Reference, FrictionlessIsSmoothAndGivesTargetRestitution) {
  for (double e : {0.05, 0.5, 0.85, 0.95, 1.0}) {
    const auto r = run(0.75, 0.0, e, 40);
    EXPECT_NEAR(r.e_n, e, 1e-13);
    EXPECT_NEAR(r.beta, -1.0, 1e-15);
    EXPECT_EQ(r.regime, Regime::sticking);  // no slide phase: a smooth sphere never engages the cap
  }
}

TEST(Reference, GrossSlidingFollowsWaltonAtGrazingIncidence) {
  // Elastic normal motion: the cap starts at zero, so with κ tanγ > μ the contact slides from t = 0
  // and Walton's line β = −1 + (7/2) μ (1 + e_n) cot γ is exact.
  for (double angle : {75.0, 80.0, 85.0, 89.0}) {
    const auto r = run(2.0 / 7, 0.1, 1.0, angle);
    EXPECT_EQ(r.regime, Regime::gross_sliding);
    EXPECT_NEAR(r.sliding_fraction, 1.0, 1e-12);
    EXPECT_NEAR(r.beta, walton_beta(0.1, 1.0, angle), 1e-12);
  }
}

TEST(Reference, FullStickingElasticMatchesClosedForm) {
  // e_n = 1, μ → ∞: the tangential spring oscillates at ω_t for the whole t_c = π/ω_0. A finite μ
  // adds a terminal slide of width ∝ 1/μ (β off by ~1e-7 at μ = 1e6), so take μ = 1e10.
  for (double kappa : {2.0 / 7, 0.5, 0.75, 0.95}) {
    const auto r = run(kappa, 1e10, 1.0, 20);
    EXPECT_NEAR(r.beta, sticking_beta(kappa, 1.0), 1e-9) << kappa;
  }
  EXPECT_NEAR(sticking_beta(2.0 / 7, 1.0), 1.0, 1e-15);  // equal normal and tangential periods
}

TEST(Reference, StickingWithDampingResetsTheSpringWhereTheNormalForceChangesSign) {
  // Overlap rule, e_n < 1, μ → ∞: |F_n| (the cap) passes through zero at t*, the history resets there
  // and the spring restarts from ξ = 0: β = −cos(ω_t t*) cos(ω_t (t_c − t*)). The textbook
  // −cos(ω_t t_c) ignores that reset (−0.370 against −0.319 for κ = 3/4, e_n = 0.95).
  for (double kappa : {2.0 / 7, 0.75}) {
    const double e = 0.95;
    const auto ts = contact::timescales(
        [&] {
          contact::LsdParameters p;
          p.kappa = kappa;
          p.e_n = e;
          return p;
        }(),
        contact::ContactKind::pair);
    const double w_t = ts.omega_t_over_omega_0 * ts.omega_0;
    const double t_star = ts.contact_duration_force, t_c = ts.contact_duration_overlap;
    const auto r = run(kappa, 1e7, e, 10);
    EXPECT_NEAR(r.beta, -std::cos(w_t * t_star) * std::cos(w_t * (t_c - t_star)), 1e-6) << kappa;
    // Force rule: the contact ends at t*, so β → −cos(ω_t t*).
    const auto f = run(kappa, 1e7, e, 10, contact::ContactKind::pair, contact::EndRule::force);
    EXPECT_NEAR(f.beta, -std::cos(w_t * t_star), 1e-6) << kappa;
  }
}

TEST(Reference, OutcomeIndependentOfStiffnessAndSpeed) {
  const auto base = run(0.75, 0.5, 0.9, 35);
  for (double k_n : {1e4, 1e6, 1e10}) {
    for (double speed : {0.01, 3.0}) {
      ImpactSetup s;
      s.law.kappa = 0.75;
      s.law.mu = 0.5;
      s.law.e_n = 0.9;
      s.law.k_n = k_n;
      s.angle_deg = 35;
      s.speed = speed;
      const auto r = solve_impact(s, IntegratorSettings{});
      EXPECT_NEAR(r.beta, base.beta, 1e-10);
      EXPECT_NEAR(r.e_n, base.e_n, 1e-12);
      EXPECT_NEAR(r.sliding_fraction, base.sliding_fraction, 1e-9);
    }
  }
}

TEST(Reference, EnergyTermsMatchEquationsOneToThree) {
  // With spin the exchange term is non-zero; the measured changes must match eqs. (1)–(3).
  ImpactSetup s;
  s.law.kappa = 0.75;
  s.law.mu = 0.3;
  s.law.e_n = 0.9;
  s.angle_deg = 40;
  s.spin_i = {0.3, -0.7, 1.1};
  s.spin_j = {-0.4, 0.2, 0.5};
  const auto r = solve_impact(s, IntegratorSettings{});
  EXPECT_NEAR(r.energy.delta_total, r.energy.delta_total_formula, 1e-12);
  EXPECT_GT(r.energy.exchange, 0.0);
  const auto still = run(0.75, 0.3, 0.9, 40);
  EXPECT_EQ(still.energy.exchange, 0.0);  // no pre-collision spin: nothing to exchange
  EXPECT_NEAR(still.energy.delta_total, still.energy.delta_total_formula, 1e-12);
}

// E_exch is the part of the rotational-energy change that is linear in the pre-collision spin:
// with the same contact-point velocity G (so the same β and impulse), the change with spin minus
// the change without is ±E_exch, for a pair (η₂ = ½(1+β)Î/(1+Î)) and for a wall (η₂ doubled:
// reduced mass m). Eq. (3), with ¼ → ½ for the wall, holds with spin too.
TEST(Reference, ExchangeTermIsTheSpinLinearPartOfTheRotationalChange) {
  for (auto kind : {contact::ContactKind::pair, contact::ContactKind::wall}) {
    for (double angle : {20.0, 50.0, 80.0}) {
      ImpactSetup s;
      s.law.kappa = 0.75;
      s.law.mu = 0.4;
      s.law.e_n = 0.9;
      s.contact = kind;
      s.angle_deg = angle;
      const auto still = solve_impact(s, IntegratorSettings{});
      s.spin_i = {0.0, 0.0, 0.9};  // about n̂ × k̂: Ω · (n̂ × g) ≠ 0
      if (kind == contact::ContactKind::pair) s.spin_j = {0.0, 0.0, -0.3};
      const auto spun = solve_impact(s, IntegratorSettings{});
      const std::string where = std::string(contact::to_string(kind)) + " angle " + std::to_string(angle);
      ASSERT_NEAR(spun.beta, still.beta, 1e-9) << where;
      EXPECT_GT(spun.energy.exchange, 1e-3) << where;
      EXPECT_NEAR(std::abs(spun.energy.delta_rotational - still.energy.delta_rotational), spun.energy.exchange, 1e-9)
          << where;
      EXPECT_NEAR(spun.energy.delta_total, spun.energy.delta_total_formula, 1e-10) << where;
      EXPECT_NEAR(still.energy.delta_total, still.energy.delta_total_formula, 1e-10) << where;
    }
  }
}

TEST(Reference, PairAndWallShareTheDimensionlessMap) {
  for (double angle : {5.0, 30.0, 55.0, 85.0}) {
    const auto p = run(0.75, 0.5, 0.95, angle, contact::ContactKind::pair);
    const auto w = run(0.75, 0.5, 0.95, angle, contact::ContactKind::wall);
    EXPECT_NEAR(p.beta, w.beta, 1e-12);
    EXPECT_NEAR(p.e_n, w.e_n, 1e-12);
  }
}

}  // namespace
