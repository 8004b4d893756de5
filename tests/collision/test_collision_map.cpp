// The collision map of one scene against the impact solvers it is built from: interpolation error
// of the reference map, phase averages of the verlet map, regimes, the γ → 0 and γ → 90° limits,
// CSV against in-memory builds, and the build cost.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include "collision/tables/collision_map.hpp"
#include "collision/tables/table.hpp"
#include "stickslip/version.hpp"

namespace {
using namespace stickslip;
using namespace stickslip::collision;
using contact::ContactKind;
using contact::EndRule;

contact::LsdParameters law(double kappa, double mu, double e_n, EndRule rule = EndRule::overlap) {
  contact::LsdParameters p;
  p.kappa = kappa;
  p.mu = mu;
  p.e_n = e_n;
  p.end_rule = rule;
  return p;
}

// The laws of the worked examples, a stiff-spring one and a frictionless one.
std::vector<contact::LsdParameters> scenes() {
  return {law(0.75, 0.5, 0.95),
          law(2.0 / 7, 0.1, 0.95),
          law(0.75, 10, 0.95),
          law(2.0 / 7, 0.5, 0.95),
          law(0.75, 0.5, 0.85, EndRule::force),
          law(0.95, 1.0, 0.9),
          law(0.5, 0.0, 0.9)};
}

ImpactSetup setup(const contact::LsdParameters& p, ContactKind kind, double angle) {
  ImpactSetup s;
  s.law = p;
  s.contact = kind;
  s.angle_deg = angle;
  return s;
}

IntegratorSettings verlet(double steps_per_tc) {
  IntegratorSettings is;
  is.integrator = Integrator::verlet;
  is.steps_per_tc = steps_per_tc;
  return is;
}

constexpr ContactKind kKinds[] = {ContactKind::pair, ContactKind::wall};

TEST(CollisionMap, ReferenceMapInterpolationError) {
  // Against the reference solver at the midpoints between nodes (the worst place of an
  // interpolant) and at random angles. Measured: 5.4e-5 at midpoints (μ = 10 just above the
  // sticking/stick-slip boundary near 86°, where the 0.05° refinement is coarse), 5.9e-5 at random angles.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(0.0, 89.999);
  double max_mid = 0, max_random = 0, max_e = 0;
  for (const auto& p : scenes()) {
    const auto map = CollisionMap::build(p, {});
    for (ContactKind kind : kKinds) {
      const AngleSeries& s = map.series(kind);
      const auto& nodes = s.node_angles_deg();
      for (std::size_t i = 0; i + 2 < nodes.size(); ++i) {  // the last interval ends at the 90° limit
        const double a = 0.5 * (nodes[i] + nodes[i + 1]);
        const auto r = solve_impact(setup(p, kind, a), {});
        max_mid = std::max(max_mid, std::abs(s.beta(a) - r.beta));
        max_e = std::max(max_e, std::abs(s.e_n(a) - r.e_n));
      }
      for (int i = 0; i < 300; ++i) {
        const double a = angle(rng);
        max_random = std::max(max_random, std::abs(s.beta(a) - solve_impact(setup(p, kind, a), {}).beta));
      }
    }
  }
  std::printf("reference map: max |dbeta| at midpoints %.2e, at random angles %.2e; max |de_n| %.2e\n", max_mid,
              max_random, max_e);
  EXPECT_LT(max_mid, 1e-4);
  EXPECT_LT(max_random, 1e-4);
  EXPECT_LT(max_e, 1e-13);  // e_n does not depend on γ with a frozen normal
}

IntegratorSettings verlet_at(double steps_per_tc, double phase) {
  IntegratorSettings is = verlet(steps_per_tc);
  is.phase = phase;
  return is;
}

// The laws and steps of the bed's validation cases (κ = 2/7, 3/4 × μ = 0.5, 10; t_c/10 of the wall
// contact is t_c/7.07 of a pair contact) and a force-rule one.
struct VerletCase {
  contact::LsdParameters law;
  double steps_per_tc;
};
std::vector<VerletCase> verlet_cases() {
  return {{law(0.75, 10, 0.95), 7.0710678118654755},
          {law(0.75, 10, 0.95), 10},
          {law(0.75, 0.5, 0.95), 7.0710678118654755},
          {law(2.0 / 7, 10, 0.95), 10},
          {law(2.0 / 7, 0.5, 0.95), 100},
          {law(0.75, 0.5, 0.85, EndRule::force), 20}};
}

TEST(CollisionMap, VerletStepCountDependsOnThePhaseNotOnTheAngle) {
  // With the normal frozen, the normal motion is independent of the tangential one (phase_series.hpp).
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> phase(0.0, 1.0);
  for (const auto& c : verlet_cases())
    for (ContactKind kind : kKinds)
      for (int i = 0; i < 40; ++i) {
        const double P = phase(rng);
        const long steps = solve_impact(setup(c.law, kind, 0.0), verlet_at(c.steps_per_tc, P)).steps;
        for (double a : {5.0, 30.0, 60.0, 85.0, 89.9})
          EXPECT_EQ(solve_impact(setup(c.law, kind, a), verlet_at(c.steps_per_tc, P)).steps, steps) << P << " " << a;
      }
}

TEST(CollisionMap, PhaseBranchesAreWhereTheStepCountJumps) {
  for (const auto& c : verlet_cases()) {
    const auto b = verlet_phase_branches(setup(c.law, ContactKind::pair, 30.0), verlet(c.steps_per_tc));
    ASSERT_EQ(b.first.size(), b.last.size());
    EXPECT_EQ(b.first.front(), 0.0);
    for (std::size_t i = 0; i + 1 < b.first.size(); ++i) {
      EXPECT_LE(b.first[i + 1] - b.last[i], 1e-12);
      EXPECT_GT(b.first[i + 1], b.last[i]);
      EXPECT_NE(b.steps[i + 1], b.steps[i]);
    }
    // Every phase of a fine scan has its branch's count.
    for (int k = 0; k < 2000; ++k) {
      const double P = (k + 0.37) / 2000;
      std::size_t i = 0;
      while (i + 1 < b.first.size() && b.first[i + 1] <= P) ++i;
      EXPECT_EQ(solve_impact(setup(c.law, ContactKind::pair, 30.0), verlet_at(c.steps_per_tc, P)).steps, b.steps[i])
          << "N " << c.steps_per_tc << " phase " << P;
    }
  }
}

TEST(CollisionMap, VerletMapIsTheVerletSolverAtEveryPhaseAndAngleNode) {
  const auto c = verlet_cases()[0];
  const auto map = CollisionMap::build(c.law, verlet(c.steps_per_tc));
  ASSERT_TRUE(map.phase_resolved());
  EXPECT_THROW((void)map.series(ContactKind::pair), std::logic_error);
  for (ContactKind kind : kKinds) {
    const PhaseSeries& s = map.phased(kind);
    EXPECT_GE(s.branch_count(), 2);  // n and n + 1 steps
    for (std::size_t p = 0; p < s.node_phases().size(); p += 5) {
      const auto& nodes = s.node_series()[p].node_angles_deg();
      for (std::size_t i = 0; i + 1 < nodes.size(); i += 41) {
        const auto r = solve_impact(setup(c.law, kind, nodes[i]), verlet_at(c.steps_per_tc, s.node_phases()[p]));
        const auto at = map.at(kind, nodes[i], s.node_phases()[p]);
        EXPECT_NEAR(at.beta, r.beta, 1e-15) << nodes[i];
        EXPECT_NEAR(at.e_n, r.e_n, 1e-15) << nodes[i];
      }
    }
  }
}

TEST(CollisionMap, VerletMapGivesTheOutcomeAtThePhaseNotTheMeanOverPhases) {
  // κ = 3/4, μ = 10, γ = 10°, N = t_c/7.07 of a pair contact: β = −0.778 for most phases; −0.08 where
  // the contact lasts one step fewer (phases below ~0.015); the mean over phases is neither.
  const auto c = verlet_cases()[0];
  const auto map = CollisionMap::build(c.law, verlet(c.steps_per_tc));
  for (double P : {0.005, 0.3, 0.7, 0.95}) {
    const auto r = solve_impact(setup(c.law, ContactKind::pair, 10.0), verlet_at(c.steps_per_tc, P));
    EXPECT_NEAR(map.at(ContactKind::pair, 10.0, P).beta, r.beta, 1e-2) << P;
  }
  EXPECT_LT(map.at(ContactKind::pair, 10.0, 0.005).beta, -0.07);
  EXPECT_GT(map.at(ContactKind::pair, 10.0, 0.005).beta, -0.09);
  EXPECT_NEAR(map.at(ContactKind::pair, 10.0, 0.5).beta, -0.778, 1e-3);
}

TEST(CollisionMap, VerletMapInterpolationErrorAtRandomAnglesAndPhases) {
  // The distribution the bed samples: uniform phases, angles from the flux distribution sin 2γ.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const auto& c : verlet_cases()) {
    const auto map = CollisionMap::build(c.law, verlet(c.steps_per_tc));
    for (ContactKind kind : kKinds) {
      std::vector<double> err;
      double max_e = 0;
      for (int i = 0; i < 2000; ++i) {
        const double a = 0.5 * std::acos(1 - 2 * u(rng)) * 180 / std::numbers::pi, P = u(rng);
        const auto r = solve_impact(setup(c.law, kind, std::min(a, 89.99)), verlet_at(c.steps_per_tc, P));
        const auto m = map.at(kind, std::min(a, 89.99), P);
        err.push_back(std::abs(m.beta - r.beta));
        max_e = std::max(max_e, std::abs(m.e_n - r.e_n));
      }
      std::sort(err.begin(), err.end());
      const double median = err[err.size() / 2], p99 = err[err.size() * 99 / 100], worst = err.back();
      std::printf(
          "verlet map kappa %.3f mu %.1f N %.2f %s: |dbeta| median %.1e, 99%% %.1e, max %.1e; max |de_n| %.1e\n",
          c.law.kappa, c.law.mu, c.steps_per_tc, std::string(to_string(kind)).c_str(), median, p99, worst, max_e);
      // Measured: median ≤ 1e-8, 99% ≤ 6e-4, max ≤ 5.1e-3 (phase_tolerance 1e-2 at interval midpoints).
      EXPECT_LT(median, 1e-6);
      EXPECT_LT(p99, 2e-3);
      EXPECT_LT(worst, 1e-2);
      EXPECT_LT(max_e, 1e-12);  // e_n is linear in the phase within a branch and independent of γ
    }
  }
}

