// Calibration (e_n → γ_n), derived time scales and parameter validation of the LSD law
// against the closed forms of docs/model.md#the-lsd-law.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <utility>

#include "contact/lsd_parameters.hpp"

namespace {
using namespace stickslip::contact;
using std::numbers::pi;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// A parameter set whose mass and stiffness are not 1, so that m_eff mistakes show.
LsdParameters nonunit_parameters() {
  LsdParameters p;
  p.k_n = 3.7e6;
  p.mass = 2.5;
  p.diameter = 0.8;
  p.kappa = 0.75;
  p.e_n = 0.85;
  return p;
}

TEST(Calibration, DampingRatioAndOverlapRestitutionAreInverse) {
  for (double e : {1e-6, 1e-3, 0.05, 0.3, 0.5, 0.85, 0.95, 0.999999, 1.0}) {
    SCOPED_TRACE(testing::Message() << "e_n " << e);
    const double zeta = damping_ratio_for_restitution(e);
    EXPECT_GE(zeta, 0.0);
    EXPECT_LT(zeta, 1.0);
    // e = exp(−πζ/√(1−ζ²)): a relative error in the exponent becomes |ln e| times that in e, and
    // √(1−ζ²) amplifies the rounding of ζ by 1/(1−ζ²) (ζ → 1 as e → 0).
    const double eps = std::numeric_limits<double>::epsilon();
    EXPECT_NEAR(restitution_overlap_rule(zeta), e, 4 * eps * (1.0 + std::abs(std::log(e)) / (1 - zeta * zeta)) * e);
  }
  for (double zeta : {0.0, 1e-8, 0.01, 0.1, 0.3, 0.5, 0.7, 0.9}) {
    SCOPED_TRACE(testing::Message() << "zeta " << zeta);
    EXPECT_NEAR(damping_ratio_for_restitution(restitution_overlap_rule(zeta)), zeta, 1e-14);
  }
  EXPECT_EQ(damping_ratio_for_restitution(1.0), 0.0);
  EXPECT_EQ(restitution_overlap_rule(0.0), 1.0);
}

TEST(Calibration, ClosedFormOfTheDampingRatio) {
  // ζ = −ln e / √(π² + ln² e); for e = 0.85 by hand: ln 0.85 = −0.16251892949777494.
  const double l = -0.16251892949777494;
  EXPECT_NEAR(damping_ratio_for_restitution(0.85), -l / std::sqrt(pi * pi + l * l), 1e-16);
  EXPECT_NEAR(damping_ratio_for_restitution(0.85), 0.0516623004702, 1e-13);
}

TEST(Calibration, RestitutionInputGivesPairAndWallTheSameRestitution) {
  const LsdParameters p = nonunit_parameters();
  const double zeta = damping_ratio_for_restitution(p.e_n);
  const ContactCoefficients pair = coefficients(p, ContactKind::pair);
  const ContactCoefficients wall = coefficients(p, ContactKind::wall);
  EXPECT_DOUBLE_EQ(pair.effective_mass, 0.5 * p.mass);
  EXPECT_DOUBLE_EQ(wall.effective_mass, p.mass);
  // γ_n = 2ζω_0 with the contact's own ω_0 = √(k_n/m_eff).
  EXPECT_NEAR(pair.gamma_n, 2.0 * zeta * std::sqrt(p.k_n / (0.5 * p.mass)), 1e-13 * pair.gamma_n);
  EXPECT_NEAR(wall.gamma_n, 2.0 * zeta * std::sqrt(p.k_n / p.mass), 1e-13 * wall.gamma_n);
  EXPECT_NEAR(pair.gamma_n / wall.gamma_n, std::sqrt(2.0), 1e-14);
  for (ContactKind kind : {ContactKind::pair, ContactKind::wall}) {
    SCOPED_TRACE(to_string(kind));
    const ContactTimescales t = timescales(p, kind);
    EXPECT_NEAR(t.damping_ratio, zeta, 1e-15);
    EXPECT_NEAR(t.restitution_overlap, p.e_n, 1e-14);
  }
  EXPECT_DOUBLE_EQ(pair.k_n, p.k_n);
  EXPECT_DOUBLE_EQ(pair.k_t, p.kappa * p.k_n);
  EXPECT_DOUBLE_EQ(pair.radius_i, 0.5 * p.diameter);
  EXPECT_DOUBLE_EQ(pair.radius_j, 0.5 * p.diameter);
  EXPECT_DOUBLE_EQ(wall.radius_i, 0.5 * p.diameter);
  EXPECT_EQ(wall.radius_j, 0.0);  // a wall does not spin
}

TEST(Calibration, GammaPerUnitMassGivesPairAndWallDifferentRestitution) {
  LsdParameters p = nonunit_parameters();
  p.damping_input = DampingInput::gamma_per_unit_mass;
  p.gamma_n = 0.1 * 2.0 * std::sqrt(p.k_n / p.mass);  // ζ_wall = 0.1
  p.gamma_t_ratio = 0.5;
  ASSERT_NO_THROW(validate(p));
  const ContactCoefficients pair = coefficients(p, ContactKind::pair);
  const ContactCoefficients wall = coefficients(p, ContactKind::wall);
  EXPECT_EQ(pair.gamma_n, p.gamma_n);
  EXPECT_EQ(wall.gamma_n, p.gamma_n);
  EXPECT_EQ(pair.gamma_t, 0.5 * p.gamma_n);
  const ContactTimescales tp = timescales(p, ContactKind::pair);
  const ContactTimescales tw = timescales(p, ContactKind::wall);
  EXPECT_NEAR(tw.damping_ratio, 0.1, 1e-15);
  EXPECT_NEAR(tp.damping_ratio, 0.1 / std::sqrt(2.0), 1e-15);  // the pair's ω_0 is √2 larger
  EXPECT_NEAR(tw.restitution_overlap, std::exp(-pi * 0.1 / std::sqrt(1 - 0.01)), 1e-15);
  EXPECT_NEAR(tp.restitution_overlap, std::exp(-pi * 0.05 * std::sqrt(2.0) / std::sqrt(1 - 0.005)), 1e-15);
  EXPECT_GT(tp.restitution_overlap, tw.restitution_overlap + 0.07);  // 0.8004 vs 0.7292
}

TEST(Timescales, ClosedForms) {
  for (ContactKind kind : {ContactKind::pair, ContactKind::wall}) {
    for (double e : {0.3, 0.85, 0.95, 1.0}) {
      SCOPED_TRACE(testing::Message() << to_string(kind) << " e_n " << e);
      LsdParameters p = nonunit_parameters();
      p.e_n = e;
      const double m_eff = kind == ContactKind::pair ? 0.5 * p.mass : p.mass;
      const double omega_0 = std::sqrt(p.k_n / m_eff);
      const double l = std::log(e);
      const double zeta = -l / std::sqrt(pi * pi + l * l);
      const ContactTimescales t = timescales(p, kind);
      EXPECT_NEAR(t.omega_0, omega_0, 1e-14 * omega_0);
      EXPECT_NEAR(t.damping_ratio, zeta, 1e-15);
      EXPECT_NEAR(t.omega_d, omega_0 * std::sqrt(1 - zeta * zeta), 1e-14 * omega_0);
      // t_c = π/ω_d = √(π² + ln² e)/ω_0.
      EXPECT_NEAR(t.contact_duration_overlap, std::sqrt(pi * pi + l * l) / omega_0, 1e-14 / omega_0);
      EXPECT_EQ(t.contact_duration(EndRule::overlap), t.contact_duration_overlap);
      EXPECT_EQ(t.contact_duration(EndRule::force), t.contact_duration_force);
      EXPECT_EQ(t.restitution(EndRule::overlap), t.restitution_overlap);
      EXPECT_EQ(t.restitution(EndRule::force), t.restitution_force);
      // The force rule ends the contact earlier (the repulsive force vanishes before δ does)
      // and so with a larger restitution; both coincide without damping.
      if (e < 1.0) {
        EXPECT_LT(t.contact_duration_force, t.contact_duration_overlap);
        EXPECT_GT(t.restitution_force, e);
      } else {
        EXPECT_NEAR(t.contact_duration_force, t.contact_duration_overlap, 1e-15 / omega_0);
        EXPECT_NEAR(t.restitution_force, 1.0, 1e-15);
      }
    }
  }
}

// The force rule found independently: bisection for the first zero of the force
// k_n δ + m γ_n δ̇ ∝ ω_0² δ + 2ζω_0 δ̇ on the exact damped motion δ = (v0/ω_d) e^{−ζω_0 t} sin ω_d t.
TEST(Timescales, ForceRuleAgainstRootOfTheForce) {
  for (double e : {0.2, 0.5, 0.85, 0.95}) {
    SCOPED_TRACE(testing::Message() << "e_n " << e);
    LsdParameters p = nonunit_parameters();
    p.e_n = e;
    const ContactTimescales ts = timescales(p, ContactKind::pair);
    const double w0 = ts.omega_0, z = ts.damping_ratio, wd = ts.omega_d;
    auto rate = [&](double t) {  // δ̇ for v0 = 1
      return std::exp(-z * w0 * t) * (std::cos(wd * t) - z * w0 / wd * std::sin(wd * t));
    };
    auto force = [&](double t) {
      return w0 * w0 * std::exp(-z * w0 * t) * std::sin(wd * t) / wd + 2 * z * w0 * rate(t);
    };
    double lo = 0.5 * pi / wd, hi = pi / wd;  // F > 0 at quarter period, F < 0 at δ = 0 (δ̇ < 0)
    ASSERT_GT(force(lo), 0.0);
    ASSERT_LT(force(hi), 0.0);
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (force(mid) > 0 ? lo : hi) = mid;
    }
    EXPECT_NEAR(ts.contact_duration_force, lo, 1e-13 * lo);
    EXPECT_NEAR(ts.restitution_force, -rate(lo), 1e-13);
    EXPECT_NEAR(force_rule_phase(z), wd * lo, 1e-13);
  }
}

