// The plot scripts are started with an argument vector: a path full of shell syntax reaches the
// script verbatim and runs nothing.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli_runner.hpp"
#include "common/plot.hpp"

namespace fs = std::filesystem;
using stickslip::testing::fresh_test_dir;
using stickslip::testing::slurp;

TEST(RunProgram, ArgumentsAreNotShellSyntax) {
  const fs::path dir = fresh_test_dir();
  const std::string hostile = (dir / "run'; touch PWNED; echo '").string();
  ASSERT_EQ(stickslip::run_program({"touch", hostile}), 0);
  EXPECT_TRUE(fs::exists(hostile));
  EXPECT_FALSE(fs::exists("PWNED"));
  EXPECT_FALSE(fs::exists(dir / "PWNED"));
  EXPECT_EQ(stickslip::run_program({"false"}), 1);
  EXPECT_EQ(stickslip::run_program({"/nonexistent/program"}), -1);
}

TEST(RunPlotScript, PathWithQuotesReachesTheScriptVerbatim) {
  if (stickslip::run_program({"python3", "-c", "import matplotlib"}, true) != 0 &&
      stickslip::run_program({"/usr/bin/python3", "-c", "import matplotlib"}, true) != 0)
    GTEST_SKIP() << "no python3 with matplotlib";
  const fs::path dir = fresh_test_dir();
  const fs::path script = dir / "echo_args.py";
  std::ofstream(script) << "import sys\nopen(sys.argv[1] + '.args', 'w').write('\\n'.join(sys.argv[1:]))\n";
  const std::string out = (dir / "a'b; touch PWNED; echo 'c").string();
  ASSERT_TRUE(stickslip::run_plot_script(script.string(), {out, "$HOME `id`"}, "test"));
  EXPECT_EQ(slurp(out + ".args"), out + "\n$HOME `id`");
  EXPECT_FALSE(fs::exists(dir / "PWNED"));
  EXPECT_FALSE(fs::exists("PWNED"));
}
