// `stickslip bed` as a user runs it: exit codes, messages and the files left behind.
#include <gtest/gtest.h>
#include <sys/file.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "bulk/bed/bed.hpp"
#include "bulk/io/output.hpp"
#include "cli_runner.hpp"

namespace stickslip::bulk {
namespace {

using stickslip::testing::fresh_test_dir;
using stickslip::testing::listing;
using stickslip::testing::Process;
using stickslip::testing::run_stickslip;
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
  return nlohmann::json::parse(stickslip::testing::slurp(dir / "summary.json")).at("scene").dump();
}

TEST(BedCliOutputs, AnExistingDirectoryOfAnotherRunIsRefusedUnlessForced) {
  const fs::path w = fresh_test_dir();
  ASSERT_EQ(run_stickslip({"bed", "--scene", kScene, "--out", "run", "--quiet", "--no-plots"}, w).exit_code, 0);
  const std::string first = stickslip::testing::slurp(w / "run" / "checkpoint.bin");
  const auto refused =
      run_stickslip({"bed", "--scene", kScene, "--set", "seed=7", "--out", "run", "--quiet", "--no-plots"}, w);
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_TRUE(contains(refused.err, "run")) << refused.err;
  EXPECT_TRUE(contains(refused.err, "--force")) << refused.err;
  EXPECT_EQ(stickslip::testing::slurp(w / "run" / "checkpoint.bin"), first);  // untouched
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
  EXPECT_EQ(stickslip::testing::slurp(w / "afile"), "x");
}

// A second run into a directory another run is writing is refused (exit 2, "locked"); the first
// finishes with its own files only.
TEST(BedCliOutputs, ASecondConcurrentRunIntoTheSameDirectoryIsRefused) {
  const fs::path w = fresh_test_dir();
  Process first({"bed", "--scene", kScene, "--set", "stages.1.duration=6", "--out", "run", "--quiet", "--no-plots"}, w,
                "first");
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

// SIGKILL at many moments of a run that checkpoints every 0.02 time units: DIR is at every moment
// absent or complete (only checkpoint.bin, valid; or the finished set), plus at most one temporary
// sibling; a restart removes the temporaries and finishes bitwise as the uninterrupted run.
TEST(BedCliOutputs, AKillAtAnyMomentLeavesACompleteDirectory) {
  const fs::path w = fresh_test_dir();
  const std::vector<std::string> run_args{"bed",     "--scene",   kScene, "--set", "checkpoint_interval=0.02",
                                          "--quiet", "--no-plots"};
  auto args_out = [&](const std::string& out) {
    auto a = run_args;
    a.insert(a.end(), {"--out", out});
    return a;
  };
  ASSERT_EQ(run_stickslip(args_out("full"), w).exit_code, 0);
  const std::string full = stickslip::testing::slurp(w / "full" / "checkpoint.bin");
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
    EXPECT_EQ(stickslip::testing::slurp(w / name / "checkpoint.bin"), full) << name;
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

nlohmann::json summary_of(const fs::path& dir) {
  return nlohmann::json::parse(stickslip::testing::slurp(dir / "summary.json"));
}

bool has_note(const nlohmann::json& summary, const std::string& part) {
  for (const auto& n : summary.at("notes"))
    if (contains(n.get<std::string>(), part)) return true;
  return false;
}

// A bad --set value or an unknown key: refused by name, exit 2, no output directory.
TEST(BedCli, BadSettingsAreRefusedByNameWithNothingWritten) {
  const fs::path w = fresh_test_dir();
  for (const auto& [setting, name] :
       std::vector<std::pair<std::string, std::string>>{{"law.mu=-1", "law.mu"}, {"law.muu=1", "law.muu"}}) {
    const auto r = run_stickslip({"bed", "--set", setting, "--out", "run", "--quiet", "--no-plots"}, w);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_TRUE(contains(r.err, "parameter " + name)) << r.err;
    EXPECT_FALSE(fs::exists(w / "run"));
    EXPECT_FALSE(fs::exists(w / "run.lock"));
  }
}

// Run to the end vs stopped at 1.3 (as if killed after a checkpoint) and continued with
// --restart: byte-identical checkpoints (the whole state) and contact records; a truncated
// checkpoint is refused with nothing written.
TEST(BedCli, ARestartIsBitwiseIdenticalAndATruncatedCheckpointIsRefused) {
  const fs::path w = fresh_test_dir();
  ASSERT_EQ(run_stickslip({"bed", "--scene", kScene, "--out", "full", "--quiet", "--no-plots"}, w).exit_code, 0);
  ASSERT_EQ(run_stickslip({"bed", "--scene", kScene, "--out", "split", "--quiet", "--no-plots", "--stop-at", "1.3"}, w)
                .exit_code,
            0);
  EXPECT_EQ(files_in(w / "split"), std::set<std::string>{"checkpoint.bin"});
  ASSERT_EQ(run_stickslip({"bed", "--restart", "split", "--quiet", "--no-plots"}, w).exit_code, 0);
  EXPECT_EQ(stickslip::testing::slurp(w / "full" / "checkpoint.bin"),
            stickslip::testing::slurp(w / "split" / "checkpoint.bin"));
  auto records = [](const fs::path& csv) {
    std::string out;
    std::istringstream lines(stickslip::testing::slurp(csv));
    long n = 0;
    for (std::string line; std::getline(lines, line);)
      if (!line.empty() && line[0] != '#') out += line + "\n", ++n;
    return std::make_pair(out, n);
  };
  const auto full = records(w / "full" / "contacts.csv"), split = records(w / "split" / "contacts.csv");
  EXPECT_EQ(full.first, split.first);
  EXPECT_GT(full.second, 10);
  ASSERT_EQ(run_stickslip({"bed", "--scene", kScene, "--out", "bad", "--quiet", "--no-plots", "--stop-at", "0.5"}, w)
                .exit_code,
            0);
  const std::string bytes = stickslip::testing::slurp(w / "bad" / "checkpoint.bin");
  std::ofstream(w / "bad" / "checkpoint.bin", std::ios::binary | std::ios::trunc) << bytes.substr(0, 1000);
  const auto r = run_stickslip({"bed", "--restart", "bad", "--quiet", "--no-plots"}, w);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(contains(r.err, "checkpoint")) << r.err;
  EXPECT_EQ(files_in(w / "bad"), std::set<std::string>{"checkpoint.bin"});
}

// Defect 1: a plan whose sampling stages take no sample crashed in write_outputs (exit 139).
TEST(BedCliDefects, ARunWithoutSamplesWritesNullStatisticsNotACrash) {
  const fs::path w = fresh_test_dir();
  for (const auto& extra :
       std::vector<std::vector<std::string>>{{"--time", "0.04"}, {"--time", "0.1", "--set", "sample_interval=100"}}) {
    fs::remove_all(w / "run");
    std::vector<std::string> args{"bed", "--out", "run", "--quiet", "--no-plots"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run_stickslip(args, w);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = summary_of(w / "run");
    EXPECT_EQ(j.at("samples"), 0);
    EXPECT_TRUE(j.at("K").is_null());
    EXPECT_TRUE(j.at("T_o_fit").is_null());
    EXPECT_TRUE(has_note(j, "no samples"));
  }
}

// Defect 9: values that were silently ignored are refused by name (exit 2), nothing written.
TEST(BedCliDefects, BadOptionValuesAreRefusedByName) {
  const fs::path w = fresh_test_dir();
  ASSERT_EQ(
      run_stickslip({"bed", "--scene", kScene, "--out", "stopped", "--stop-at", "0.3", "--quiet", "--no-plots"}, w)
          .exit_code,
      0);
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--time", "0"}, "--time"},
      {{"--time", "-1"}, "--time"},
      {{"--time", "nan"}, "--time"},
      {{"--stop-at", "-1"}, "--stop-at"},
      {{"--stop-at", "nan"}, "--stop-at"},
      {{"--restart", ""}, "--restart"},
      {{"--scene", ""}, "--scene"},
      {{"--export-lammps", ""}, "--export-lammps"},
      {{"--restart", "stopped", "--time", "-1"}, "--time"},
  };
  for (const auto& [extra, name] : cases) {
    std::vector<std::string> args{"bed", "--out", "out", "--quiet", "--no-plots"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run_stickslip(args, w);
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.err;
    EXPECT_TRUE(contains(r.err, name)) << r.err;
    EXPECT_FALSE(fs::exists(w / "out")) << name;
  }
}

// Defect 10: U_0 = 0 gave K = null and -nan/-inf cells; no contact records gave the −1 sentinel
// as median β and eq. (7)/(8) computed from it.
TEST(BedCliDefects, AStillWallAndNoContactRecordsGiveNoNaN) {
  const fs::path w = fresh_test_dir();
  for (const std::string still : {"frequency=0", "amplitude=0"}) {
    fs::remove_all(w / "run");
    const auto r = run_stickslip({"bed", "--scene", kScene, "--set", still, "--set", "max_contact_records=0", "--out",
                                  "run", "--quiet", "--no-plots"},
                                 w);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string profiles = stickslip::testing::slurp(w / "run" / "profiles.csv");
    std::string data;
    std::istringstream lines(profiles);
    for (std::string line; std::getline(lines, line);)
      if (!line.empty() && line[0] != '#') data += line + "\n";
    EXPECT_FALSE(contains(data, "nan")) << still;
    EXPECT_FALSE(contains(data, "inf")) << still;
    const auto j = summary_of(w / "run");
    EXPECT_TRUE(j.at("K").is_number()) << still;
    EXPECT_TRUE(j.at("median_pair_beta").is_null()) << still;
    EXPECT_TRUE(j.at("T_o_eq7").is_null());
    EXPECT_TRUE(j.at("T_o_eq8").is_null());
    EXPECT_TRUE(has_note(j, "no contacts"));
  }
}

// Defect 12: restarting a finished run overwrote wall_seconds, the rate and the command.
TEST(BedCliDefects, RestartingAFinishedRunIsRefusedAndLeavesItsSummary) {
  const fs::path w = fresh_test_dir();
  ASSERT_EQ(run_stickslip({"bed", "--scene", kScene, "--out", "run", "--quiet", "--no-plots"}, w).exit_code, 0);
  const std::string before = stickslip::testing::slurp(w / "run" / "summary.json");
  const auto r = run_stickslip({"bed", "--restart", "run", "--quiet", "--no-plots"}, w);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "finished")) << r.err;
  EXPECT_EQ(stickslip::testing::slurp(w / "run" / "summary.json"), before);
}

// summary.json without what differs between two runs of one scene on one machine: the wall times,
// the rates per wall second, the command line and the code version.
nlohmann::json statistics_of(const fs::path& dir) {
  nlohmann::json j = summary_of(dir);
  for (const char* k : {"wall_seconds", "command", "code_version"}) {
    EXPECT_TRUE(j.contains(k)) << k;
    j.erase(k);
  }
  for (auto it = j.begin(); it != j.end();)
    it = it.key().size() > 11 && it.key().substr(it.key().size() - 11) == "_per_second" ? j.erase(it) : std::next(it);
  return j;
}

// A CSV without its "# code_version:" and "# command:" lines (the rest of its header included).
std::string csv_without_provenance(const fs::path& file) {
  std::istringstream in(stickslip::testing::slurp(file));
  std::string out, line;
  while (std::getline(in, line))
    if (line.rfind("# code_version:", 0) != 0 && line.rfind("# command:", 0) != 0) out += line + '\n';
  return out;
}

// --keep chooses the files besides summary.json, profiles.csv and beta_table.csv; every statistic of
// summary.json (β, ΔE, E_exch, Θ quartiles, regime fractions, profiles) is the same whichever are
// kept, for both engines (they are computed from the run in memory).
TEST(BedCliOutputs, KeepChoosesContactsAndCheckpointAndLeavesTheSummaryUnchanged) {
  const fs::path w = fresh_test_dir();
  auto bed = [&](const std::string& out, std::vector<std::string> extra) {
    std::vector<std::string> a{"bed", "--scene", kScene, "--out", out, "--quiet", "--no-plots"};
    a.insert(a.end(), extra.begin(), extra.end());
    return run_stickslip(a, w);
  };
  for (const std::string engine : {"soft", "event"}) {
    SCOPED_TRACE(engine);
    const std::vector<std::string> e{"--set", "engine=" + engine};
    auto with = [&](std::vector<std::string> extra) {
      extra.insert(extra.end(), e.begin(), e.end());
      return extra;
    };
    ASSERT_EQ(bed(engine + "_all", with({})).exit_code, 0);
    ASSERT_EQ(bed(engine + "_none", with({"--keep", "none"})).exit_code, 0);
    ASSERT_EQ(bed(engine + "_contacts", with({"--keep", "contacts"})).exit_code, 0);
    ASSERT_EQ(bed(engine + "_both", with({"--keep", "checkpoint,contacts"})).exit_code, 0);
    EXPECT_EQ(files_in(w / (engine + "_all")), kFinished);
    EXPECT_EQ(files_in(w / (engine + "_both")), kFinished);
    EXPECT_EQ(files_in(w / (engine + "_none")),
              (std::set<std::string>{"beta_table.csv", "profiles.csv", "summary.json"}));
    EXPECT_EQ(files_in(w / (engine + "_contacts")),
              (std::set<std::string>{"beta_table.csv", "contacts.csv", "profiles.csv", "summary.json"}));
    const nlohmann::json all = statistics_of(w / (engine + "_all"));
    EXPECT_GT(all.at("contacts_recorded").get<double>(), 0);  // there are contact statistics to compare
    EXPECT_TRUE(all.at("theta_Q2_ratio_total").is_number());
    EXPECT_EQ(statistics_of(w / (engine + "_none")), all);
    EXPECT_EQ(statistics_of(w / (engine + "_contacts")), all);
    for (const char* f : {"profiles.csv", "beta_table.csv"})
      EXPECT_EQ(csv_without_provenance(w / (engine + "_none") / f), csv_without_provenance(w / (engine + "_all") / f))
          << f;
    EXPECT_EQ(csv_without_provenance(w / (engine + "_contacts") / "contacts.csv"),
              csv_without_provenance(w / (engine + "_all") / "contacts.csv"));
  }
  for (const char* bad : {"", "contact", "contacts,", ",contacts", "none,contacts"}) {
    const auto r = bed("bad", {"--keep", bad});
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "--keep")) << r.err;
    EXPECT_TRUE(contains(r.err, "contacts, checkpoint")) << r.err;  // the allowed values
    EXPECT_FALSE(fs::exists(w / "bad"));
  }
}