TEST(Timescales, ForceRuleNominalRestitutionOfDesign) {
  // docs/model.md#contact-end-rules: nominal 0.85 → 0.854558 (worked example).
  LsdParameters p;
  p.e_n = 0.85;
  for (ContactKind kind : {ContactKind::pair, ContactKind::wall})
    EXPECT_NEAR(timescales(p, kind).restitution_force, 0.854558, 5e-7);
  EXPECT_NEAR(restitution_force_rule(damping_ratio_for_restitution(0.85)), 0.854558, 5e-7);
}

TEST(Timescales, TangentialFrequencyRatio) {
  // ω_t/ω_0 = √(κ(1+Î)/Î) = √(7κ/2); κ = 2/7 gives equal periods.
  for (double kappa : {2.0 / 7.0, 0.5, 0.75, 1.0, 1.3}) {
    LsdParameters p = nonunit_parameters();
    p.kappa = kappa;
    EXPECT_NEAR(timescales(p, ContactKind::pair).omega_t_over_omega_0, std::sqrt(3.5 * kappa), 1e-15);
    EXPECT_NEAR(timescales(p, ContactKind::wall).omega_t_over_omega_0, std::sqrt(3.5 * kappa), 1e-15);
  }
  LsdParameters p;
  p.kappa = 2.0 / 7.0;
  EXPECT_NEAR(timescales(p, ContactKind::pair).omega_t_over_omega_0, 1.0, 1e-15);
  EXPECT_DOUBLE_EQ(kInertiaFactor, 0.4);
}

