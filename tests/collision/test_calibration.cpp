// The calibration library: e_t against the solver's post-collision centre velocity, the least-squares
// core against the closed form of a linear fit, recovery of known LSD parameters from noisy synthetic
// data within the reported errors, the coverage of the 1σ and 2σ intervals over many noisy copies
// (binomial bounds), refusals, and the DEM time-step search.
#include <gsl/gsl_cdf.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "collision/calibration/calibration.hpp"
#include "collision/calibration/least_squares.hpp"

namespace {
using namespace stickslip;
using namespace stickslip::collision;
using contact::ContactKind;

// e_t = v_t'/v_t of the centre (pair: of the relative centre velocity), no spin before.
double measured_e_t(const ImpactResult& r) {
  const double before = r.pre.v_i.y - r.pre.v_j.y, after = r.post.v_i.y - r.post.v_j.y;
  return after / before;
}

TEST(TangentialRestitution, MatchesTheSolversCentreVelocity) {
  for (ContactKind kind : {ContactKind::wall, ContactKind::pair})
    for (double kappa : {2.0 / 7.0, 0.75})
      for (double angle : {5.0, 30.0, 55.0, 80.0}) {
        ImpactSetup s;
        s.law.kappa = kappa;
        s.law.mu = 0.3;
        s.law.e_n = 0.9;
        s.contact = kind;
        s.angle_deg = angle;
        const auto r = solve_impact(s, IntegratorSettings{});
        EXPECT_NEAR(measured_e_t(r), tangential_restitution_from_beta(r.beta), 1e-12) << angle;
        EXPECT_NEAR(beta_from_tangential_restitution(measured_e_t(r)), r.beta, 1e-11);
      }
  // Limits: smooth (β = −1) keeps v_t, rolling (β = 0) gives 5/7, perfectly rough (β = 1) 3/7.
  EXPECT_DOUBLE_EQ(tangential_restitution_from_beta(-1.0), 1.0);
  EXPECT_NEAR(tangential_restitution_from_beta(0.0), 5.0 / 7.0, 1e-15);
  EXPECT_NEAR(tangential_restitution_from_beta(1.0), 3.0 / 7.0, 1e-15);
}

TEST(WaltonModel, StickingPlateauThenSlidingLine) {
  const WaltonParameters w{0.9, 0.1, 0.4};
  // Sliding line −1 + 3.5 μ (1 + e_n) cot γ meets β₀ at cot γ = 1.4/(3.5·0.1·1.9).
  const double meet = std::atan(3.5 * 0.1 * 1.9 / 1.4) * 180 / M_PI;
  EXPECT_DOUBLE_EQ(walton_model(w, meet - 1).beta, 0.4);
  EXPECT_EQ(walton_model(w, meet - 1).regime, Regime::sticking);
  EXPECT_NEAR(walton_model(w, 70).beta, -1 + 3.5 * 0.1 * 1.9 / std::tan(70 * M_PI / 180), 1e-14);
  EXPECT_EQ(walton_model(w, 70).regime, Regime::gross_sliding);
  EXPECT_DOUBLE_EQ(walton_model(w, 30).e_n, 0.9);
}

// y = a + b x with σ_i: the weighted linear fit has the closed-form covariance (XᵀWX)⁻¹.
TEST(LeastSquares, LinearFitHasTheClosedFormCovariance) {
  const std::vector<double> x{0, 1, 2, 3, 4, 5}, y{1.1, 2.9, 5.2, 6.8, 9.1, 11.0}, s{0.1, 0.2, 0.1, 0.3, 0.2, 0.1};
  LeastSquaresProblem p;
  p.residuals = x.size();
  p.lower = {-10, -10};
  p.upper = {10, 10};
  p.residual = [&](const std::vector<double>& q, std::vector<double>& r) {
    for (std::size_t i = 0; i < x.size(); ++i) r[i] = (q[0] + q[1] * x[i] - y[i]) / s[i];
  };
  const auto f = fit_least_squares(p, {0.0, 0.0});
  double S = 0, Sx = 0, Sxx = 0, Sy = 0, Sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double w = 1 / (s[i] * s[i]);
    S += w, Sx += w * x[i], Sxx += w * x[i] * x[i], Sy += w * y[i], Sxy += w * x[i] * y[i];
  }
  const double det = S * Sxx - Sx * Sx;
  EXPECT_NEAR(f.x[0], (Sxx * Sy - Sx * Sxy) / det, 1e-8);
  EXPECT_NEAR(f.x[1], (S * Sxy - Sx * Sy) / det, 1e-8);
  ASSERT_FALSE(f.covariance.empty());
  EXPECT_NEAR(f.covariance[0][0], Sxx / det, 1e-8 * Sxx / det);
  EXPECT_NEAR(f.covariance[1][1], S / det, 1e-8 * S / det);
  EXPECT_NEAR(f.covariance[0][1], -Sx / det, 1e-8 * Sx / det);
  EXPECT_TRUE(f.converged);
}