// The plots are the same whichever files are kept: beta.png (the contacts of contacts.csv against
// beta_table.csv) is made before a contacts.csv that is not kept is dropped.
TEST(BedCliOutputs, KeepNoneMakesTheSamePlots) {
  const fs::path w = fresh_test_dir();
  for (const std::string keep : {"contacts", "none"}) {
    // The default scene for 1 + 1 units of the event engine: the small scene has too few particles to plot.
    const auto r = run_stickslip({"bed", "--set", "engine=event", "--set", "stages.0.duration=1", "--set",
                                  "stages.1.duration=1", "--out", keep, "--quiet", "--keep", keep},
                                 w);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  if (!fs::exists(w / "contacts" / "temperatures.png")) GTEST_SKIP() << "no python3 with matplotlib: no plots";
  std::set<std::string> pngs;
  for (const auto& n : listing(w / "contacts"))
    if (n.size() > 4 && n.substr(n.size() - 4) == ".png") pngs.insert(n);
  EXPECT_TRUE(pngs.count("beta.png"));
  for (const auto& png : pngs) EXPECT_TRUE(fs::is_regular_file(w / "none" / png)) << png;
  EXPECT_FALSE(fs::exists(w / "none" / "contacts.csv"));
}

// A finished run that kept no checkpoint has nothing to continue from: --restart says so by name.
TEST(BedCliOutputs, RestartingAFinishedRunThatKeptNoCheckpointSaysSo) {
  const fs::path w = fresh_test_dir();
  ASSERT_EQ(run_stickslip({"bed", "--scene", kScene, "--out", "run", "--quiet", "--no-plots", "--keep", "contacts"}, w)
                .exit_code,
            0);
  const std::string before = stickslip::testing::slurp(w / "run" / "summary.json");
  const auto r = run_stickslip({"bed", "--restart", "run", "--quiet", "--no-plots"}, w);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "--restart")) << r.err;
  EXPECT_TRUE(contains(r.err, "kept no checkpoint")) << r.err;
  EXPECT_TRUE(contains(r.err, "--keep checkpoint")) << r.err;
  EXPECT_EQ(stickslip::testing::slurp(w / "run" / "summary.json"), before);
}

