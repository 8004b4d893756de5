// `stickslip impact` as a user runs it: JSON on stdout and exit 0, or a refusal naming the parameter
// on stderr, exit 2 and nothing on stdout.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

namespace {
using stickslip::testing::CliResult;
using stickslip::testing::run_stickslip;

void expect_refused(const CliResult& r, const std::string& message_part) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(message_part), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(ImpactCli, PrintsOneJsonObject) {
  const auto r = run_stickslip({"impact", "--kappa", "0.75", "--mu", "10", "--en", "0.95", "--angle", "5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j.at("beta").get<double>(), -0.31608504420653916, 1e-12);
  EXPECT_EQ(j.at("regime"), "sticking");
  EXPECT_NE(j.at("command").get<std::string>().find("impact --kappa 0.75"), std::string::npos);
}

TEST(ImpactCli, RefusesBadRestitution) {
  expect_refused(run_stickslip({"impact", "--kappa", "0.5", "--mu", "1", "--en", "1.5", "--angle", "5"}), "e_n = 1.5");
}

TEST(ImpactCli, RefusesVerletAboveTheStabilityLimit) {
  expect_refused(run_stickslip({"impact", "--integrator", "verlet", "--steps-per-tc", "1.5"}), "steps_per_tc");
}

// e_n = 1e-6 at 100 steps per t_c: velocity Verlet's normal mode is over-damped there (omega_0 dt >= 2(1 - zeta))
// and the overlap never came back to zero ("verlet impact did not end within 50 contact times", exit 1).
TEST(ImpactCli, RefusesAVerletStepAtWhichTheContactCannotEnd) {
  expect_refused(run_stickslip({"impact", "--en", "1e-6", "--integrator", "verlet", "--steps-per-tc", "100"}),
                 "parameter steps_per_tc = 100 is out of range; allowed: > 284.58");
  const auto r = run_stickslip({"impact", "--en", "1e-6", "--integrator", "verlet", "--steps-per-tc", "300"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out).at("e_n").is_number());
}

// CLI11 read --mu 1e-400 as 0 and ran mu = 0 (exit 0), and --en 1e400 as inf (refused as "e_n = inf"):
// a number the text does not denote is refused by the option's name, as --set and scene files refuse it.
TEST(ImpactCli, NumbersThatUnderflowOrOverflowADoubleAreRefusedByName) {
  expect_refused(run_stickslip({"impact", "--mu", "1e-400"}),
                 "parameter --mu = 1e-400 is not accepted; required: 0 or a number of magnitude >= "
                 "2.2250738585072014e-308 (it underflows a double)");
  expect_refused(run_stickslip({"impact", "--angle", "-1e-310"}), "parameter --angle = -1e-310");
  expect_refused(run_stickslip({"impact", "--en", "1e400"}),
                 "parameter --en = 1e400 is not accepted; required: a number of magnitude <= 1.7976931348623157e+308 "
                 "(it overflows a double)");
  expect_refused(run_stickslip({"impact", "--spin-i", "0", "1e999", "0"}), "parameter --spin-i = 1e999");
  for (const char* zero : {"0", "0.0e-400", "-0"}) {
    const auto r = run_stickslip({"impact", "--mu", zero});
    EXPECT_EQ(r.exit_code, 0) << zero << ": " << r.err;
  }
}

// README: "non-finite values of any parameter are refused by name"; --gamma-n used to fall back to e_n.
TEST(ImpactCli, RefusesNegativeOrNonFiniteGammaN) {
  expect_refused(run_stickslip({"impact", "--gamma-n", "-1"}), "gamma_n = -1");
  expect_refused(run_stickslip({"impact", "--gamma-n", "nan"}), "gamma_n = nan");
  const auto r = run_stickslip({"impact", "--gamma-n", "0"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("inputs").at("damping_input"), "gamma_per_unit_mass");
  EXPECT_NEAR(j.at("e_n").get<double>(), 1.0, 1e-12);  // γ_n = 0: no normal damping
}

TEST(ImpactCli, UsageErrorsExitTwo) {
  expect_refused(run_stickslip({"impact", "--kappa", "abc"}), "--kappa");
  expect_refused(run_stickslip({"impact", "--no-such-option"}), "--no-such-option");
  expect_refused(run_stickslip({"impact", "--spin-i", "1", "2"}), "--spin-i");
}

// `stickslip impact table …` used to run the impact and ignore "table".
TEST(ImpactCli, RefusesASecondSubcommand) {
  expect_refused(run_stickslip({"impact", "table", "--angle", "5"}), "table");
}

// Each of these printed e_n or β = null (or a wrong β) with exit 0, or hung.
TEST(ImpactCli, ExtremeInputsGiveNumbersOrARefusalNeverNull) {
  const std::vector<std::vector<std::string>> computed{
      {"--gamma-t-ratio", "5e3"}, {"--gamma-t-ratio", "1e4"}, {"--angle", "1e-12"}, {"--angle", "1e-300"},
      {"--speed", "1e-170"},      {"--speed", "1e155"},       {"--kn", "1e308"}};
  for (const auto& extra : computed) {
    std::vector<std::string> args{"impact"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run_stickslip(args);
    ASSERT_EQ(r.exit_code, 0) << extra[0] << " " << extra[1] << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_TRUE(j.at("beta").is_number() && j.at("e_n").is_number()) << extra[0] << " " << extra[1];
  }
  expect_refused(run_stickslip({"impact", "--kappa", "1e308"}), "kappa = 1e+308");
  expect_refused(run_stickslip({"impact", "--gamma-t-ratio", "1e308"}), "gamma_t_ratio = 1e+308");
}

}  // namespace
