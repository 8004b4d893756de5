// The CVODE integrators against the reference (the event-located closed form: the truth), the
// worked examples of docs/model.md#worked-examples, and fixed-step Verlet's convergence to the reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include "collision/solver/impact.hpp"
#include "tests/collision/impact_fixtures.hpp"

namespace {
using namespace stickslip;
using namespace stickslip::collision;
using contact::ContactKind;
using contact::EndRule;

using testing_data::make_setup;

IntegratorSettings cvode(Integrator integrator, double rtol) {
  IntegratorSettings is;
  is.integrator = integrator;
  is.rtol = rtol;
  return is;
}

std::string describe(const ImpactSetup& s) {
  return "kappa " + std::to_string(s.law.kappa) + " mu " + std::to_string(s.law.mu) + " e_n " +
         std::to_string(s.law.e_n) + " angle " + std::to_string(s.angle_deg) + " " +
         std::string(contact::to_string(s.contact)) + " " + std::string(contact::to_string(s.law.end_rule));
}

// ---- worked examples of docs/model.md#worked-examples (independent exact solution) ---------------

using testing_data::kWorkedExamples;

TEST(Cvode, WorkedExamplesOfDesign) {
  for (Integrator integrator : {Integrator::cvode_bdf, Integrator::cvode_adams}) {
    for (double rtol : {1e-10, 1e-12}) {
      for (const auto& w : kWorkedExamples) {
        const ImpactSetup s = make_setup(w.kappa, w.mu, w.e_n, w.angle, w.kind, w.rule);
        SCOPED_TRACE(std::string(to_string(integrator)) + " rtol " + std::to_string(rtol) + " " + describe(s));
        const ImpactResult r = solve_impact(s, cvode(integrator, rtol));
        EXPECT_NEAR(r.e_n, w.e_out, 5e-7);  // the table's 6 digits
        EXPECT_NEAR(r.beta, w.beta, 5e-7);
        EXPECT_NEAR(r.sliding_fraction, w.sliding_fraction, 5e-5);
        const ImpactResult ref = solve_impact(s, IntegratorSettings{});
        EXPECT_NEAR(r.beta, ref.beta, 1e-8);
        EXPECT_NEAR(r.e_n, ref.e_n, 1e-8);
        EXPECT_EQ(r.regime, ref.regime);
      }
    }
  }
}

// ---- agreement with the reference over a sample grid --------------------------------------------

struct GridCase {
  Integrator integrator;
  double rtol;
  double bound;  // on |Δβ| and |Δe_n|
};

void PrintTo(const GridCase& g, std::ostream* os) {
  *os << to_string(g.integrator) << " rtol " << g.rtol << " bound " << g.bound;
}

class CvodeGrid : public testing::TestWithParam<GridCase> {};

TEST_P(CvodeGrid, AgreesWithReference) {
  const GridCase g = GetParam();
  double worst_beta = 0, worst_e = 0;
  std::string worst_beta_case, worst_e_case;
  int cases = 0;
  for (double kappa : {2.0 / 7, 0.67, 0.75, 0.95})
    for (double mu : {0.0, 0.01, 0.1, 0.5, 10.0})
      for (double e_n : {0.85, 0.95, 1.0})
        for (double angle : {0.5, 10.0, 30.0, 45.0, 60.0, 80.0, 89.5})
          for (ContactKind kind : {ContactKind::pair, ContactKind::wall})
            for (EndRule rule : {EndRule::overlap, EndRule::force}) {
              const ImpactSetup s = make_setup(kappa, mu, e_n, angle, kind, rule);
              const ImpactResult ref = solve_impact(s, IntegratorSettings{});
              const ImpactResult r = solve_impact(s, cvode(g.integrator, g.rtol));
              ++cases;
              const double d_beta = std::abs(r.beta - ref.beta), d_e = std::abs(r.e_n - ref.e_n);
              if (d_beta > worst_beta) worst_beta = d_beta, worst_beta_case = describe(s);
              if (d_e > worst_e) worst_e = d_e, worst_e_case = describe(s);
              EXPECT_LE(d_beta, g.bound) << describe(s);
              EXPECT_LE(d_e, g.bound) << describe(s);
              // The rest of the result agrees too (measured: ≤ 1e-8 relative at rtol 1e-10).
              EXPECT_NEAR(r.sliding_fraction, ref.sliding_fraction, 1e-7) << describe(s);
              EXPECT_NEAR(r.contact_duration / ref.contact_duration, 1.0, 1e-8) << describe(s);
              EXPECT_NEAR(r.repulsive_end / ref.repulsive_end, 1.0, 1e-8) << describe(s);
              EXPECT_EQ(r.regime, ref.regime) << describe(s);
              EXPECT_EQ(r.slip_reversed, ref.slip_reversed) << describe(s);
              if (r.slip_reversed && ref.slip_reversed) {
                EXPECT_NEAR(r.slip_reversal_time / ref.slip_reversal_time, 1.0, 1e-7) << describe(s);
              }
            }
  EXPECT_EQ(cases, 1680);
  std::printf("  %s rtol %g over %d cases: max |dbeta| %.3e (%s), max |de_n| %.3e (%s)\n",
              std::string(to_string(g.integrator)).c_str(), g.rtol, cases, worst_beta, worst_beta_case.c_str(), worst_e,
              worst_e_case.c_str());
}

// BDF at rtol 1e-10 misses 1e-8 by up to 30% in 113 of the 1680 cases, and not because of the
// reference: e.g. every frictionless elastic pair (μ = 0, e_n = 1, where the reference's e_n = 1 is
// the closed form) has |Δe_n| = 1.05e-8, and κ = 0.95 sticking cases |Δβ| ≤ 1.3e-8 — BDF's global
// error on the undamped oscillations (≈ 100 rtol); at rtol 1e-12 the same cases are ≤ 8e-10. So
// that setting gets its measured bound; the others meet 1e-8.
INSTANTIATE_TEST_SUITE_P(Cvode, CvodeGrid,
                         testing::Values(GridCase{Integrator::cvode_bdf, 1e-12, 1e-8},
                                         GridCase{Integrator::cvode_adams, 1e-12, 1e-8},
                                         GridCase{Integrator::cvode_adams, 1e-10, 1e-8},
                                         GridCase{Integrator::cvode_bdf, 1e-10, 2e-8}),
                         [](const testing::TestParamInfo<GridCase>& info) {
                           return std::string(info.param.integrator == Integrator::cvode_bdf ? "bdf" : "adams") +
                                  (info.param.rtol < 1e-11 ? "_rtol1e12" : "_rtol1e10");
                         });

TEST(Cvode, BdfGlobalErrorOnTheElasticNormalOscillator) {
  // The case behind the bound above: the reference is exact (e_n = 1), CVODE converges to it.
  const ImpactSetup s = make_setup(0.75, 0.0, 1.0, 30);
  const double e10 = std::abs(solve_impact(s, cvode(Integrator::cvode_bdf, 1e-10)).e_n - 1.0);
  const double e12 = std::abs(solve_impact(s, cvode(Integrator::cvode_bdf, 1e-12)).e_n - 1.0);
  const double e14 = std::abs(solve_impact(s, cvode(Integrator::cvode_bdf, 1e-14)).e_n - 1.0);
  EXPECT_LT(e10, 2e-8);
  EXPECT_LT(e12, 1e-9);
  EXPECT_LT(e14, e12);
}

TEST(Cvode, SticksAfterTheZeroCapWhereTheCapOutgrowsTheSpring) {
  // Overlap rule: at t* the cap μ|F_n| passes through zero and the history resets onto it; here the
  // free spring rate k_t|v_s| is 1e-3 below the cap rate, so the contact sticks on [t*, 0.99109 t_c]
  // and then slides. A reference that slides through from the reset (no rate test after it) gives
  // β = 0.568765076879, 2.717e-7 low; CVODE at rtol 1e-12..1e-14 gives 0.568765348619 (±3e-10), and so
  // does the reference now. Pinned here against the value and against the reference.
  for (Integrator integrator : {Integrator::cvode_bdf, Integrator::cvode_adams}) {
    for (ContactKind kind : {ContactKind::pair, ContactKind::wall}) {
      const ImpactResult r = solve_impact(make_setup(0.67, 2.0, 0.9, 78.0, kind), cvode(integrator, 1e-12));
      EXPECT_NEAR(r.beta, 0.5687653486, 1e-8) << to_string(integrator);
      const ImpactResult ref = solve_impact(make_setup(0.67, 2.0, 0.9, 78.0, kind), IntegratorSettings{});
      EXPECT_NEAR(r.beta, ref.beta, 1e-8) << to_string(integrator);
      const auto at_t_star = std::find_if(r.phases.begin(), r.phases.end(),
                                          [&](const ContactPhase& p) { return p.t_start == r.repulsive_end; });
      ASSERT_NE(at_t_star, r.phases.end());
      EXPECT_FALSE(at_t_star->sliding);
      EXPECT_NEAR(at_t_star->t_end / r.nominal_tc, 0.991092336, 1e-7);
    }
  }
}

// ---- further physics the grid does not cover ---------------------------------------------------

TEST(Cvode, TangentialDampingAndSpinAgreeWithReference) {
  for (Integrator integrator : {Integrator::cvode_bdf, Integrator::cvode_adams}) {
    // γ_t > 0, including first touches above the cap (γ_t/γ_n tan γ > μ: the history resets onto
    // the cap at t = 0, then the contact sticks) and the reset onto the zero cap where F_n changes sign.
    for (double kappa : {2.0 / 7, 0.95})
      for (double mu : {0.5, 10.0})
        for (double e_n : {0.85, 0.95})
          for (double angle : {5.0, 40.0, 60.0, 80.0})
            for (double gamma_t_ratio : {0.5, 2.0, 10.0})
              for (EndRule rule : {EndRule::overlap, EndRule::force}) {
                ImpactSetup s = make_setup(kappa, mu, e_n, angle, ContactKind::pair, rule);
                s.law.gamma_t_ratio = gamma_t_ratio;
                const std::string where = std::string(to_string(integrator)) + " gamma_t_ratio " +
                                          std::to_string(gamma_t_ratio) + " " + describe(s);
                const ImpactResult ref = solve_impact(s, IntegratorSettings{});
                const ImpactResult r = solve_impact(s, cvode(integrator, 1e-12));
                EXPECT_NEAR(r.beta, ref.beta, 1e-8) << where;
                EXPECT_NEAR(r.e_n, ref.e_n, 1e-8) << where;
                EXPECT_NEAR(r.sliding_fraction, ref.sliding_fraction, 1e-7) << where;
              }
    // Pre-collision spins in all three directions: the 3-vector state must carry them.
    ImpactSetup s = make_setup(0.75, 0.3, 0.9, 40);
    s.spin_i = {0.3, -0.7, 1.1};
    s.spin_j = {-0.4, 0.2, 0.5};
    const ImpactResult ref = solve_impact(s, IntegratorSettings{});
    const ImpactResult r = solve_impact(s, cvode(integrator, 1e-12));
    EXPECT_NEAR(r.beta, ref.beta, 1e-8);
    EXPECT_NEAR(r.e_n, ref.e_n, 1e-8);
    for (const auto& [a, b] :
         {std::pair{r.post.v_i, ref.post.v_i}, std::pair{r.post.v_j, ref.post.v_j},
          std::pair{r.post.omega_i, ref.post.omega_i}, std::pair{r.post.omega_j, ref.post.omega_j}})
      EXPECT_LT(norm(a - b), 1e-8);
    EXPECT_NEAR(r.energy.delta_total, r.energy.delta_total_formula, 1e-8);
  }
}

TEST(Cvode, FrictionlessAndHeadOn) {
  for (Integrator integrator : {Integrator::cvode_bdf, Integrator::cvode_adams}) {
    for (EndRule rule : {EndRule::overlap, EndRule::force}) {
      const ImpactSetup smooth = make_setup(0.75, 0.0, 0.9, 40, ContactKind::pair, rule);
      const ImpactResult r = solve_impact(smooth, cvode(integrator, 1e-12));
      const auto ts = contact::timescales(smooth.law, smooth.contact);
      EXPECT_NEAR(r.e_n, ts.restitution(rule), 1e-9);
      EXPECT_EQ(r.beta, -1.0);  // no tangential force at all
      ASSERT_EQ(r.phases.size(), 1u);
      EXPECT_FALSE(r.phases[0].sliding);
      const ImpactResult head_on =
          solve_impact(make_setup(0.75, 0.5, 0.9, 0.0, ContactKind::wall, rule), cvode(integrator, 1e-12));
      EXPECT_NEAR(head_on.e_n, ts.restitution(rule), 1e-9);
      EXPECT_EQ(head_on.post.v_i.y, 0.0);
      EXPECT_EQ(head_on.post.omega_i.z, 0.0);
    }
  }
}

TEST(Cvode, FillsTheResult) {
  for (Integrator integrator : {Integrator::cvode_bdf, Integrator::cvode_adams}) {
    for (EndRule rule : {EndRule::overlap, EndRule::force}) {
      const ImpactSetup s = make_setup(0.75, 0.5, 0.85, 50, ContactKind::wall, rule);
      const ImpactResult r = solve_impact(s, cvode(integrator, 1e-10));
      const ImpactResult ref = solve_impact(s, IntegratorSettings{});
      SCOPED_TRACE(std::string(to_string(integrator)) + " " + describe(s));
      ASSERT_FALSE(r.phases.empty());
      EXPECT_EQ(r.phases.front().t_start, 0.0);
      EXPECT_EQ(r.phases.back().t_end, r.contact_duration);
      for (std::size_t i = 1; i < r.phases.size(); ++i) {
        EXPECT_EQ(r.phases[i].t_start, r.phases[i - 1].t_end);
        EXPECT_NE(r.phases[i].sliding, r.phases[i - 1].sliding);
      }
      const auto ts = contact::timescales(s.law, s.contact);
      EXPECT_NEAR(r.contact_duration * ts.omega_d, ts.contact_duration(rule) * ts.omega_d, 1e-8);
      EXPECT_NEAR(r.repulsive_end * ts.omega_d, ts.contact_duration_force * ts.omega_d, 1e-8);
      EXPECT_EQ(r.slip_reversed, ref.slip_reversed);
      EXPECT_NEAR(r.slip_reversal_time, ref.slip_reversal_time, 1e-7 * r.contact_duration);
      EXPECT_GT(r.steps, 20);
      EXPECT_GE(r.rhs_evaluations, r.steps);
      // The wall does not move.
      EXPECT_EQ(norm(r.post.v_j), 0.0);
      EXPECT_EQ(norm(r.post.omega_j), 0.0);
    }
  }
}

TEST(Cvode, RejectsBadTolerances) {
  const ImpactSetup s = make_setup(0.75, 0.5, 0.9, 30);
  for (Integrator integrator : {Integrator::cvode_bdf, Integrator::cvode_adams}) {
    for (double rtol :
         {0.0, -1e-8, 1e-15, 0.2, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
      try {
        solve_impact(s, cvode(integrator, rtol));
        ADD_FAILURE() << "rtol " << rtol << " accepted";
      } catch (const contact::ParameterError& e) {
        EXPECT_EQ(e.name(), "rtol");
        EXPECT_NE(std::string(e.what()).find("rtol"), std::string::npos);
      }
    }
    for (double rtol : {1e-14, 0.1}) EXPECT_NO_THROW(solve_impact(s, cvode(integrator, rtol))) << rtol;
    IntegratorSettings bad_atol = cvode(integrator, 1e-10);
    bad_atol.atol_scale = 0.0;
    EXPECT_THROW(solve_impact(s, bad_atol), contact::ParameterError);
  }
}

// ---- fixed-step Verlet converges to the reference at first order ----------------------------------

struct PhaseAverage {
  double beta = 0.0, e_n = 0.0;
};

PhaseAverage verlet_average(const ImpactSetup& s, double steps_per_tc, int phases) {
  PhaseAverage a;
  for (int p = 0; p < phases; ++p) {
    IntegratorSettings is;
    is.integrator = Integrator::verlet;
    is.steps_per_tc = steps_per_tc;
    is.phase = (p + 0.5) / phases;
    const ImpactResult r = solve_impact(s, is);
    a.beta += r.beta / phases;
    a.e_n += r.e_n / phases;
  }
  return a;
}

TEST(Verlet, ConvergesAtFirstOrderToReference) {
  // κ ≠ 2/7: the contact ends in a slide that falls between steps (docs/model.md#fixed-step-integration),
  // so the error is O(dt).
  struct Case {
    double kappa, mu, angle;
    int first_asymptotic;  // index into the N list of the first error in the asymptotic range
  };
  // κ = 3/4, μ = 10, γ = 1°: the terminal slide lasts ~0.3% of t_c, so N = 100 (and barely 1000)
  // steps do not resolve it: measured errors 7.5e-2, 4.0e-2, 5.1e-3, 5.1e-4 (p = 0.28, 0.89, 1.00).
  // κ = 2/7, μ = 0.5, γ = 60°: 1.4e-2, 1.5e-3, 1.5e-4 (p = 0.98, 1.00).
  const Case cases[] = {{0.75, 10.0, 1.0, 1}, {2.0 / 7, 0.5, 60.0, 0}};
  const std::vector<double> steps = {100, 1000, 10000, 100000};
  for (const Case& c : cases) {
    const ImpactSetup s = make_setup(c.kappa, c.mu, 0.95, c.angle);
    const ImpactResult ref = solve_impact(s, IntegratorSettings{});
    std::vector<double> beta_error, e_error;
    for (double n : steps) {
      const PhaseAverage a = verlet_average(s, n, 16);
      beta_error.push_back(std::abs(a.beta - ref.beta));
      e_error.push_back(std::abs(a.e_n - ref.e_n));
      std::printf("  verlet kappa %.4f mu %g angle %g N %6g: |d<beta>| %.3e |d<e_n>| %.3e\n", c.kappa, c.mu, c.angle, n,
                  beta_error.back(), e_error.back());
    }
    for (std::size_t i = 1; i < steps.size(); ++i) {
      const double p_beta = std::log10(beta_error[i - 1] / beta_error[i]);
      const double p_e = std::log10(e_error[i - 1] / e_error[i]);
      std::printf("  observed order N %g -> %g: beta %.3f e_n %.3f\n", steps[i - 1], steps[i], p_beta, p_e);
      EXPECT_LT(beta_error[i], beta_error[i - 1]);
      EXPECT_GT(p_e, 0.7);
      EXPECT_LT(p_e, 1.3);
      if (static_cast<int>(i) - 1 >= c.first_asymptotic) {
        EXPECT_GT(p_beta, 0.7) << "kappa " << c.kappa << " N " << steps[i];
        EXPECT_LT(p_beta, 1.3) << "kappa " << c.kappa << " N " << steps[i];
      }
    }
    EXPECT_LT(beta_error.back(), 1e-3);
  }
}

}  // namespace