// A parameter that starts in the middle of its box (u = 0 of the sine map) must move: a step relative
// to |u| would vanish there and leave it at the start.
TEST(LeastSquares, ParameterStartingMidBoxMoves) {
  LeastSquaresProblem p;
  p.residuals = 2;
  p.lower = {0.05, -1.0};
  p.upper = {1.0, 1.0};
  p.residual = [](const std::vector<double>& x, std::vector<double>& r) {
    r[0] = (x[0] - 0.9) / 0.01;
    r[1] = (x[1] - 0.2) / 0.01;
  };
  const auto f = fit_least_squares(p, {0.525, 0.0});
  EXPECT_NEAR(f.x[0], 0.9, 1e-8);
  EXPECT_NEAR(f.x[1], 0.2, 1e-8);
}

// Synthetic e_t (and e_n) data from the reference solver at known parameters.
struct Truth {
  double kappa = 0.75, mu = 0.3, e_n = 0.9;
};
const std::vector<double> kAngles{5, 12, 20, 28, 35, 42, 50, 58, 65, 72, 80, 86};

contact::LsdParameters law_of(const Truth& t) {
  contact::LsdParameters law;
  law.kappa = t.kappa;
  law.mu = t.mu;
  law.e_n = t.e_n;
  return law;
}

RestitutionData synthetic(const Truth& t, double sigma, std::mt19937_64* rng, bool with_errors, bool with_e_n) {
  const auto model = lsd_model(law_of(t), ContactKind::wall, kAngles);
  std::normal_distribution<double> noise(0.0, sigma);
  RestitutionData d;
  d.angle_deg = kAngles;
  MeasuredColumn et{Observable::e_t, {}, {}}, en{Observable::e_n, {}, {}};
  for (const auto& p : model) {
    et.value.push_back(p.e_t + (rng ? noise(*rng) : 0.0));
    en.value.push_back(p.e_n + (rng ? noise(*rng) : 0.0));
    if (with_errors) et.error.push_back(sigma), en.error.push_back(sigma);
  }
  d.columns.push_back(et);
  if (with_e_n) d.columns.push_back(en);
  return d;
}

CalibrationOptions two_parameter_fit(double e_n) {
  CalibrationOptions o;
  o.fit = {LsdParameter::kappa, LsdParameter::mu};
  o.fixed[static_cast<std::size_t>(LsdParameter::e_n)] = e_n;
  return o;
}

double value_of(const CalibrationResult& r, const std::string& name, double FitParameterValue::*field) {
  for (const auto& p : r.lsd.parameters)
    if (p.name == name) return p.*field;
  ADD_FAILURE() << name;
  return NAN;
}

TEST(Calibration, NoiselessDataGiveTheTruthAndEveryMinimumIsReported) {
  const Truth t;
  const auto r = calibrate(synthetic(t, 0.01, nullptr, true, false), two_parameter_fit(t.e_n));
  EXPECT_NEAR(value_of(r, "kappa", &FitParameterValue::value), t.kappa, 1e-6);
  EXPECT_NEAR(value_of(r, "mu", &FitParameterValue::value), t.mu, 1e-6);
  EXPECT_LT(r.lsd.chi2, 1e-8);
  ASSERT_GE(r.minima.size(), 1u);
  for (std::size_t i = 1; i < r.minima.size(); ++i) EXPECT_GE(r.minima[i].chi2, r.minima[i - 1].chi2);
}

// Near head-on β depends on κ through cos(ω_t t) with ω_t ∝ √κ (docs/model.md, full sticking): more
// than one κ branch is a local minimum. Every one is reported, the truth first.
TEST(Calibration, ReportsTheOtherKappaBranchesOfTheStickingLimit) {
  contact::LsdParameters law = law_of(Truth{});
  law.mu = 1.0;
  const std::vector<double> angles{1, 2, 3, 4, 5, 6, 8, 10};
  RestitutionData d;
  d.angle_deg = angles;
  MeasuredColumn beta{Observable::beta, {}, {}};
  for (const auto& p : lsd_model(law, ContactKind::wall, angles))
    beta.value.push_back(p.beta), beta.error.push_back(0.01);
  d.columns.push_back(beta);
  CalibrationOptions o;
  o.fit = {LsdParameter::kappa};
  o.fixed[static_cast<std::size_t>(LsdParameter::mu)] = law.mu;
  o.fixed[static_cast<std::size_t>(LsdParameter::e_n)] = law.e_n;
  const auto r = calibrate(d, o);
  ASSERT_GE(r.minima.size(), 2u);
  EXPECT_NEAR(r.minima[0].values[0], law.kappa, 1e-6);
  for (std::size_t i = 1; i < r.minima.size(); ++i) EXPECT_GT(std::abs(r.minima[i].values[0] - law.kappa), 0.3);
}

