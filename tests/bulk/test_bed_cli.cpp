// `stickslip bed` as a user runs it: exit codes, messages and the files left behind.
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "bulk/bed.hpp"
#include "bulk/output.hpp"
#include "tests/bulk/bed_cli_runner.hpp"

namespace stickslip::bulk {
namespace {

using bed_cli::fresh_test_dir;
using bed_cli::listing;
using bed_cli::Process;
using bed_cli::run_stickslip;
namespace fs = std::filesystem;

const std::string kScene = std::string(STICKSLIP_SOURCE_DIR) + "/tests/bulk/small_scene.json";
const std::set<std::string> kFinished = {"beta_table.csv", "checkpoint.bin", "contacts.csv", "profiles.csv",
                                         "summary.json"};

std::set<std::string> files_in(const fs::path& dir) {
  std::set<std::string> s;
  for (const auto& n : listing(dir))
    if (n.size() < 4 || n.substr(n.size() - 4) != ".png") s.insert(n);
  return s;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// The scene and seed a run directory's checkpoint and summary were made from.
std::string checkpoint_scene(const fs::path& dir) { return to_json(read_checkpoint(dir.string()).scene()).dump(); }
std::string summary_scene(const fs::path& dir) {
  return nlohmann::json::parse(bed_cli::slurp(dir / "summary.json")).at("scene").dump();
}

TEST(BedCliOutputs, AnExistingDirectoryOfAnotherRunIsRefusedUnlessForced) {
  const fs::path w = fresh_test_dir();
  ASSERT_EQ(run_stickslip({"bed", "--scene", kScene, "--out", "run", "--quiet", "--no-plots"}, w).exit_code, 0);
  const std::string first = bed_cli::slurp(w / "run" / "checkpoint.bin");
  const auto refused = run_stickslip(
      {"bed", "--scene", kScene, "--set", "seed=7", "--out", "run", "--quiet", "--no-plots"}, w);
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_TRUE(contains(refused.err, "run")) << refused.err;
  EXPECT_TRUE(contains(refused.err, "--force")) << refused.err;
  EXPECT_EQ(bed_cli::slurp(w / "run" / "checkpoint.bin"), first);  // untouched
  // --force replaces the directory whole: a file of the old run does not survive.
  std::ofstream(w / "run" / "stale.png") << "old plot";
  const auto forced = run_stickslip(
      {"bed", "--scene", kScene, "--set", "seed=7", "--out", "run", "--quiet", "--no-plots", "--force"}, w);
  ASSERT_EQ(forced.exit_code, 0) << forced.err;
  EXPECT_EQ(files_in(w / "run"), kFinished);
  EXPECT_FALSE(fs::exists(w / "run" / "stale.png"));
  EXPECT_EQ(read_checkpoint((w / "run").string()).scene().seed, 7u);
  EXPECT_EQ(checkpoint_scene(w / "run"), summary_scene(w / "run"));
}

TEST(BedCliOutputs, AnExistingFileAsOutIsRefusedBeforeTheRun) {
  const fs::path w = fresh_test_dir();
  std::ofstream(w / "afile") << "x";
  const auto r = run_stickslip({"bed", "--scene", kScene, "--out", "afile", "--quiet", "--no-plots"}, w);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "afile")) << r.err;
  EXPECT_EQ(bed_cli::slurp(w / "afile"), "x");
}

// A second run into a directory another run is writing is refused (exit 2, "locked"); the first
// finishes with its own files only.
TEST(BedCliOutputs, ASecondConcurrentRunIntoTheSameDirectoryIsRefused) {
  const fs::path w = fresh_test_dir();
  Process first({"bed", "--scene", kScene, "--set", "stages.1.duration=6", "--out", "run", "--quiet", "--no-plots"},
                w, "first");
  // Wait until the first holds the lock.
  bool locked = false;
  for (int i = 0; i < 400 && !locked; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const int fd = ::open((w / "run.lock").c_str(), O_RDWR);
    if (fd < 0) continue;
    locked = ::flock(fd, LOCK_EX | LOCK_NB) != 0;
    ::close(fd);
  }
  ASSERT_TRUE(locked);
  const auto second = run_stickslip(
      {"bed", "--scene", kScene, "--set", "seed=22", "--out", "run", "--quiet", "--no-plots", "--force"}, w);
  EXPECT_EQ(second.exit_code, 2) << second.err;
  EXPECT_TRUE(contains(second.err, "lock")) << second.err;
  const auto r = first.wait();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(files_in(w / "run"), kFinished);
  EXPECT_EQ(read_checkpoint((w / "run").string()).scene().seed, 1u);
  EXPECT_EQ(checkpoint_scene(w / "run"), summary_scene(w / "run"));
  // The lock is released at exit: a new forced run may use the directory.
  EXPECT_EQ(run_stickslip({"bed", "--scene", kScene, "--out", "run", "--quiet", "--no-plots", "--force"}, w).exit_code,
            0);
}

// SIGKILL at many moments of a run that checkpoints every 0.01 time units: DIR is at every moment
// absent or complete (only checkpoint.bin, valid; or the finished set), plus at most one temporary
// sibling; a restart removes the temporaries and finishes bitwise as the uninterrupted run.
TEST(BedCliOutputs, AKillAtAnyMomentLeavesACompleteDirectory) {
  const fs::path w = fresh_test_dir();
  const std::vector<std::string> run_args{"bed",    "--scene", kScene,    "--set",   "checkpoint_interval=0.01",
                                          "--quiet", "--no-plots"};
  auto args_out = [&](const std::string& out) {
    auto a = run_args;
    a.insert(a.end(), {"--out", out});
    return a;
  };
  ASSERT_EQ(run_stickslip(args_out("full"), w).exit_code, 0);
  const std::string full = bed_cli::slurp(w / "full" / "checkpoint.bin");
  int killed_with_checkpoint = 0;
  for (int trial = 0; trial < 8; ++trial) {
    const std::string name = "k" + std::to_string(trial);
    {
      Process p(args_out(name), w, name);
      std::this_thread::sleep_for(std::chrono::milliseconds(20 + 40 * trial));
      p.kill();
      p.wait();
    }
    int temporaries = 0;
    for (const auto& n : listing(w)) {
      if (n.rfind(name + ".tmp-", 0) == 0) ++temporaries;
      EXPECT_NE(n.rfind(name + ".old-", 0), 0u) << n;
    }
    EXPECT_LE(temporaries, 1);
    if (!fs::exists(w / name)) continue;
    const auto present = files_in(w / name);
    EXPECT_TRUE(present == std::set<std::string>{"checkpoint.bin"} || present == kFinished) << name;
    EXPECT_NO_THROW(read_checkpoint((w / name).string())) << name;
    if (present == kFinished) continue;
    ++killed_with_checkpoint;
    const auto r = run_stickslip({"bed", "--restart", name, "--quiet", "--no-plots"}, w);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(bed_cli::slurp(w / name / "checkpoint.bin"), full) << name;
    for (const auto& n : listing(w)) EXPECT_NE(n.rfind(name + ".tmp-", 0), 0u) << n;
  }
  EXPECT_GT(killed_with_checkpoint, 0);
}

// k_n = 100 with checkpoints every 0.02: spheres falling from the lattice overlap by more than
// d/2 after a few checkpoints. Exit 1 with the time, the particle and the cause; DIR keeps the
// last good checkpoint, no summary.
TEST(BedCliBlowUp, ABlowUpStopsWithAMessageAndKeepsTheLastGoodCheckpoint) {
  const fs::path w = fresh_test_dir();
  const auto r = run_stickslip({"bed", "--set", "law.k_n=100", "--set", "number_density=1", "--set",
                                "checkpoint_interval=0.02", "--time", "2", "--out", "run", "--quiet", "--no-plots"},
                               w);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "blew up at t = ")) << r.err;
  EXPECT_TRUE(contains(r.err, "particle")) << r.err;
  EXPECT_TRUE(contains(r.err, "k_n")) << r.err;
  EXPECT_TRUE(contains(r.err, "last good checkpoint")) << r.err;
  ASSERT_EQ(files_in(w / "run"), std::set<std::string>{"checkpoint.bin"});
  const Bed kept = read_checkpoint((w / "run").string());
  EXPECT_GT(kept.clock().time, 0.0);
  EXPECT_NO_THROW(check_blow_up(kept.scene(), Particles{kept.position(), kept.velocity(), kept.omega()}, kept.clock()));
}

}  // namespace
}  // namespace stickslip::bulk
