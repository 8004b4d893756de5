// The command line as a whole: usage errors, the documented exit code 2, option spellings.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli_runner.hpp"

namespace {
namespace fs = std::filesystem;
using stickslip::testing::fresh_test_dir;
using stickslip::testing::run_stickslip;

TEST(MainCli, UnknownSubcommandOrOptionExitsTwo) {
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"--no-such-option"}, {"table", "--kappa"}, {"precision", "--nope"}, {"bed", "--time", "x"}}) {
    const auto r = run_stickslip(args);
    EXPECT_EQ(r.exit_code, 2) << args.front() << ": " << r.err;
    EXPECT_FALSE(r.err.empty());
  }
}

TEST(MainCli, HelpAndVersionExitZero) {
  auto r = run_stickslip({"--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("impact"), std::string::npos);
  r = run_stickslip({"--version"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_FALSE(r.out.empty());
}

// `precision --no-plot` vs `bed --no-plots`: both subcommands take both spellings. The run is
// stopped at once by an --out that is a file, which shows the flag itself was accepted.
TEST(MainCli, NoPlotsIsSpelledTheSameEverywhere) {
  const fs::path dir = fresh_test_dir();
  std::ofstream(dir / "afile") << "x";
  for (const char* flag : {"--no-plots", "--no-plot"}) {
    const auto r = run_stickslip({"precision", flag, "--out", "afile"}, dir);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("--out = afile"), std::string::npos) << flag << ": " << r.err;
  }
  for (const char* flag : {"--no-plots", "--no-plot"}) {
    const auto r = run_stickslip({"bed", flag, "--help"}, dir);
    EXPECT_EQ(r.exit_code, 0) << flag << ": " << r.err;
  }
}

}  // namespace
