// `stickslip sweep` as a user runs it: the points' directories, sweep.csv against the points'
// summary.json, a point against a plain `stickslip bed`, an interrupted sweep continued with
// --restart, refused inputs, and (when mpirun is installed) two MPI ranks against one.
#include <gtest/gtest.h>

#include <fstream>
#include <unistd.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "cli_runner.hpp"

namespace stickslip::app {
namespace {

using nlohmann::json;
using stickslip::testing::fresh_test_dir;
using stickslip::testing::listing;
using stickslip::testing::Process;
using stickslip::testing::run_stickslip;
using stickslip::testing::slurp;
namespace fs = std::filesystem;

const std::string kScene = std::string(STICKSLIP_SOURCE_DIR) + "/tests/bulk/small_scene.json";
const std::vector<std::string> kTwoByTwo{"--vary", "law.mu=0.1,1", "--vary", "law.kappa=0.2857142857142857,0.75"};

std::vector<std::string> sweep_args(std::vector<std::string> extra, bool quiet = true) {
  std::vector<std::string> a{"sweep", "--scene", kScene, "--no-plots"};
  if (quiet) a.push_back("--quiet");
  a.insert(a.end(), kTwoByTwo.begin(), kTwoByTwo.end());
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> comments;
};

// sweep.csv: '#' lines, then a header and rows (no cell of the small scene's sweep is quoted but
// `engine`, `integrator` ... plain words).
Table read_table(const fs::path& file) {
  Table t;
  std::istringstream in(slurp(file));
  auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::string cell;
    bool quoted = false;
    for (char c : line) {
      if (c == '"')
        quoted = !quoted;
      else if (c == ',' && !quoted)
        cells.push_back(std::exchange(cell, ""));
      else
        cell += c;
    }
    cells.push_back(cell);
    return cells;
  };
  for (std::string line; std::getline(in, line);) {
    if (line.rfind('#', 0) == 0)
      t.comments.push_back(line);
    else if (t.header.empty())
      t.header = split(line);
    else
      t.rows.push_back(split(line));
  }
  return t;
}

// The columns whose values depend on the wall clock or on how the run was split across processes.
bool wall_dependent(const std::string& column) {
  return column == "wall_seconds" || column == "restarted" || column.find("per_second") != std::string::npos;
}

// The table with the wall-dependent columns removed.
std::vector<std::vector<std::string>> comparable(const Table& t) {
  std::vector<std::vector<std::string>> out;
  for (const auto& r : std::vector<std::vector<std::string>>{{t.header}}) out.push_back(r);
  for (const auto& r : t.rows) out.push_back(r);
  for (auto& r : out) {
    std::vector<std::string> kept;
    for (std::size_t c = 0; c < r.size() && c < t.header.size(); ++c)
      if (!wall_dependent(t.header[c])) kept.push_back(r[c]);
    r = kept;
  }
  return out;
}

json summary_of(const fs::path& dir) { return json::parse(slurp(dir / "summary.json")); }

TEST(SweepCli, ATwoByTwoSweepWritesFourPointsAndTheirSummariesAsRows) {
  const fs::path w = fresh_test_dir();
  const auto r = run_stickslip(sweep_args({"--out", "sw", "--jobs", "2"}), w);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json record = json::parse(slurp(w / "sw" / "sweep.json"));
  ASSERT_EQ(record.at("points").size(), 4u);
  EXPECT_EQ(record.at("points")[0].at("id"), "000_law.mu=0.1_law.kappa=0.2857");
  EXPECT_EQ(record.at("points")[3].at("id"), "003_law.mu=1_law.kappa=0.75");
  EXPECT_EQ(record.at("points")[3].at("dir"), "points/003_law.mu=1_law.kappa=0.75");  // relative
  EXPECT_EQ(record.at("base_scene").at("number_density"), 2.0);  // the scene file's, not the default
  EXPECT_TRUE(record.contains("code_version"));
  EXPECT_EQ(record.at("command").get<std::string>().find(STICKSLIP_SOURCE_DIR), std::string::npos);

  const Table t = read_table(w / "sw" / "sweep.csv");
  ASSERT_GE(t.comments.size(), 2u);
  EXPECT_EQ(t.comments[0].rfind("# code_version: ", 0), 0u);
  EXPECT_EQ(t.comments[1].rfind("# command: ", 0), 0u);
  ASSERT_GE(t.header.size(), 6u);
  EXPECT_EQ(t.header[0], "law.mu");
  EXPECT_EQ(t.header[1], "law.kappa");
  EXPECT_EQ(t.header[2], "K");
  EXPECT_EQ(t.header[3], "K_stderr");
  ASSERT_EQ(t.rows.size(), 4u);
  const std::vector<std::pair<std::string, std::string>> expected_values{
      {"0.1", "0.2857142857142857"}, {"0.1", "0.75"}, {"1", "0.2857142857142857"}, {"1", "0.75"}};
  for (std::size_t i = 0; i < 4; ++i) {
    const std::string id = record.at("points")[i].at("id");
    const fs::path point = w / "sw" / "points" / id;
    for (const char* f : {"summary.json", "profiles.csv", "beta_table.csv"})
      EXPECT_TRUE(fs::is_regular_file(point / f)) << point / f;
    for (const char* f : {"contacts.csv", "checkpoint.bin"})  // only with --keep
      EXPECT_FALSE(fs::exists(point / f)) << point / f;
    ASSERT_EQ(t.rows[i].size(), t.header.size());
    EXPECT_EQ(t.rows[i][0], expected_values[i].first);
    EXPECT_EQ(t.rows[i][1], expected_values[i].second);
    const json s = summary_of(point);
    EXPECT_EQ(s.at("scene").at("law").at("mu"), std::stod(expected_values[i].first));
    // Every scalar of summary.json is a column, with the value of the point's summary.json.
    std::set<std::string> columns(t.header.begin() + 2, t.header.end());
    for (const auto& [k, v] : s.items()) {
      if (v.is_structured() || k == "command" || k == "code_version") continue;
      ASSERT_TRUE(columns.count(k)) << "column " << k << " missing";
      const std::size_t c = std::find(t.header.begin(), t.header.end(), k) - t.header.begin();
      const std::string& cell = t.rows[i][c];
      if (v.is_null())
        EXPECT_EQ(cell, "") << k;
      else if (v.is_string())
        EXPECT_EQ(cell, v.get<std::string>()) << k;
      else
        EXPECT_EQ(json::parse(cell), v) << k << " of point " << id;
    }
  }
}

// A sweep's point is the `stickslip bed` run of the base scene with the point's overrides.
TEST(SweepCli, APointsSummaryEqualsAPlainBedRunWithTheSameOverrides) {
  const fs::path w = fresh_test_dir();
  ASSERT_EQ(run_stickslip(sweep_args({"--out", "sw", "--jobs", "1", "--set", "seed=3"}), w).exit_code, 0);
  const auto bed = run_stickslip({"bed", "--scene", kScene, "--set", "seed=3", "--set", "law.mu=1", "--set",
                                  "law.kappa=0.75", "--out", "plain", "--quiet", "--no-plots"},
                                 w);
  ASSERT_EQ(bed.exit_code, 0) << bed.err;
  const json point = summary_of(w / "sw" / "points" / "003_law.mu=1_law.kappa=0.75"), plain = summary_of(w / "plain");
  EXPECT_EQ(point.at("scene"), plain.at("scene"));
  int compared = 0;
  for (const auto& [k, v] : plain.items()) {
    if (wall_dependent(k) || k == "command") continue;
    EXPECT_EQ(point.at(k), v) << k;
    ++compared;
  }
  EXPECT_GT(compared, 30);
  EXPECT_TRUE(point.at("K").is_number());
}

// Points run side by side (--jobs 2, one Bed per thread, the event engine's collision maps built
// concurrently) give the table of points run one after the other.
TEST(SweepCli, PointsRunInParallelThreadsGiveTheSerialTable) {
  const fs::path w = fresh_test_dir();
  const std::vector<std::string> event{"--set", "engine=event"};
  auto args = [&](const std::string& out, const std::string& jobs) {
    auto a = sweep_args({"--out", out, "--jobs", jobs});
    a.insert(a.end(), event.begin(), event.end());
    return a;
  };
  const auto serial = run_stickslip(args("serial", "1"), w);
  ASSERT_EQ(serial.exit_code, 0) << serial.err;
  const auto parallel = run_stickslip(args("parallel", "2"), w);
  ASSERT_EQ(parallel.exit_code, 0) << parallel.err;
  const Table t = read_table(w / "parallel" / "sweep.csv");
  ASSERT_EQ(t.rows.size(), 4u);
  const std::size_t engine = std::find(t.header.begin(), t.header.end(), "engine") - t.header.begin();
  ASSERT_LT(engine, t.header.size());
  EXPECT_EQ(t.rows[0][engine], "event");
  EXPECT_EQ(comparable(t), comparable(read_table(w / "serial" / "sweep.csv")));
}

// Killed (SIGKILL) after its first point finished and while the second was running, then
// continued with --restart: the first is kept, the second resumed from its checkpoint, and
// sweep.csv equals an uninterrupted sweep's (up to the wall-clock columns).
TEST(SweepCli, AnInterruptedSweepContinuedWithRestartGivesTheUninterruptedTable) {
  const fs::path w = fresh_test_dir();
  const std::vector<std::string> longer{"--set", "stages.1.duration=4", "--jobs", "1"};
  auto args = [&](const std::string& out) {
    auto a = sweep_args({"--out", out});
    a.insert(a.end(), longer.begin(), longer.end());
    return a;
  };
  ASSERT_EQ(run_stickslip(args("whole"), w).exit_code, 0);
  const fs::path points = w / "cut" / "points";
  const fs::path first = points / "000_law.mu=0.1_law.kappa=0.2857", second = points / "001_law.mu=0.1_law.kappa=0.75";
  bool killed_mid_point = false;
  for (int attempt = 0; attempt < 5 && !killed_mid_point; ++attempt) {
    fs::remove_all(w / "cut");
    Process p(args("cut"), w);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < deadline) {
      if (fs::exists(first / "summary.json") && fs::exists(second / "checkpoint.bin") &&
          !fs::exists(second / "summary.json")) {
        p.kill();
        killed_mid_point = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    p.wait();
  }
  ASSERT_TRUE(killed_mid_point) << "never caught the sweep between two checkpoints of its second point";
  EXPECT_FALSE(fs::exists(w / "cut" / "sweep.csv"));
  EXPECT_FALSE(fs::exists(second / "summary.json"));
  const auto restarted = run_stickslip({"sweep", "--restart", "cut", "--jobs", "1", "--no-plots"}, w);
  ASSERT_EQ(restarted.exit_code, 0) << restarted.err;
  EXPECT_NE(restarted.err.find("000_law.mu=0.1_law.kappa=0.2857 (kept"), std::string::npos) << restarted.err;
  EXPECT_NE(restarted.err.find("001_law.mu=0.1_law.kappa=0.75 (resumed"), std::string::npos) << restarted.err;
  EXPECT_EQ(summary_of(second).at("restarted"), true);
  const Table whole = read_table(w / "whole" / "sweep.csv"), cut = read_table(w / "cut" / "sweep.csv");
  EXPECT_EQ(cut.rows.size(), 4u);
  EXPECT_EQ(comparable(cut), comparable(whole));
  // A finished sweep continued again keeps every point.
  const auto again = run_stickslip({"sweep", "--restart", "cut", "--jobs", "1", "--no-plots"}, w);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(comparable(read_table(w / "cut" / "sweep.csv")), comparable(whole));
}

// --keep contacts,checkpoint keeps both in every finished point (recorded in sweep.json, so that a
// --restart keeps the same); the summaries are those of a sweep that keeps neither.
TEST(SweepCli, KeepKeepsContactsAndCheckpointsOfFinishedPoints) {
  const fs::path w = fresh_test_dir();
  ASSERT_EQ(run_stickslip(sweep_args({"--out", "lean", "--jobs", "2"}), w).exit_code, 0);
  const auto kept = run_stickslip(sweep_args({"--out", "kept", "--jobs", "2", "--keep", "contacts,checkpoint"}), w);
  ASSERT_EQ(kept.exit_code, 0) << kept.err;
  EXPECT_EQ(json::parse(slurp(w / "kept" / "sweep.json")).at("keep"), "contacts,checkpoint");
  EXPECT_EQ(json::parse(slurp(w / "lean" / "sweep.json")).at("keep"), "none");
  const json record = json::parse(slurp(w / "kept" / "sweep.json"));  // (a range-for over a temporary's member dangles)
  for (const auto& p : record.at("points")) {
    const fs::path point = w / "kept" / p.at("dir").get<std::string>();
    EXPECT_TRUE(fs::is_regular_file(point / "contacts.csv")) << point;
    EXPECT_TRUE(fs::is_regular_file(point / "checkpoint.bin")) << point;
  }
  EXPECT_EQ(comparable(read_table(w / "kept" / "sweep.csv")), comparable(read_table(w / "lean" / "sweep.csv")));
  const auto refused = run_stickslip({"sweep", "--restart", "kept", "--keep", "none", "--no-plots"}, w);
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_NE(refused.err.find("--keep"), std::string::npos) << refused.err;
  // A restart keeps what sweep.json says: a point run again in "kept" keeps both, in "lean" neither;
  // a sweep.json without "keep" (made before --keep, when every point kept both) keeps both.
  auto rerun_first_point = [&](const std::string& sweep) {
    const json first = json::parse(slurp(w / sweep / "sweep.json")).at("points")[0];
    const fs::path point = w / sweep / first.at("dir").get<std::string>();
    fs::remove_all(point);
    const auto r = run_stickslip({"sweep", "--restart", sweep, "--no-plots", "--quiet"}, w);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::is_regular_file(point / "summary.json")) << point;
    return std::pair{fs::exists(point / "contacts.csv"), fs::exists(point / "checkpoint.bin")};
  };
  EXPECT_EQ(rerun_first_point("kept"), std::pair(true, true));
  EXPECT_EQ(rerun_first_point("lean"), std::pair(false, false));
  json old_record = json::parse(slurp(w / "lean" / "sweep.json"));
  old_record.erase("keep");
  std::ofstream(w / "lean" / "sweep.json") << old_record.dump(2) << "\n";
  EXPECT_EQ(rerun_first_point("lean"), std::pair(true, true));
}

// The points of one law share one collision map: 14 event-engine points that vary the seed and the
// wall's amplitude (not the law) build it once, on two threads; a second law builds a second.
TEST(SweepCli, PointsOfOneLawShareOneCollisionMapBuild) {
  const fs::path w = fresh_test_dir();
  const std::vector<std::string> base{
      "sweep", "--scene",      kScene,  "--no-plots",           "--quiet", "--jobs", "2",
      "--set", "engine=event", "--set", "stages.1.duration=0.2"};
  auto args = [&](const std::string& out, const std::vector<std::string>& vary) {
    auto a = base;
    a.insert(a.end(), {"--out", out});
    a.insert(a.end(), vary.begin(), vary.end());
    return a;
  };
  const auto one = run_stickslip(args("one", {"--vary", "seed=1,2,3,4,5,6,7", "--vary", "amplitude=0.4,0.5"}), w);
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(read_table(w / "one" / "sweep.csv").rows.size(), 14u);
  EXPECT_NE(one.err.find("(14 points) in"), std::string::npos) << one.err;
  EXPECT_NE(one.err.find("; 1 collision map built"), std::string::npos) << one.err;
  const auto two = run_stickslip(args("two", {"--vary", "seed=1,2", "--vary", "law.mu=0.5,1"}), w);
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_NE(two.err.find("; 2 collision maps built"), std::string::npos) << two.err;
}

TEST(SweepCli, BadInputsAreRefusedByNameWithNothingWritten) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"--vary", "law.bogus=1,2"}, "law.bogus"},
      {{"--vary", "law.mu=0.1,-1"}, "law.mu"},  // refused by the scene validation, point by point
      {{"--vary", "law.mu="}, "law.mu"},
      {{"--vary", "law.mu=0.1,,1"}, "law.mu"},
      {{"--vary", "law.mu=0.1", "--vary", "law.mu=1"}, "law.mu"},
      {{"--vary", "law.mu=0.1,1", "--set", "law.mu=2"}, "law.mu"},
      {{"--vary", "law.mu=0.1,1", "--jobs", "0"}, "--jobs"},
      {{"--vary", "law.mu=0.1,1", "--keep", "contact"}, "--keep"},
      {{"--set", "law.mu=2"}, "--vary"},
      {{"--vary", "law.mu=0.1", "--restart", "x"}, "--restart"},
  };
  for (const auto& [extra, name] : cases) {
    const fs::path w = fresh_test_dir();
    std::vector<std::string> a{"sweep", "--scene", kScene, "--out", "sw", "--quiet", "--no-plots"};
    a.insert(a.end(), extra.begin(), extra.end());
    const auto r = run_stickslip(a, w);
    EXPECT_EQ(r.exit_code, 2) << extra[1] << ": " << r.err;
    EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
    EXPECT_TRUE(listing(w).empty()) << extra[1] << " wrote " << listing(w).front();
  }
}

