// β tables: regime boundaries, fractions under the angle distribution, CSV round trip and the
// interpolation error of the lookup.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "collision/tables/lookup.hpp"
#include "collision/tables/table.hpp"

namespace {
using namespace stickslip;
using namespace stickslip::collision;

TableGrid small_grid() {
  TableGrid g;
  g.kappa = {2.0 / 7.0, 0.75};
  g.mu = {0.1, 0.5};
  g.e_n = {0.9};
  for (int i = 1; i < 180; ++i) g.angles_deg.push_back(0.5 * i);
  return g;
}

ImpactSetup setup(const SeriesSummary& s, double angle) {
  ImpactSetup su;
  su.law.kappa = s.kappa;
  su.law.mu = s.mu;
  su.law.e_n = s.e_n_target;
  su.contact = s.contact;
  su.angle_deg = angle;
  return su;
}

TEST(Table, BoundariesSeparateRegimes) {
  const auto t = compute_table(small_grid());
  ASSERT_EQ(t.series.size(), 4u);
  for (const auto& s : t.series) {
    ASSERT_EQ(s.regimes.size(), s.boundaries_deg.size() + 1);
    ASSERT_FALSE(s.boundaries_deg.empty());
    for (std::size_t i = 0; i < s.boundaries_deg.size(); ++i) {
      const double b = s.boundaries_deg[i];
      EXPECT_EQ(solve_impact(setup(s, b - 1e-7), {}).regime, s.regimes[i]);
      EXPECT_EQ(solve_impact(setup(s, b + 1e-7), {}).regime, s.regimes[i + 1]);
    }
    EXPECT_EQ(s.regimes.back(), Regime::gross_sliding);  // grazing impacts slide
  }
}

TEST(Table, GrossSlidingFractionIsTheFluxWeightedMeasure) {
  // Independent estimate: midpoint rule over 9000 angles of 1[gross] · sin 2γ.
  const auto t = compute_table(small_grid());
  for (const auto& s : t.series) {
    double sum = 0;
    const int n = 9000;
    for (int i = 0; i < n; ++i) {
      const double a = (i + 0.5) * 90.0 / n;
      if (a < 0.5) continue;  // the table assumes the first node's regime below it
      if (solve_impact(setup(s, a), {}).regime == Regime::gross_sliding)
        sum += std::sin(2 * a * std::numbers::pi / 180) * (std::numbers::pi / 2 / n);
    }
    EXPECT_NEAR(s.gross_sliding_fraction, sum, 2e-4) << s.kappa << " " << s.mu;
  }
}

TEST(Table, RefinementAddsNodesAroundBoundaries) {
  auto g = small_grid();
  const auto coarse = [&] {
    auto h = g;
    h.refine_step_deg = 0;
    return compute_table(h);
  }();
  const auto fine = compute_table(g);
  EXPECT_GT(fine.rows.size(), coarse.rows.size());
  EXPECT_EQ(coarse.rows.size(), 4u * 179u);
}

TEST(Table, VerletRowsArePhaseAveraged) {
  TableGrid g;
  g.kappa = {0.75};
  g.mu = {10};
  g.e_n = {0.95};
  g.angles_deg = {1, 30};
  g.refine_step_deg = 0;
  g.integrator.integrator = Integrator::verlet;
  g.integrator.steps_per_tc = 10;
  g.verlet_phases = 16;
  const auto t = compute_table(g);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.impacts, 32);
  EXPECT_GT(t.rows[0].beta_phase_std, 1e-3);  // at t_c/10 the first-touch phase matters
}

TEST(Lookup, RoundTripAndInterpolationError) {
  const auto t = compute_table(small_grid());
  const auto path = std::filesystem::temp_directory_path() / "stickslip_test_table.csv";
  {
    std::ofstream out(path);
    write_table_csv(out, t, {"test", "test"});
  }
  const auto lookup = BetaLookup::from_csv(path.string());
  std::filesystem::remove(path);
  EXPECT_EQ(lookup.series_count(), 4u);
  EXPECT_NE(lookup.metadata().find("# command: test"), std::string::npos);
  double max_node = 0, max_mid = 0;
  for (const auto& r : t.rows) {
    const BetaLookup::Key k{r.kappa, r.mu, r.e_n_target, r.end_rule, r.contact};
    max_node = std::max(max_node, std::abs(lookup.beta(k, r.angle_deg) - r.beta));
  }
  for (const auto& s : t.series) {
    const BetaLookup::Key k{s.kappa, s.mu, s.e_n_target, s.end_rule, s.contact};
    for (double a = 0.75; a < 89.5; a += 0.5) {
      const double exact = solve_impact(setup(s, a), {}).beta;
      max_mid = std::max(max_mid, std::abs(lookup.beta(k, a) - exact));
    }
  }
  EXPECT_LT(max_node, 1e-11);  // 12 significant digits in the file
  // Midpoints of the 0.5° grid (the worst place), boundaries refined at 0.05°: measured 6.2e-5.
  EXPECT_LT(max_mid, 1e-4);
  std::printf("lookup: max |beta_interp - beta_ref| at nodes %.2e, at midpoints %.2e\n", max_node, max_mid);
  EXPECT_THROW(lookup.beta({0.3, 0.5, 0.9}, 10), contact::ParameterError);
}