// Defect 12: outputs record paths inside the repository relative to it, not the machine's.
TEST(BedCliDefects, TheRecordedCommandHasNoAbsoluteRepositoryPath) {
  const fs::path w = fresh_test_dir();
  ASSERT_EQ(run_stickslip({"bed", "--scene", kScene, "--out", "run", "--quiet", "--no-plots"}, w).exit_code, 0);
  const std::string command = summary_of(w / "run").at("command");
  EXPECT_FALSE(contains(command, STICKSLIP_SOURCE_DIR)) << command;
  EXPECT_TRUE(contains(command, " tests/bulk/small_scene.json")) << command;
  EXPECT_FALSE(contains(stickslip::testing::slurp(w / "run" / "profiles.csv"), STICKSLIP_SOURCE_DIR));
}

// Defect 7 (bed part): --export-lammps of a directory left d.data and .d.tmp behind.
TEST(BedCliDefects, ExportLammpsToADirectoryIsRefusedAndWritesNothing) {
  const fs::path w = fresh_test_dir();
  fs::create_directory(w / "d");
  const auto r = run_stickslip({"bed", "--scene", kScene, "--export-lammps", "d"}, w);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "d is a directory")) << r.err;
  EXPECT_EQ(listing(w), std::vector<std::string>{"d"});
  EXPECT_TRUE(listing(w / "d").empty());
}

}  // namespace
}  // namespace stickslip::bulk