TEST(SweepCli, AnExistingDirectoryIsRefusedUnlessForcedAndASecondConcurrentSweepIsRefused) {
  const fs::path w = fresh_test_dir();
  ASSERT_EQ(run_stickslip(sweep_args({"--out", "sw", "--jobs", "1"}), w).exit_code, 0);
  const std::string table = slurp(w / "sw" / "sweep.csv");
  const auto refused = run_stickslip(sweep_args({"--out", "sw"}), w);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("--force"), std::string::npos) << refused.err;
  EXPECT_EQ(slurp(w / "sw" / "sweep.csv"), table);
  // While one sweep writes DIR, a second (even --force) is refused by the lock.
  Process running(sweep_args({"--out", "busy", "--jobs", "1", "--set", "stages.1.duration=8"}), w, "running");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!fs::exists(w / "busy" / "sweep.json") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  const auto second = run_stickslip(sweep_args({"--out", "busy", "--force"}), w);
  EXPECT_EQ(second.exit_code, 2);
  EXPECT_NE(second.err.find("locked"), std::string::npos) << second.err;
  running.kill();
}

#ifdef STICKSLIP_MPIRUN
// Two MPI ranks (points i % 2 each, rows gathered on rank 0) give the one-process table.
TEST(SweepMpi, TwoRanksGiveTheTableOfOneProcess) {
  const fs::path w = fresh_test_dir();
  ASSERT_EQ(run_stickslip(sweep_args({"--out", "one", "--jobs", "1"}), w).exit_code, 0);
#ifdef __SANITIZE_ADDRESS__
  // OpenMPI leaves allocations of its dlclose'd components at MPI_Finalize (stacks of unknown
  // modules, not suppressible by name); the sweep's own code is leak-checked by the tests above.
  ::setenv("ASAN_OPTIONS", "detect_leaks=0", 1);
#endif
  const auto r = Process(sweep_args({"--out", "two", "--jobs", "1"}, /*quiet=*/false), w, "mpirun",
                         {STICKSLIP_MPIRUN, "--allow-run-as-root", "--oversubscribe", "-np", "2"})
                     .wait();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("[rank 1/2]"), std::string::npos) << r.err;  // two ranks did run
  EXPECT_EQ(comparable(read_table(w / "two" / "sweep.csv")), comparable(read_table(w / "one" / "sweep.csv")));
}
#endif

}  // namespace
}  // namespace stickslip::app
