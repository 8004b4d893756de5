// `stickslip calibrate` as a user runs it: the shipped example, its outputs, every refused input of
// the interface (exit 2, the parameter named, nothing written), and the fitted law.json run as is by
// `stickslip bed`.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>
#include <tuple>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

namespace {
using namespace stickslip::testing;

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

// e_t of κ = 0.75, μ = 0.3, e_n = 0.9 (wall, reference solver, printed to 4 digits) at 8 angles.
const std::string kGood =
    "# synthetic: stickslip impact --contact wall --kappa 0.75 --mu 0.3 --en 0.9, e_t = (1 - 0.4 beta)/1.4\n"
    "angle,e_t,e_t_err\n";

std::string good_data() {
  // Generated through the CLI so the test does not hard-code solver output.
  std::string text = kGood;
  for (double a : {5.0, 15.0, 25.0, 35.0, 45.0, 55.0, 65.0, 75.0, 85.0}) {
    const auto r = run_stickslip(
        {"impact", "--contact", "wall", "--kappa", "0.75", "--mu", "0.3", "--en", "0.9", "--angle", std::to_string(a)});
    const double beta = nlohmann::json::parse(r.out)["beta"].get<double>();
    text += std::to_string(a) + "," + std::to_string((1 - 0.4 * beta) / 1.4) + ",0.005\n";
  }
  return text;
}

std::vector<std::string> calibrate_args(const std::string& data, const std::string& out = "cal") {
  return {"calibrate",          "--data", data,   "--fit", "kappa,mu", "--fix", "e_n=0.9", "--out", out, "--no-plots",
          "--max-steps-per-tc", "300",    "--kn", "1e4"};
}

TEST(CalibrateCli, FitsTheExampleAndWritesEveryOutput) {
  const fs::path w = fresh_test_dir();
  write(w / "data.csv", good_data());
  const auto r = run_stickslip(calibrate_args("data.csv"), w);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"calibration.json", "fit.csv", "law.json", "lammps.in"})
    EXPECT_TRUE(fs::exists(w / "cal" / f)) << f;
  const auto j = nlohmann::json::parse(slurp(w / "cal" / "calibration.json"));
  EXPECT_NEAR(j["best"]["kappa"]["value"].get<double>(), 0.75, 4 * j["best"]["kappa"]["stderr"].get<double>() + 1e-3);
  EXPECT_NEAR(j["best"]["mu"]["value"].get<double>(), 0.3, 4 * j["best"]["mu"]["stderr"].get<double>() + 1e-3);
  EXPECT_EQ(j["command"].get<std::string>().find(STICKSLIP_BINARY), 0u);
  EXPECT_TRUE(j.contains("code_version"));
  EXPECT_EQ(j["data_file"], "data.csv");
  EXPECT_TRUE(j["time_step"].contains("ladder"));
  EXPECT_EQ(j["data_source"][0].get<std::string>().rfind("synthetic", 0), 0u);
  const std::string csv = slurp(w / "cal" / "fit.csv");
  EXPECT_NE(csv.find("# command: "), std::string::npos);
  EXPECT_NE(csv.find("angle_deg,e_n,beta,e_t,regime"), std::string::npos);
  EXPECT_NE(slurp(w / "cal" / "lammps.in").find("pair_coeff * *"), std::string::npos);
  // Missing parent directories are made (as `stickslip bed --out runs/x` does).
  ASSERT_EQ(run_stickslip(calibrate_args("data.csv", "runs/deeper/cal"), w).exit_code, 0);
  EXPECT_TRUE(fs::exists(w / "runs" / "deeper" / "cal" / "law.json"));
  // A second run replaces its own earlier output; with --end both it fits both rules and keeps the better.
  auto both = calibrate_args("data.csv");
  both.insert(both.end(), {"--end", "both"});
  ASSERT_EQ(run_stickslip(both, w).exit_code, 0);
  const auto b = nlohmann::json::parse(slurp(w / "cal" / "calibration.json"));
  ASSERT_EQ(b["end_rule_comparison"].size(), 2u);
  const auto& e = b["end_rule_comparison"];
  const int chosen = e[0]["chosen"].get<bool>() ? 0 : 1;
  EXPECT_LE(e[chosen]["chi2"].get<double>(), e[1 - chosen]["chi2"].get<double>());
  EXPECT_EQ(b["end_rule"], e[chosen]["end_rule"]);
}