namespace stickslip::bulk {
namespace {

// `lmp` on PATH, or empty.
std::string find_lmp() {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  for (std::string d; std::getline(dirs, d, ':');)
    if (!d.empty() && ::access((fs::path(d) / "lmp").c_str(), X_OK) == 0) return (fs::path(d) / "lmp").string();
  return "";
}

// The README's loop on a tiny scene: export -> lmp -> analyze, against `stickslip bed` on the
// same scene from the same state. The stages differ in dt, so the deck re-phases its wall.
TEST(LammpsLoop, ATinySceneRunByLammpsIsAnalysedLikeTheBed) {
  const std::string lmp = find_lmp();
  if (lmp.empty())
    GTEST_SKIP() << "lmp (LAMMPS) is not on PATH: install Debian's lammps to run the export -> lmp -> analyze loop";
  const fs::path w = fresh_test_dir();
  const std::vector<std::string> scene = {
      "--scene", kScene, "--set",
      R"(stages=[{"name":"equilibrate","duration":5,"steps_per_tc":10,"sample":false},{"name":"sample","duration":5,"steps_per_tc":20,"sample":true}])"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = {"bed"};
    a.insert(a.end(), scene.begin(), scene.end());
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  const auto exported = run_stickslip(with({"--export-lammps", "in.bed", "--lammps-contact-window", "5"}), w);
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  // MPI ranks split the base, not the tall z side (one rank would hold the whole bed).
  const std::string deck = stickslip::testing::slurp(w / "in.bed");
  EXPECT_LT(deck.find("\nprocessors * * 1\n"), deck.find("\nread_data "));
  ASSERT_EQ(Process::run_program({lmp, "-in", "in.bed", "-log", "lammps.log", "-screen", "none"}, w).exit_code, 0)
      << stickslip::testing::slurp(w / "lammps.log");
  const auto analysed = run_stickslip({"analyze", "--lammps", ".", "--out", "lammps", "--no-plots"}, w);
  ASSERT_EQ(analysed.exit_code, 0) << analysed.err;
  ASSERT_EQ(run_stickslip(with({"--out", "bed", "--no-plots", "--quiet"}), w).exit_code, 0);
  const auto a = nlohmann::json::parse(stickslip::testing::slurp(w / "lammps" / "summary.json"));
  const auto b = nlohmann::json::parse(stickslip::testing::slurp(w / "bed" / "summary.json"));
  EXPECT_EQ(a.at("engine"), "lammps");
  // Every planned snapshot was read; LAMMPS dumps on multiples of sample_every counted from step 0,
  // the bed from its stage's start, so a stage may hold one snapshot more or fewer.
  EXPECT_LE(std::abs(a.at("samples").get<long>() - b.at("samples").get<long>()), 1);
  EXPECT_EQ(a.at("scene"), b.at("scene"));
  EXPECT_GT(a.at("binary_pair_contacts_recorded").get<long>(), 20);
  EXPECT_EQ(a.at("lammps_contacts_without_states"), 0);
  // Same dynamics, same initial state: K within its errors.
  const double dK = a.at("K").get<double>() - b.at("K").get<double>();
  EXPECT_LT(std::abs(dK), 4 * std::hypot(a.at("K_stderr").get<double>(), b.at("K_stderr").get<double>()));
  for (const char* f : {"profiles.csv", "contacts.csv", "beta_table.csv", "summary.json"})
    EXPECT_TRUE(fs::exists(w / "lammps" / f)) << f;
  // A second analysis into the same directory is refused (nothing partial, nothing replaced).
  EXPECT_EQ(run_stickslip({"analyze", "--lammps", ".", "--out", "lammps", "--no-plots"}, w).exit_code, 2);
}

// A failed analysis leaves neither --out nor --out.lock: a deck whose dumps LAMMPS never wrote, and
// (with lmp) a run whose states dump has an atom id twice or a line cut short. The same directory with
// the dump as LAMMPS wrote it is then analysed: the corruption was the cause.
TEST(LammpsLoop, AFailedAnalysisLeavesNoDirectoryAndNoLock) {
  const fs::path w = fresh_test_dir();
  const auto exported = run_stickslip(
      {"bed", "--scene", kScene, "--set",
       R"(stages=[{"name":"equilibrate","duration":0.5,"steps_per_tc":10,"sample":false},{"name":"sample","duration":0.5,"steps_per_tc":20,"sample":true}])",
       "--export-lammps", "in.bed", "--lammps-contact-window", "0.5"},
      w);
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  const std::vector<std::string> analyze{"analyze", "--lammps", ".", "--out", "out", "--no-plots"};
  auto expect_failed = [&](const std::string& what, const std::string& message) {
    const auto before = listing(w);
    const auto r = run_stickslip(analyze, w);
    EXPECT_NE(r.exit_code, 0) << what;
    EXPECT_TRUE(contains(r.err, message)) << what << ": " << r.err;
    EXPECT_FALSE(fs::exists(w / "out")) << what;
    EXPECT_FALSE(fs::exists(w / "out.lock")) << what;
    EXPECT_EQ(listing(w), before) << what;
  };
  expect_failed("no dumps", "in.bed.states.dump");
  const std::string lmp = find_lmp();
  if (lmp.empty()) GTEST_SKIP() << "lmp (LAMMPS) is not on PATH: the corrupted-dump cases need a LAMMPS run";
  ASSERT_EQ(Process::run_program({lmp, "-in", "in.bed", "-log", "lammps.log", "-screen", "none"}, w).exit_code, 0)
      << stickslip::testing::slurp(w / "lammps.log");
  const std::string good = stickslip::testing::slurp(w / "in.bed.states.dump");
  // The first snapshot's second atom line takes the first one's id; then the 50th atom line is cut short.
  const auto first_atom = good.find('\n', good.find("ITEM: ATOMS")) + 1, second_atom = good.find('\n', first_atom) + 1;
  const std::string first_id = good.substr(first_atom, good.find(' ', first_atom) - first_atom);
  std::string twice = good;
  twice.replace(second_atom, good.find(' ', second_atom) - second_atom, first_id);
  std::ofstream(w / "in.bed.states.dump", std::ios::binary) << twice;
  expect_failed("an atom id twice", "atom id " + first_id + " twice in one snapshot");
  std::string cut = good;
  std::size_t line = second_atom;
  for (int i = 0; i < 48; ++i) line = cut.find('\n', line) + 1;
  const std::size_t end = cut.find('\n', line), last_value = cut.find_last_of(' ', end);
  cut.erase(last_value, end - last_value);  // its last value dropped
  std::ofstream(w / "in.bed.states.dump", std::ios::binary) << cut;
  expect_failed("a line cut short", "atom line with 9 values");
  std::ofstream(w / "in.bed.states.dump", std::ios::binary) << good;
  const auto r = run_stickslip(analyze, w);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(w / "out" / "summary.json"));
}

// A deck whose dumps would pass the limit is refused by name before anything is written.
TEST(LammpsLoop, AContactWindowOverTheDumpLimitIsRefusedByName) {
  const fs::path w = fresh_test_dir();
  const auto r = run_stickslip({"bed", "--scene", kScene, "--export-lammps", "in.bed", "--lammps-contact-window", "1",
                                "--lammps-dump-limit", "0.0001"},
                               w);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "--lammps-contact-window")) << r.err;
  EXPECT_TRUE(contains(r.err, "--lammps-dump-limit")) << r.err;
  EXPECT_FALSE(fs::exists(w / "in.bed"));
  EXPECT_FALSE(fs::exists(w / "in.bed.data"));
}

}  // namespace
}  // namespace stickslip::bulk
