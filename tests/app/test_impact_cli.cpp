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