TEST(CalibrateCli, FittedLawRunsAsIsInTheBed) {
  const fs::path w = fresh_test_dir();
  write(w / "data.csv", good_data());
  ASSERT_EQ(run_stickslip(calibrate_args("data.csv"), w).exit_code, 0);
  const auto bed =
      run_stickslip({"bed", "--scene", "cal/law.json", "--time", "0.1", "--out", "bed", "--quiet", "--no-plots"}, w);
  ASSERT_EQ(bed.exit_code, 0) << bed.err;
  const auto summary = nlohmann::json::parse(slurp(w / "bed" / "summary.json"));
  const auto law = nlohmann::json::parse(slurp(w / "cal" / "law.json"))["law"];
  EXPECT_EQ(summary.dump().find("\"kappa\":" + law["kappa"].dump()) != std::string::npos, true)
      << summary.dump().substr(0, 400);
}

struct BadCase {
  std::string data;                // file contents ("" : an empty file)
  std::vector<std::string> extra;  // replaces the default --fit/--fix when non-empty
  std::string name;                // what the message must name
};

TEST(CalibrateCli, RefusesEveryBadInputByNameAndWritesNothing) {
  const std::string h = "angle,e_t\n";
  const std::vector<BadCase> cases{
      {"", {}, "--data"},
      {h + "30,0.8\n", {}, "data rows"},
      {"e_t,e_n\n0.8,0.9\n0.7,0.9\n", {}, "--data column"},
      {"angle,e_t,spin\n10,0.8,1\n20,0.7,1\n", {}, "--data column"},
      {h + "0,0.8\n20,0.7\n", {}, "angle (row 1)"},
      {h + "10,0.8\n90,0.7\n", {}, "angle (row 2)"},
      {h + "10,0.8\n-5,0.7\n", {}, "angle (row 2)"},
      {"angle,beta\n10,0.5\n20,1.2\n", {}, "beta (row 2)"},
      {h + "10,1.1\n20,0.7\n", {}, "e_t (row 1)"},
      {"angle,e_n\n10,0.9\n20,-0.1\n", {}, "e_n (row 2)"},
      {h + "10,nan\n20,0.7\n", {}, "e_t (row 1)"},
      {h + "10,0.8\n20,abc\n", {}, "--data row 2 e_t"},
      {h + "10,0.8\n20,0.7\n", {"--fit", "kappa,mu", "--fix", "e_n=0.9,mu=0.3"}, "--fix mu"},
      {"angle,e_t,e_n\n10,0.8,0.9\n20,0.7,0.9\n30,0.7,0.9\n",
       {"--fit", "kappa,mu,e_n", "--bounds", "e_n=0.2:0.5"},
       "--bounds e_n"},
      {h + "10,0.8\n20,0.7\n", {"--fit", "kappa,spin", "--fix", "e_n=0.9"}, "--fit"},
      {h + "10,0.8\n20,0.7\n", {"--fit", "kappa,mu"}, "e_n"},
      {h + "10,0.8\n20,0.7\n30,0.7\n",
       {"--fit", "kappa,mu", "--fix", "e_n=0.9", "--dt-tolerance", "0"},
       "--dt-tolerance"},
      {h + "10,0.8\n20,0.7\n30,0.7\n", {"--fit", "kappa,mu", "--fix", "e_n=0.9", "--end", "sometimes"}, "--end"},
      // 1e-400 was "not a number"; it is one, which a double cannot hold.
      {h + "10,0.8\n20,0.7\n30,0.7\n",
       {"--fit", "kappa", "--fix", "e_n=0.9,mu=1e-400"},
       "--fix mu = 1e-400 is not accepted; required: 0 or a number of magnitude >= 2.2250738585072014e-308"},
      {h + "10,0.8\n20,0.7\n30,0.7\n",
       {"--fit", "kappa,mu", "--fix", "e_n=0.9", "--bounds", "mu=0:1e400"},
       "--bounds mu upper = 1e400 is not accepted; required: a number of magnitude <= 1.7976931348623157e+308"},
  };
  for (const auto& c : cases) {
    const fs::path w = fresh_test_dir();
    write(w / "data.csv", c.data);
    std::vector<std::string> args{"calibrate", "--data", "data.csv", "--out", "cal", "--no-plots"};
    const std::vector<std::string> fit =
        c.extra.empty() ? std::vector<std::string>{"--fit", "kappa,mu", "--fix", "e_n=0.9"} : c.extra;
    args.insert(args.end(), fit.begin(), fit.end());
    const auto before = listing(w);
    const auto r = run_stickslip(args, w);
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find("parameter " + c.name), std::string::npos) << c.name << ": " << r.err;
    EXPECT_EQ(listing(w), before) << c.name;
  }
}

