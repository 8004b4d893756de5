// `stickslip table` as a user runs it: files written whole, or refused by name before any work with
// exit 2 and no file left behind.
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_runner.hpp"

namespace {
namespace fs = std::filesystem;
using stickslip::testing::CliResult;
using stickslip::testing::fresh_test_dir;
using stickslip::testing::listing;
using stickslip::testing::run_stickslip;
using stickslip::testing::slurp;

const std::vector<std::string> kGrid{"table", "--kappa", "0.75", "--mu", "0.5", "--en", "0.9", "--angles", "30"};

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

void expect_refused(const CliResult& r, const std::string& message_part) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(message_part), std::string::npos) << r.err;
}

TEST(TableCli, WritesTheTableAndTheBoundaries) {
  const fs::path dir = fresh_test_dir();
  const auto r = run_stickslip(with(kGrid, {"--out", "beta.csv", "--boundaries", "regimes.csv"}), dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(listing(dir), (std::vector<std::string>{"beta.csv", "regimes.csv"}));
  const std::string beta = slurp(dir / "beta.csv"), regimes = slurp(dir / "regimes.csv");
  EXPECT_NE(beta.find("# stickslip beta table"), std::string::npos);
  EXPECT_NE(beta.find("\n0.75,0.5,0.9,overlap,pair,30,"), std::string::npos) << beta;
  EXPECT_NE(regimes.find("# stickslip regime boundaries"), std::string::npos);
  EXPECT_NE(regimes.find("\n0.75,0.5,0.9,overlap,pair,"), std::string::npos) << regimes;
}

TEST(TableCli, RefusesBadFrictionAndWritesNothing) {
  const fs::path dir = fresh_test_dir();
  const std::vector<std::string> args{"table", "--kappa",  "0.5", "--mu",  "-1",   "--en",
                                      "0.9",   "--angles", "5",   "--out", "t.csv"};
  expect_refused(run_stickslip(args, dir), "mu");
  EXPECT_TRUE(listing(dir).empty());
}

// Used to write the β table, then replace it by the boundaries under the same name.
TEST(TableCli, RefusesTheSameFileForOutAndBoundaries) {
  const fs::path dir = fresh_test_dir();
  expect_refused(run_stickslip(with(kGrid, {"--out", "same.csv", "--boundaries", "./same.csv"}), dir), "--boundaries");
  EXPECT_TRUE(listing(dir).empty());
}

// --out DIR used to leave DIR.partial; --boundaries DIR failed after the table was written.
TEST(TableCli, RefusesADirectoryAsOutputBeforeComputing) {
  const fs::path dir = fresh_test_dir();
  fs::create_directory(dir / "adir");
  expect_refused(run_stickslip(with(kGrid, {"--out", "adir"}), dir), "--out = adir");
  expect_refused(run_stickslip(with(kGrid, {"--out", "beta.csv", "--boundaries", "adir"}), dir), "--boundaries = adir");
  expect_refused(run_stickslip(with(kGrid, {"--out", "no/such/dir/beta.csv"}), dir), "--out");
  EXPECT_EQ(listing(dir), std::vector<std::string>{"adir"});
  EXPECT_TRUE(listing(dir / "adir").empty());
}

TEST(TableCli, AnglesAndAngleRangeAreExclusive) {
  const fs::path dir = fresh_test_dir();
  expect_refused(run_stickslip(with(kGrid, {"--angle-range", "1", "2", "1", "--out", "t.csv"}), dir), "--angle");
  EXPECT_TRUE(listing(dir).empty());
}

// These aborted (exit 134), grew to std::bad_alloc or hung.
TEST(TableCli, UnboundedOrUnstableGridsAreRefusedByName) {
  const fs::path dir = fresh_test_dir();
  const std::vector<std::string> base{"table", "--kappa", "0.75", "--mu", "0.5", "--en", "0.9", "--out", "t.csv"};
  expect_refused(run_stickslip(with(base, {"--angles", "30", "--integrator", "verlet", "--steps-per-tc", "1.5"}), dir),
                 "steps_per_tc");
  expect_refused(run_stickslip(with(base, {"--angle-range", "0", "inf", "1"}), dir), "angle_range stop");
  expect_refused(run_stickslip(with(base, {"--angle-range", "1", "2", "1e-17"}), dir), "angle_range step");
  expect_refused(run_stickslip(with(base, {"--angles", "30", "--refine-window", "1e308"}), dir), "refine_window");
  expect_refused(run_stickslip(with(base, {"--angles", "30", "--refine-step", "1e-9"}), dir), "refine_step");
  EXPECT_TRUE(listing(dir).empty());
}

// --kappa 0.5 1e-400 ran kappa = 0.5 and 0 (refused later as "kappa = 0", not as what was typed).
TEST(TableCli, NumbersThatUnderflowOrOverflowADoubleAreRefusedByName) {
  const fs::path dir = fresh_test_dir();
  const std::vector<std::string> base{"table", "--mu", "0.5", "--en", "0.9", "--out", "t.csv"};
  expect_refused(run_stickslip(with(base, {"--kappa", "0.5", "1e-400", "--angles", "30"}), dir),
                 "parameter --kappa = 1e-400 is not accepted; required: 0 or a number of magnitude");
  expect_refused(
      run_stickslip(with(base, {"--kappa", "0.5", "--angles", "30", "1e400"}), dir),
      "parameter --angles = 1e400 is not accepted; required: a number of magnitude <= 1.7976931348623157e+308");
  expect_refused(run_stickslip(with(base, {"--kappa", "0.5", "--angles", "30", "--rtol", "1e-330"}), dir),
                 "parameter --rtol = 1e-330");
  EXPECT_TRUE(listing(dir).empty());
}

// Laws that failed inside the parallel sweep (verlet at e_n = 1e-9: a rebound that never ended, exit 1;
// a second kappa beyond the reference solver's budget: refused after "1/2 series") are refused before
// it starts: exit 2, no progress line, nothing written.
TEST(TableCli, LawsThatFailedInsideTheSweepAreRefusedBeforeIt) {
  const fs::path dir = fresh_test_dir();
  const auto verlet = run_stickslip({"table", "--kappa", "0.75", "--mu", "0.5", "--en", "1e-9", "--angles", "30",
                                     "--integrator", "verlet", "--out", "t.csv"},
                                    dir);
  expect_refused(verlet, "parameter steps_per_tc = 100 is out of range; allowed: > 927.7");
  const auto kappa = run_stickslip(
      {"table", "--kappa", "0.75", "1e12", "--mu", "0.5", "--en", "0.9", "--angles", "30", "--out", "t.csv"}, dir);
  expect_refused(kappa, "parameter kappa = 1e+12 is out of range");
  EXPECT_EQ(kappa.err.find("series"), std::string::npos) << kappa.err;
  EXPECT_TRUE(listing(dir).empty());
}

}  // namespace