TEST(Calibration, RecoversTheTruthWithinTheReportedErrors) {
  const Truth t;
  std::mt19937_64 rng(11);
  for (bool with_errors : {true, false}) {
    const auto r = calibrate(synthetic(t, 0.01, &rng, with_errors, true), [] {
      CalibrationOptions o;
      o.fit = {LsdParameter::kappa, LsdParameter::mu, LsdParameter::e_n};
      return o;
    }());
    EXPECT_EQ(r.errors_from_residuals, !with_errors);
    for (auto [name, truth] : {std::pair{"kappa", t.kappa}, {"mu", t.mu}, {"e_n", t.e_n}}) {
      const double v = value_of(r, name, &FitParameterValue::value), s = value_of(r, name, &FitParameterValue::stderr_);
      EXPECT_GT(s, 0) << name;
      EXPECT_LT(std::abs(v - truth), 3 * s) << name << " = " << v << " +- " << s;  // P(fail) = 0.3% each
    }
    EXPECT_LT(r.lsd.chi2_per_dof, 2.0);
    ASSERT_TRUE(r.walton);
    EXPECT_EQ(r.lsd.correlation.size(), 3u);
    EXPECT_NEAR(r.lsd.correlation[0][0], 1.0, 1e-12);
  }
}

// Coverage: over M noisy copies the 1σ and 2σ intervals contain the truth at their nominal rates —
// 0.6827 and 0.9545 with the given errors; with errors estimated from the residuals (stderr scaled
// by √(χ²/dof)) the interval is a Student t one, P(|t_dof| ≤ 1), P(|t_dof| ≤ 2). Counts outside the
// binomial mean ± 4 sd (each check fails by chance with probability < 1e-4) mean the errors are wrong.
void expect_nominal_coverage(bool with_errors, std::uint64_t seed) {
  const Truth t;
  constexpr int kCopies = 300;
  std::mt19937_64 rng(seed);
  auto o = two_parameter_fit(t.e_n);
  o.global_start = false;  // the error estimate under test, from the minimum the truth lies in
  o.start = {t.kappa, t.mu, 0.0, t.e_n};
  o.walton = false;
  int in1[2] = {0, 0}, in2[2] = {0, 0};
  int dof = 0;
  for (int c = 0; c < kCopies; ++c) {
    const auto r = calibrate(synthetic(t, 0.01, &rng, with_errors, false), o);
    dof = r.lsd.dof;
    const double truth[2] = {t.kappa, t.mu};
    for (int k = 0; k < 2; ++k) {
      const double z = std::abs(r.lsd.parameters[k].value - truth[k]) / r.lsd.parameters[k].stderr_;
      in1[k] += z <= 1;
      in2[k] += z <= 2;
    }
  }
  const double p1 = with_errors ? 0.682689 : 1 - 2 * gsl_cdf_tdist_Q(1.0, dof);
  const double p2 = with_errors ? 0.954500 : 1 - 2 * gsl_cdf_tdist_Q(2.0, dof);
  std::printf("coverage over %d copies (%s): kappa %d (1 sigma) %d (2 sigma), mu %d %d; nominal %.1f %.1f\n", kCopies,
              with_errors ? "errors given" : "errors from residuals", in1[0], in2[0], in1[1], in2[1], p1 * kCopies,
              p2 * kCopies);
  for (auto [p, counts] : {std::pair{p1, in1}, {p2, in2}}) {
    const double mean = kCopies * p, sd = std::sqrt(kCopies * p * (1 - p));
    for (int k = 0; k < 2; ++k) {
      EXPECT_GT(counts[k], mean - 4 * sd) << "p = " << p << " parameter " << k;
      EXPECT_LT(counts[k], mean + 4 * sd) << "p = " << p << " parameter " << k;
    }
  }
}

TEST(Calibration, OneAndTwoSigmaIntervalsCoverTheTruthAtNominalRates) { expect_nominal_coverage(true, 2026); }

TEST(Calibration, ResidualScaledIntervalsCoverAtStudentRates) { expect_nominal_coverage(false, 7); }