TEST(CollisionMap, RegimeInsideEachIntervalIsTheReferenceSolversRegime) {
  for (const auto& p : scenes()) {
    const auto map = CollisionMap::build(p, verlet(50));  // regimes are of the reference map whatever the integrator
    for (ContactKind kind : kKinds) {
      const AngleSeries& s = map.phased(kind).node_series().front();
      const auto& b = s.boundaries_deg();
      for (std::size_t i = 0; i < s.regimes().size(); ++i) {
        const double lo = i == 0 ? 0.0 : b[i - 1], hi = i < b.size() ? b[i] : 89.9999;
        for (double f : {0.0, 0.25, 0.5, 0.75, 1.0}) {
          const double a = std::clamp(lo + f * (hi - lo), lo + 1e-7, hi - 1e-7);
          SCOPED_TRACE(testing::Message()
                       << "kappa " << p.kappa << " mu " << p.mu << " " << to_string(kind) << " angle " << a);
          EXPECT_EQ(map.at(kind, a).regime, solve_impact(setup(p, kind, a), {}).regime);
          EXPECT_EQ(s.regime(a), s.regimes()[i]);
        }
      }
    }
  }
}

TEST(CollisionMap, HeadOnAndGrazingLimits) {
  for (const auto& p : scenes()) {
    const auto map = CollisionMap::build(p, {});
    for (ContactKind kind : kKinds) {
      // γ = 0 is a node: the reference solver's limit γ → 0+.
      const auto head_on = solve_impact(setup(p, kind, 0.0), {});
      EXPECT_EQ(map.at(kind, 0.0).beta, head_on.beta);
      EXPECT_EQ(map.at(kind, 0.0).regime, head_on.regime);
      EXPECT_EQ(map.at(kind, -1.0).beta, head_on.beta);  // clamped to [0°, 90°]
      // γ = 90°: β = −1 (no impulse survives v_n → 0); approached on Walton's line.
      EXPECT_EQ(map.at(kind, 90.0).beta, -1.0);
      EXPECT_EQ(map.at(kind, 95.0).beta, -1.0);
      EXPECT_NEAR(map.at(kind, 90.0).e_n, map.at(kind, 45.0).e_n, 1e-13);
      for (double a : {89.995, 89.9999}) {
        const auto r = solve_impact(setup(p, kind, a), {});
        EXPECT_NEAR(map.at(kind, a).beta, r.beta, 1e-9) << p.mu << " " << a;
      }
    }
  }
}