// ---- validation ---------------------------------------------------------------------------

// Expects validate(p) to throw ParameterError naming `name`, showing `value_text` and `allowed_text`.
void expect_rejected(const LsdParameters& p, const std::string& name, const std::string& value_text,
                     const std::string& allowed_text) {
  try {
    validate(p);
    ADD_FAILURE() << "no ParameterError for " << name << " = " << value_text;
  } catch (const ParameterError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.name(), name) << what;
    EXPECT_NE(what.find(name), std::string::npos) << what;
    EXPECT_NE(what.find(" = " + value_text), std::string::npos) << what;
    EXPECT_NE(what.find(allowed_text), std::string::npos) << what;
  }
}

TEST(Validation, DefaultsAndBoundaryValuesAreAccepted) {
  LsdParameters p;
  EXPECT_NO_THROW(validate(p));
  p.e_n = 1.0;
  EXPECT_NO_THROW(validate(p));
  p.e_n = 1e-300;
  EXPECT_NO_THROW(validate(p));
  p.mu = 0.0;
  EXPECT_NO_THROW(validate(p));
  p.gamma_t_ratio = 0.0;
  EXPECT_NO_THROW(validate(p));
  p.damping_input = DampingInput::gamma_per_unit_mass;
  p.gamma_n = 0.0;
  EXPECT_NO_THROW(validate(p));
}

TEST(Validation, RestitutionOutsideUnitInterval) {
  for (auto [v, text] :
       {std::pair{0.0, "0"}, {-0.1, "-0.1"}, {1.0001, "1.0001"}, {kNaN, "nan"}, {kInf, "inf"}, {-kInf, "-inf"}}) {
    LsdParameters p;
    p.e_n = v;
    SCOPED_TRACE(text);
    expect_rejected(p, "e_n", text, "(0, 1]");
  }
}

TEST(Validation, NegativeFriction) {
  LsdParameters p;
  p.mu = -0.5;
  expect_rejected(p, "mu", "-0.5", ">= 0");
  p.mu = -1e-300;
  expect_rejected(p, "mu", "-1e-300", ">= 0");
}