TEST(Calibration, RefusesInconsistentOptionsByName) {
  const auto d = synthetic(Truth{}, 0.01, nullptr, true, true);
  const auto refused = [&](const CalibrationOptions& o, const std::string& name) {
    try {
      validate(d, o);
      ADD_FAILURE() << "accepted; expected a refusal naming " << name;
    } catch (const ParameterError& e) {
      EXPECT_EQ(e.name(), name) << e.what();
    }
  };
  auto o = two_parameter_fit(0.9);
  auto both = o;
  both.fixed[static_cast<std::size_t>(LsdParameter::mu)] = 0.3;
  refused(both, "--fix mu");
  auto twice = o;
  twice.fit.push_back(LsdParameter::kappa);
  refused(twice, "--fit");
  auto unset = o;
  unset.fixed[static_cast<std::size_t>(LsdParameter::e_n)].reset();
  refused(unset, "e_n");
  auto empty = o;
  empty.fit.clear();
  refused(empty, "--fit");
  auto reversed = o;
  reversed.bounds[0] = {1.0, 0.5};
  refused(reversed, "--bounds kappa");
  auto negative = o;
  negative.bounds[1] = {-1.0, 1.0};
  refused(negative, "--bounds mu lower");
  // e_n bounds [0.3, 0.5] exclude the measured e_n ≈ 0.9 (σ = 0.01).
  CalibrationOptions en;
  en.fit = {LsdParameter::kappa, LsdParameter::mu, LsdParameter::e_n};
  en.bounds[3] = {0.3, 0.5};
  refused(en, "--bounds e_n");
}

TEST(RestitutionCsv, ReadsCommentsColumnsAndErrors) {
  std::istringstream in("# source: a test\n# second line\nangle,e_t,e_t_err,e_n\n10,0.7,0.01,0.9\n20,0.72,0.02,0.91\n");
  try {
    read_restitution_csv(in, "--data");
    ADD_FAILURE() << "errors on e_t only were accepted";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.name(), "e_n_err");
  }
  std::istringstream ok("# source: a test\nangle , beta\n10,0.5\n20,0.4\n");
  const auto d = read_restitution_csv(ok, "--data");
  EXPECT_EQ(d.comments.front(), "source: a test");
  ASSERT_EQ(d.columns.size(), 1u);
  EXPECT_EQ(d.columns[0].what, Observable::beta);
  EXPECT_EQ(d.columns[0].value[1], 0.4);
  EXPECT_FALSE(d.has_errors());
}

// The step found meets the tolerance at every phase and angle, and the rung below it does not.
TEST(DemTimeStep, FoundStepMeetsTheToleranceAndTheCoarserOneDoesNot) {
  const auto law = law_of(Truth{});
  DtSearchOptions o;
  o.tolerance = 0.02;
  o.min_angle_deg = 10;
  o.max_angle_deg = 80;
  o.angles = 8;
  o.phases = 8;
  o.max_steps_per_tc = 2000;
  const auto r = required_steps_per_tc(law, ContactKind::wall, o);
  ASSERT_TRUE(r.reached);
  EXPECT_NEAR(r.dt, r.t_c / r.steps_per_tc, 1e-18);
  std::size_t found = 0;
  while (r.ladder[found].steps_per_tc != r.steps_per_tc) ++found;
  EXPECT_LE(r.ladder[found].max_beta_error, o.tolerance);
  EXPECT_LE(r.ladder[found].max_e_n_error, o.tolerance);
  ASSERT_GT(found, 0u);
  const auto& coarser = r.ladder[found - 1];
  EXPECT_TRUE(!coarser.stable || coarser.max_beta_error > o.tolerance || coarser.max_e_n_error > o.tolerance);
  // The same check by hand at the found step, at one angle and phase of the sample.
  ImpactSetup s;
  s.law = law;
  s.contact = ContactKind::wall;
  s.angle_deg = 10;
  IntegratorSettings v;
  v.integrator = Integrator::verlet;
  v.steps_per_tc = r.steps_per_tc;
  v.phase = 0.5;
  EXPECT_LE(std::abs(solve_impact(s, v).beta - solve_impact(s, IntegratorSettings{}).beta), o.tolerance);
}

TEST(Calibration, JsonCarriesTheFitTheMinimaAndTheLaw) {
  const Truth t;
  auto o = two_parameter_fit(t.e_n);
  const auto r = calibrate(synthetic(t, 0.01, nullptr, true, false), o);
  const auto j = to_json(r);
  EXPECT_NEAR(j["best"]["kappa"]["value"].get<double>(), t.kappa, 1e-6);
  EXPECT_TRUE(j["best"]["mu"].contains("stderr"));
  EXPECT_EQ(j["fixed"]["e_n"].get<double>(), t.e_n);
  EXPECT_EQ(j["fixed"]["gamma_t_ratio"].get<double>(), 0.0);
  EXPECT_EQ(j["data"].size(), kAngles.size());
  EXPECT_TRUE(j["rms_residual"].contains("e_t"));
  EXPECT_GE(j["local_minima"].size(), 1u);
  EXPECT_TRUE(j.contains("walton"));
  EXPECT_EQ(law_scene_json(r.law)["law"]["kappa"].get<double>(), r.law.kappa);
  const auto lines = lammps_lines(r.law);
  EXPECT_EQ(lines[0].rfind("pair_style gran/hooke/history ", 0), 0u);
}

}  // namespace