TEST(CollisionMap, CsvAndInMemoryBuildsAgree) {
  const auto p = law(0.75, 10, 0.95);
  for (const IntegratorSettings& is : {IntegratorSettings{}}) {
    const auto memory = CollisionMap::build(p, is);
    const auto path = std::filesystem::temp_directory_path() / "stickslip_test_collision_map.csv";
    {
      std::ofstream out(path);
      write_table_csv(out, compute_table(map_table_grid(p, is)), {"test", "test"});
    }
    const auto csv = CollisionMap::from_csv(path.string(), p);
    std::filesystem::remove(path);
    for (ContactKind kind : kKinds) {
      const AngleSeries &a = memory.series(kind), &b = csv.series(kind);
      ASSERT_EQ(a.node_angles_deg().size(), b.node_angles_deg().size());
      for (std::size_t i = 0; i < a.node_angles_deg().size(); ++i) {
        const double g = a.node_angles_deg()[i];
        EXPECT_NEAR(b.node_angles_deg()[i], g, 1e-13);
        EXPECT_NEAR(b.node_beta()[i], a.node_beta()[i], 1e-11);  // 12 significant digits in the file
        EXPECT_NEAR(b.node_e_n()[i], a.node_e_n()[i], 1e-11);
        // Each at its own node: a boundary node is printed to 15 digits, so it may move across the bisected one.
        EXPECT_EQ(csv.at(kind, b.node_angles_deg()[i]).regime, memory.at(kind, g).regime) << g;
      }
      ASSERT_EQ(a.boundaries_deg().size(), b.boundaries_deg().size());
      for (std::size_t i = 0; i < a.boundaries_deg().size(); ++i)
        EXPECT_NEAR(b.boundaries_deg()[i], a.boundaries_deg()[i], 1e-12);  // boundaries are nodes
      EXPECT_EQ(a.regimes(), b.regimes());
    }
    EXPECT_NE(csv.provenance().find(std::string(to_string(is.integrator))), std::string::npos) << csv.provenance();
  }
}