TEST(Validation, NonPositiveStiffnessRatioAndStiffness) {
  for (double v : {0.0, -0.75}) {
    LsdParameters p;
    p.kappa = v;
    expect_rejected(p, "kappa", v == 0 ? "0" : "-0.75", "> 0");
    LsdParameters q;
    q.k_n = v;
    expect_rejected(q, "k_n", v == 0 ? "0" : "-0.75", "> 0");
  }
  LsdParameters p;
  p.mass = 0.0;
  expect_rejected(p, "mass", "0", "> 0");
  p = {};
  p.diameter = -1.0;
  expect_rejected(p, "diameter", "-1", "> 0");
  p = {};
  p.gamma_t_ratio = -0.25;
  expect_rejected(p, "gamma_t_ratio", "-0.25", ">= 0");
}

// Every numeric field, in either damping convention: a non-finite value is never a valid
// parameter (even the field the convention does not use, e_n or gamma_n, is written to every
// output file). The used e_n states its range (0, 1]; every other field says "finite".
TEST(Validation, NonFiniteInEveryField) {
  struct Field {
    const char* name;
    double LsdParameters::*member;
  };
  const Field fields[] = {{"k_n", &LsdParameters::k_n},
                          {"kappa", &LsdParameters::kappa},
                          {"e_n", &LsdParameters::e_n},
                          {"gamma_n", &LsdParameters::gamma_n},
                          {"gamma_t_ratio", &LsdParameters::gamma_t_ratio},
                          {"mu", &LsdParameters::mu},
                          {"mass", &LsdParameters::mass},
                          {"diameter", &LsdParameters::diameter}};
  for (DampingInput input : {DampingInput::restitution, DampingInput::gamma_per_unit_mass}) {
    for (const Field& f : fields) {
      for (auto [v, text] : {std::pair{kNaN, "nan"}, {kInf, "inf"}, {-kInf, "-inf"}}) {
        SCOPED_TRACE(testing::Message() << to_string(input) << " " << f.name << " = " << text);
        LsdParameters p;
        p.damping_input = input;
        p.*f.member = v;
        const bool restitution_range = f.member == &LsdParameters::e_n && input == DampingInput::restitution;
        expect_rejected(p, f.name, text, restitution_range ? "(0, 1]" : "finite");
      }
    }
  }
}

TEST(Validation, GammaAtOrAboveCriticalDampingOfTheWall) {
  LsdParameters p = nonunit_parameters();
  p.damping_input = DampingInput::gamma_per_unit_mass;
  const double critical = 2.0 * std::sqrt(p.k_n / p.mass);  // the wall (m_eff = m) is damped most
  p.gamma_n = std::nextafter(critical, 0.0);
  EXPECT_NO_THROW(validate(p));
  for (double g : {critical, 1.5 * critical}) {
    p.gamma_n = g;
    try {
      validate(p);
      ADD_FAILURE() << "no ParameterError for gamma_n = " << g;
    } catch (const ParameterError& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.name(), "gamma_n");
      EXPECT_NE(what.find("critical damping"), std::string::npos) << what;
      EXPECT_NE(what.find("2*sqrt(k_n/m)"), std::string::npos) << what;
      EXPECT_NE(what.find(std::to_string(critical).substr(0, 6)), std::string::npos) << what;
    }
  }
  p.gamma_n = -1.0;
  expect_rejected(p, "gamma_n", "-1", ">= 0");
}

TEST(Validation, UnknownNamesOfEnumerations) {
  EXPECT_EQ(end_rule_from_string("overlap"), EndRule::overlap);
  EXPECT_EQ(end_rule_from_string("force"), EndRule::force);
  EXPECT_EQ(contact_kind_from_string("pair"), ContactKind::pair);
  EXPECT_EQ(contact_kind_from_string("wall"), ContactKind::wall);
  try {
    end_rule_from_string("Overlap");
    ADD_FAILURE() << "accepted Overlap";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.name(), "end_rule");
    EXPECT_NE(std::string(e.what()).find("Overlap"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("overlap | force"), std::string::npos);
  }
  EXPECT_THROW(contact_kind_from_string("floor"), ParameterError);
  for (EndRule r : {EndRule::overlap, EndRule::force}) EXPECT_EQ(end_rule_from_string(to_string(r)), r);
  for (ContactKind k : {ContactKind::pair, ContactKind::wall}) EXPECT_EQ(contact_kind_from_string(to_string(k)), k);
}

}  // namespace