// The time step search integrates the law in the units of --kn, --mass and --diameter: --mass 1e-300 ran
// for minutes and --diameter 1e-300 ended in "non-finite e_n or beta" (exit 1), both found by the CLI
// fuzz test. Refused beyond [1e-100, 1e100]; at the corners of that box the ladder is the default
// units' (Verlet at dt = t_c/N is scale-free), so the time step is the same.
TEST(CalibrateCli, UnitsBeyondTheRangeTheContactCanBeIntegratedInAreRefused) {
  const fs::path w = fresh_test_dir();
  write(w / "data.csv", good_data());
  const auto with_units = [](const std::vector<std::string>& units, const std::string& out) {
    std::vector<std::string> args{"calibrate", "--data",  "data.csv", "--fit", "kappa,mu",
                                  "--fix",     "e_n=0.9", "--out",    out,     "--no-plots"};
    args.insert(args.end(), units.begin(), units.end());
    return args;
  };
  for (const auto& [option, value, shown] :
       std::vector<std::tuple<std::string, std::string, std::string>>{{"--mass", "1e-300", "1e-300"},
                                                                      {"--diameter", "1e-300", "1e-300"},
                                                                      {"--kn", "1e101", "1e+101"},
                                                                      {"--mass", "1e300", "1e+300"}}) {
    const auto r = run_stickslip(with_units({option, value}, "cal"), w);
    EXPECT_EQ(r.exit_code, 2) << option << " " << value << ": " << r.err;
    EXPECT_NE(r.err.find(fmt::format("parameter {} = {} is out of range; allowed: [1e-100, 1e100]", option, shown)),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(w / "cal"));
  }
  const auto steps = [&](const std::vector<std::string>& units, const std::string& out) {
    const auto args = with_units(units, out);
    const auto r = run_stickslip(args, w);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(slurp(w / out / "calibration.json")).at("time_step").at("steps_per_tc").get<double>();
  };
  const double n = steps({}, "default");
  EXPECT_EQ(steps({"--kn", "1e100", "--mass", "1e-100", "--diameter", "1e-100"}, "small"), n);
  EXPECT_EQ(steps({"--kn", "1e-100", "--mass", "1e100", "--diameter", "1e100"}, "large"), n);
}

TEST(CalibrateCli, RefusesAnOutputDirectoryOfSomethingElse) {
  const fs::path w = fresh_test_dir();
  write(w / "data.csv", good_data());
  fs::create_directories(w / "cal");
  write(w / "cal" / "precious.txt", "keep");
  const auto r = run_stickslip(calibrate_args("data.csv"), w);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("parameter --out"), std::string::npos) << r.err;
  EXPECT_EQ(listing(w / "cal"), std::vector<std::string>{"precious.txt"});
  // A refused run makes none of the missing parents of --out.
  auto refused = calibrate_args("data.csv", "runs/x");
  refused[4] = "kappa,spin";
  EXPECT_EQ(run_stickslip(refused, w).exit_code, 2);
  EXPECT_FALSE(fs::exists(w / "runs"));
  // The working directory itself cannot be the output: it would be replaced whole.
  auto here = calibrate_args("data.csv", ".");
  const auto r2 = run_stickslip(here, w);
  EXPECT_EQ(r2.exit_code, 2);
  EXPECT_NE(r2.err.find("parameter --out"), std::string::npos) << r2.err;
}

}  // namespace