TEST(CollisionMap, ProvenanceNamesIntegratorGridLawAndVersion) {
  const auto map = CollisionMap::build(law(0.75, 0.5, 0.95), verlet(20));
  const std::string& s = map.provenance();
  for (const std::string& part : {std::string("verlet steps_per_tc=20 resolved in the first-touch phase"),
                                  std::string("spaced min(0.25 deg, 0.02 (90 deg - gamma))"),
                                  std::string("kappa=0.75 mu=0.5 e_n=0.95 end_rule=overlap"), std::string(kVersion)})
    EXPECT_NE(s.find(part), std::string::npos) << part << " not in: " << s;
}

TEST(CollisionMap, RefusesWhatItCannotRepresent) {
  const auto p = law(0.75, 0.5, 0.95);
  auto gamma_input = p;
  gamma_input.damping_input = contact::DampingInput::gamma_per_unit_mass;
  gamma_input.gamma_n = 1e3;
  EXPECT_THROW(CollisionMap::build(gamma_input, {}), contact::ParameterError);
  // Friction so high that no node short of 90° slides: the γ → 90° limit cannot be bridged.
  try {
    (void)CollisionMap::build(law(0.75, 1e300, 0.95), {});
    ADD_FAILURE() << "mu = 1e300 accepted";
  } catch (const contact::ParameterError& e) {
    EXPECT_EQ(e.name(), "mu");
  }
  // A table without the scene's series, or made with another tangential damping.
  const auto path = std::filesystem::temp_directory_path() / "stickslip_test_collision_map_refuse.csv";
  {
    std::ofstream out(path);
    write_table_csv(out, compute_table(map_table_grid(p, {})), {"test", "test"});
  }
  EXPECT_THROW(CollisionMap::from_csv(path.string(), law(0.75, 0.6, 0.95)), contact::ParameterError);
  auto damped = p;
  damped.gamma_t_ratio = 0.5;
  EXPECT_THROW(CollisionMap::from_csv(path.string(), damped), contact::ParameterError);
  EXPECT_NO_THROW(CollisionMap::from_csv(path.string(), p));
  // A verlet table holds means over phases: it cannot stand for the DEM's collisions.
  {
    std::ofstream out(path);
    write_table_csv(out, compute_table(map_table_grid(p, verlet(20))), {"test", "test"});
  }
  try {
    (void)CollisionMap::from_csv(path.string(), p);
    ADD_FAILURE() << "a verlet table was accepted";
  } catch (const contact::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("event_table"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

// Defect: at μ = 1e4 the contacts still stick at 89.99°, the default last node, and the map was
// refused (exit 1, "angle series: the last node ... is sticking"). The last node moves towards
// grazing (tenfold steps) until both kinds slide there; the map then follows the solver up to it.
TEST(CollisionMap, HighFrictionMovesTheLastNodeTowardsGrazing) {
  for (double mu : {1e4, 1e6}) {
    const auto p = law(0.75, mu, 0.95);
    const double gap = map_grazing_gap_deg(p);
    EXPECT_LT(gap, 0.01) << mu;
    const auto map = CollisionMap::build(p, {});
    for (ContactKind kind : kKinds) {
      const auto& nodes = map.series(kind).node_angles_deg();
      EXPECT_NEAR(nodes[nodes.size() - 2], 90.0 - gap, 1e-12);
      EXPECT_EQ(solve_impact(setup(p, kind, 90.0 - gap), {}).regime, Regime::gross_sliding);
      for (double a : {45.0, 89.99, 90.0 - 2 * gap})
        EXPECT_NEAR(map.at(kind, a).beta, solve_impact(setup(p, kind, a), {}).beta, 1e-3) << mu << " " << a;
    }
  }
  EXPECT_EQ(map_grazing_gap_deg(law(0.75, 10, 0.95)), 0.01);  // the default where it slides
  // A tangential spring so soft that no slide starts (κ = 1e-9): β = −1 + O(κ), nearly smooth, bridged.
  const auto soft_spring = law(1e-9, 0.5, 0.95);
  const auto map = CollisionMap::build(soft_spring, {});
  EXPECT_NEAR(map.at(ContactKind::pair, 89.995).beta, -1.0, 1e-6);
}

TEST(CollisionMap, BuildTakesWellUnderASecondOfCpu) {
  for (const IntegratorSettings& is : {IntegratorSettings{}, verlet(100)}) {
    const auto map = CollisionMap::build(law(0.75, 0.5, 0.95), is);
    std::printf("build %s: %.3f s CPU, %zu nodes per contact kind\n", std::string(to_string(is.integrator)).c_str(),
                map.build_cpu_seconds(), map.phased(ContactKind::pair).node_series().front().node_angles_deg().size());
#if !defined(__SANITIZE_ADDRESS__)
    EXPECT_LT(map.build_cpu_seconds(), 0.5);
#endif
  }
}

}  // namespace