TEST(Table, BadGridIsRefusedBeforeAnyWork) {
  auto g = small_grid();
  g.mu = {-0.1};
  EXPECT_THROW(compute_table(g), contact::ParameterError);
  g = small_grid();
  g.angles_deg = {95};
  EXPECT_THROW(compute_table(g), contact::ParameterError);
  g = small_grid();
  g.e_n.clear();
  EXPECT_THROW(compute_table(g), contact::ParameterError);
}

// Expects f() to throw ParameterError naming `name`.
template <class F>
void expect_refused(F&& f, const std::string& name) {
  try {
    f();
    ADD_FAILURE() << "no ParameterError for " << name;
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.name(), name) << e.what();
  }
}

TEST(Table, UnboundedGridsAreRefusedByName) {
  expect_refused([] { angle_range(0, INFINITY, 1); }, "angle_range stop");
  expect_refused([] { angle_range(1, 2, 1e-17); }, "angle_range step");
  expect_refused([] { angle_range(1, 2, NAN); }, "angle_range step");
  expect_refused([] { angle_range(-1, 2, 1); }, "angle_range start");
  EXPECT_EQ(angle_range(0.5, 89.5, 0.5).size(), 179u);
  EXPECT_EQ(angle_range(0, 89.99999, 89.99999 / (kMaxTableAngles - 1)).size(), kMaxTableAngles);
  auto g = small_grid();
  g.refine_window_deg = 1e308;
  expect_refused([&] { compute_table(g); }, "refine_window");
  g = small_grid();
  g.refine_step_deg = 1e-9;  // 5e8 angles in the default ±0.5° window
  expect_refused([&] { compute_table(g); }, "refine_step");
  g.refine_window_deg = 0;
  g.refine_step_deg = 1e-300;  // would add nothing, but by 1e-300 steps
  expect_refused([&] { compute_table(g); }, "refine_step");
  g = small_grid();
  g.kappa.assign(1000, 0.5);
  g.mu.assign(100, 0.5);
  expect_refused([&] { compute_table(g); }, "grid");
}

TEST(Table, UnstableVerletStepIsRefusedBeforeTheSweep) {
  auto g = small_grid();
  g.kappa = {0.75};
  g.integrator.integrator = Integrator::verlet;
  g.integrator.steps_per_tc = 1.5;  // impact refuses it: omega_t dt > 2 for kappa = 0.75
  long calls = 0;
  try {
    compute_table(g, [&](long, long) { ++calls; });
    ADD_FAILURE() << "unstable step accepted";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.name(), "steps_per_tc");
    EXPECT_NE(std::string(e.what()).find("stability"), std::string::npos) << e.what();
  }
  EXPECT_EQ(calls, 0);
}

// An exception inside the OpenMP sweep used to abort the program (exit 134); it must reach the caller.
// (It was verlet at e_n = 1e-9, whose rebound never ended; that is refused before the sweep now, so the
// failure is the progress callback's, which runs inside the parallel region: Python's Ctrl-C uses it.)
TEST(Table, FailureInsideTheSweepReachesTheCaller) {
  auto g = small_grid();
  g.kappa = {0.3, 0.5, 0.7, 0.9};
  g.angles_deg = {30};
  const auto fail = [](long, long) { throw std::runtime_error("stop"); };
  EXPECT_THROW(compute_table(g, fail), std::runtime_error);
}

// A κ of the list beyond the reference solver's sample budget was refused after the first series had run.
TEST(Table, EveryKappaIsCheckedBeforeTheSweep) {
  auto g = small_grid();
  g.kappa = {0.75, 1e12};
  long calls = 0;
  try {
    compute_table(g, [&](long, long) { ++calls; });
    FAIL() << "kappa = 1e12 accepted";
  } catch (const contact::ParameterError& e) {
    EXPECT_EQ(e.name(), "kappa");
  }
  EXPECT_EQ(calls, 0);
}

}  // namespace
