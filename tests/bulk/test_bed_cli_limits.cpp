// `stickslip bed` at the edges of the scene: a value the engines cannot handle correctly is refused
// by name before anything runs (exit 2, nothing written, no lock left); a value they can handle
// runs to the end with the numbers it should give.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_runner.hpp"

namespace stickslip::bulk {
namespace {

using stickslip::testing::fresh_test_dir;
using stickslip::testing::listing;
using stickslip::testing::run_stickslip;
namespace fs = std::filesystem;

const std::string kScene = std::string(STICKSLIP_SOURCE_DIR) + "/tests/bulk/small_scene.json";

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

struct Refusal {
  std::vector<std::string> settings;  // --set key=value, each
  std::string parameter;              // the name the message must carry
};

// Each refused in a fresh directory: exit 2, "parameter NAME" in the message, the directory empty.
void expect_refused(const std::vector<Refusal>& cases) {
  const fs::path w = fresh_test_dir();
  for (const auto& c : cases) {
    std::vector<std::string> args{"bed", "--scene", kScene, "--out", "run", "--quiet", "--no-plots"};
    for (const auto& s : c.settings) args.insert(args.end(), {"--set", s});
    const auto r = run_stickslip(args, w);
    EXPECT_EQ(r.exit_code, 2) << c.settings.back() << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "parameter " + c.parameter)) << c.settings.back() << ": " << r.err;
    EXPECT_TRUE(listing(w).empty()) << c.settings.back();
  }
}

nlohmann::json summary_of(const fs::path& dir) {
  return nlohmann::json::parse(stickslip::testing::slurp(dir / "summary.json"));
}

// Event engine: e_n = 1e-6 hung (a particle on the accelerating wall chattering at e_n times its
// impact speed, kept by the TC model); a sample_interval of 1e-12 made 1e12 intervals per unit time.
TEST(BedCliLimits, EventEngineValuesThatWouldHangAreRefused) {
  expect_refused({{{"engine=\"event\"", "law.e_n=1e-6"}, "law.e_n"},
                  {{"engine=\"event\"", "sample_interval=1e-12"}, "sample_interval"},
                  {{"engine=\"event\"", "sample_interval=1e-20"}, "sample_interval"}});
}

// Soft engine, e_n = 1e-6 at 30 steps per t_c: velocity Verlet's normal mode is over-damped (omega_0 dt >=
// 2(1 - zeta), collision/solver/integrators.hpp), so a contact would never end; the beta table failed with "verlet
// impact did not end within 50 contact times" (exit 1). Refused by name, the bound in the message.
TEST(BedCliLimits, AStepAtWhichAContactCannotEndIsRefused) {
  expect_refused({{{"law.e_n=1e-6", "stages.0.steps_per_tc=30"}, "stages.0.steps_per_tc = 30 is out of range"}});
  const fs::path w = fresh_test_dir();
  const auto r = run_stickslip({"bed", "--scene", kScene, "--set", "law.e_n=1e-6", "--set", "stages.0.steps_per_tc=30",
                                "--out", "run", "--quiet", "--no-plots"},
                               w);
  EXPECT_TRUE(contains(r.err, "2(1 - zeta)")) << r.err;
}

// Soft engine: k_n = 1e300 made llround(duration/dt) overflow (a negative simulated time), k_n = 1e-9
// a dt longer than the stage (no step, simulated time 0, exit 0).
TEST(BedCliLimits, ASoftStageOfNoStepOrOfAnOverflowingStepCountIsRefused) {
  expect_refused({{{"law.k_n=1e300"}, "law.k_n"}, {{"law.k_n=1e-9"}, "law.k_n"}});
}

// The outputs are in units of U_0 = 2πAf: a tiny non-zero drive overflowed (v/U_0)² (T_z = 0,
// K = 0.666 at A = 1e-160) or gave K = 1e193.
TEST(BedCliLimits, ADriveTooSmallForTheOutputsUnitIsRefused) {
  expect_refused({{{"amplitude=1e-160"}, "amplitude"},
                  {{"amplitude=1e-100"}, "amplitude"},
                  {{"engine=\"event\"", "frequency=1e-300"}, "frequency"}});
}

// initial_energy_ratio = 1e-9 put KE_T/1e-9 into spin: the run blew up at its first check.
TEST(BedCliLimits, AnInitialEnergyAboveTheBlowUpBoundIsRefused) {
  expect_refused({{{"initial_energy_ratio=1e-9"}, "initial_energy_ratio"}, {{"initial_speed=100"}, "initial_speed"}});
}

// The event engine has no time step: the soft engine's stability limit on the stages' steps_per_tc
// does not bind it (kappa = 1000 was refused for "stages.0.steps_per_tc = 10 ... > 92.94"); with
// event_map = verlet the map's own integrator does, on event_map_steps_per_tc.
TEST(BedCliLimits, TheStabilityLimitBindsOnlyTheIntegratorsThatStep) {
  const fs::path w = fresh_test_dir();
  const auto r =
      run_stickslip({"bed", "--scene", kScene, "--set", "engine=\"event\"", "--set", "law.kappa=1000", "--set",
                     "stages.0.steps_per_tc=5", "--time", "0.2", "--out", "run", "--quiet", "--no-plots"},
                    w);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(summary_of(w / "run").at("engine"), "event");
  expect_refused({{{"law.kappa=1000", "stages.0.steps_per_tc=5"}, "stages.0.steps_per_tc"},
                  {{"engine=\"event\"", "event_map=\"verlet\"", "law.kappa=1000", "event_map_steps_per_tc=6"},
                   "event_map_steps_per_tc"}});
}

// `stickslip ARGS...` in w, killed after `seconds` (exit 124 then).
stickslip::testing::CliResult run_within(const std::vector<std::string>& args, const fs::path& w, int seconds) {
  return stickslip::testing::Process(args, w, "bounded", {"/usr/bin/timeout", std::to_string(seconds)}).wait();
}

// Event engine at a tiny g: the search for the return of a particle rising off the wall went to its
// fall time ~2v/g (1e20 at g = 1e-20), cutting the wall's motion into ~1e21 pieces (no progress in
// 40 s). Over the run, g = 1e-20 moves a particle by ~1e-20: K as at g = 0.
TEST(BedCliLimits, TheEventEngineAtATinyGravityFinishesAsAtZeroGravity) {
  const fs::path w = fresh_test_dir();
  double K[2] = {0, 0};
  int k = 0;
  for (const std::string g : {"0", "1e-20"}) {
    const auto r = run_within({"bed", "--scene", kScene, "--set", "engine=\"event\"", "--set", "gravity=" + g, "--time",
                               "1", "--out", "g" + g, "--quiet", "--no-plots"},
                              w, 20);
    ASSERT_EQ(r.exit_code, 0) << g << ": " << r.err;
    K[k++] = summary_of(w / ("g" + g)).at("K").get<double>();
  }
  EXPECT_NEAR(K[1], K[0], 1e-9 * K[0]);
}

nlohmann::json run_summary(const std::vector<std::string>& settings, const std::string& time) {
  const fs::path w = fresh_test_dir();
  std::vector<std::string> args{"bed", "--scene", kScene, "--time", time, "--out", "run", "--quiet", "--no-plots"};
  for (const auto& s : settings) args.insert(args.end(), {"--set", s});
  const auto r = run_stickslip(args, w);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.exit_code == 0 ? summary_of(w / "run") : nlohmann::json::object();
}

bool has_note(const nlohmann::json& summary, const std::string& part) {
  for (const auto& n : summary.at("notes"))
    if (contains(n.get<std::string>(), part)) return true;
  return false;
}

// One particle (N = Nd² L² = 0.0625 · 16): its spin changes only at collisions, so the spin variance in
// a bin is 0 and KE_R was its round-off (K = 2.4e13 soft, 5.65e14 event). Both engines: K null, a note.
TEST(BedCliLimits, ARatioOverAZeroVarianceIsNullWithANote) {
  for (const std::string engine : {"soft", "event"}) {
    const auto j = run_summary({"engine=\"" + engine + "\"", "number_density=0.0625", "base_length=4"}, "1");
    ASSERT_EQ(j.at("N"), 1) << engine;
    EXPECT_EQ(j.at("KE_R"), 0.0) << engine;
    EXPECT_TRUE(j.at("K").is_null()) << engine << ": K = " << j.at("K");
    EXPECT_TRUE(j.at("K_stderr").is_null()) << engine;
    EXPECT_TRUE(has_note(j, "K is null")) << engine;
  }
}

// One sample (the sampling stage 0.02 long, sample_interval 0.02): no error is defined, every
// *_stderr is null (was 0.0, and T_o_fit_stderr 0.0 beside T_o_fit null); mu = 0: K null, K_stderr null.
TEST(BedCliLimits, UndefinedStandardErrorsAreNullNotZero) {
  const auto one = run_summary({}, "0.04");
  ASSERT_EQ(one.at("samples"), 1);
  for (const char* key : {"K_stderr", "KE_T_stderr", "KE_R_stderr", "K_number_weighted_stderr", "T_o_fit_stderr"})
    EXPECT_TRUE(one.at(key).is_null()) << key << " = " << one.at(key);
  EXPECT_TRUE(has_note(one, "fewer than two sampling blocks"));
  const auto frictionless = run_summary({"law.mu=0"}, "1.2");
  EXPECT_TRUE(frictionless.at("K").is_null());
  EXPECT_TRUE(frictionless.at("K_stderr").is_null()) << frictionless.at("K_stderr");
  EXPECT_TRUE(frictionless.at("KE_T_stderr").is_number());  // defined: several blocks
}

// law.mu = 1e-400 parsed to 0 and ran as mu = 0 while sweep.csv showed 1e-400: refused, by --set and --vary.
TEST(BedCliLimits, ANumberThatUnderflowsADoubleIsRefused) {
  expect_refused({{{"law.mu=1e-400"}, "law.mu"}, {{"law.mu=-1e-310"}, "law.mu"}});
  const fs::path w = fresh_test_dir();
  const auto r = run_stickslip({"sweep", "--scene", kScene, "--vary", "law.mu=1e-400,1", "--out", "sw", "--quiet"}, w);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "law.mu")) << r.err;
  EXPECT_TRUE(listing(w).empty());
}

// A scene file's 1e-400 parsed to 0 (law.mu = 1e-400 ran as mu = 0) and its 1e400 was refused as
// "scene = FILE ... number overflow": both are refused by the key's dotted name, as --set refuses them,
// and so are --time and the other floating-point options of the command line.
TEST(BedCliLimits, ANumberOfASceneFileOrOptionThatUnderflowsOrOverflowsIsRefusedByItsKey) {
  const fs::path w = fresh_test_dir();
  const std::vector<std::pair<std::string, std::string>> files{
      {R"({"law": {"mu": 1e-400}})", "parameter law.mu = 1e-400 is not accepted; required: 0 or a number of magnitude"},
      {R"({"top_wall_height": 1e400})",
       "parameter top_wall_height = 1e400 is not accepted; required: a number of "
       "magnitude <= 1.7976931348623157e+308 (it overflows a double)"},
      {R"({"stages": [{"name": "a", "duration": 1, "steps_per_tc": 20, "sample": false},
                      {"name": "b", "duration": 2.5e-324, "steps_per_tc": 20, "sample": true}]})",
       "parameter stages.1.duration = 2.5e-324"}};
  for (const auto& [text, message] : files) {
    std::ofstream(w / "scene.json") << text;
    const auto r = run_stickslip({"bed", "--scene", "scene.json", "--out", "run", "--quiet", "--no-plots"}, w);
    EXPECT_EQ(r.exit_code, 2) << text << ": " << r.err;
    EXPECT_TRUE(contains(r.err, message)) << text << ": " << r.err;
    EXPECT_FALSE(fs::exists(w / "run")) << text;
    EXPECT_FALSE(fs::exists(w / "run.lock")) << text;
  }
  const auto r = run_stickslip({"bed", "--scene", kScene, "--time", "1e-400", "--out", "run", "--quiet"}, w);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "parameter --time = 1e-400")) << r.err;
  EXPECT_EQ(listing(w), std::vector<std::string>{"scene.json"});
}

// The memory check counted neither the profile bins (top_wall_height = 1e9: std::bad_alloc; 1e12:
// "cannot create std::vector larger than max_size()") nor a huge record count without overflow
// (4611686018427387904 ran; 1e9 was refused as number_density): the key of the largest part is named.
TEST(BedCliLimits, TheMemoryCheckNamesTheKeyThatNeedsTheMemory) {
  expect_refused({{{"top_wall_height=1e9"}, "top_wall_height"},
                  {{"top_wall_height=1e12"}, "top_wall_height"},
                  {{"max_contact_records=1000000000000"}, "max_contact_records"},
                  {{"max_contact_records=4611686018427387904"}, "max_contact_records"},
                  {{"max_contact_records=9223372036854775807"}, "max_contact_records"}});
}

// sample_interval below the soft engine's dt: a sample every step, and the sampled time is the stage's
// (was samples × sample_interval: 0.0045 for a 0.01-long stage).
TEST(BedCliLimits, TheSampledTimeIsTheTimeTheSamplesCover) {
  const auto j = run_summary({"sample_interval=1e-5"}, "2");
  const double dt = j.at("dt").at(1).at("dt").get<double>(), duration = j.at("dt").at(1).at("duration").get<double>();
  EXPECT_NEAR(j.at("samples").get<double>(), duration / dt, 1.0);
  EXPECT_NEAR(j.at("sampled_time").get<double>(), duration, dt);
  EXPECT_DOUBLE_EQ(j.at("sample_interval_taken").get<double>(), dt);
}

// A run that blows up before its first checkpoint left an empty run.lock beside no run/.
TEST(BedCliLimits, AFailedRunLeavesNoLockBehind) {
  const fs::path w = fresh_test_dir();
  const auto r = run_stickslip({"bed", "--set", "law.k_n=100", "--set", "number_density=1", "--time", "2", "--out",
                                "run", "--quiet", "--no-plots"},
                               w);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "blew up")) << r.err;
  EXPECT_TRUE(listing(w).empty()) << listing(w).front();
}

// --out FILE/sub of sweep and precision ended in a raw "filesystem error: cannot create directories";
// --export-lammps run/in.bed without run/ failed after the run was built. Refused by name (a file
// on the way), or the folder made.
TEST(BedCliLimits, OutputPathsThroughAFileAreRefusedAndAMissingDeckFolderIsMade) {
  const fs::path w = fresh_test_dir();
  std::ofstream(w / "FILE") << "x";
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"sweep", "--scene", kScene, "--vary", "law.mu=0.1,0.2", "--out", "FILE/sw", "--quiet"},
        std::vector<std::string>{"precision", "--out", "FILE/sub", "--no-plots"},
        std::vector<std::string>{"bed", "--scene", kScene, "--export-lammps", "FILE/in.bed"}}) {
    const auto r = run_stickslip(args, w);
    EXPECT_EQ(r.exit_code, 2) << args[0] << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "parameter --")) << args[0] << ": " << r.err;
    EXPECT_FALSE(contains(r.err, "filesystem error")) << r.err;
    EXPECT_EQ(listing(w), std::vector<std::string>{"FILE"}) << args[0];
  }
  const auto r = run_stickslip({"bed", "--scene", kScene, "--export-lammps", "run/in.bed"}, w);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(w / "run" / "in.bed"));
  EXPECT_TRUE(fs::is_regular_file(w / "run" / "in.bed.data"));
}

// A sweep's points are validated before anything runs: a missing event_table failed point by point
// at run time; duplicate values (1,1 or 1,1.0) ran the same point twice.
TEST(BedCliLimits, ASweepRefusesABadTableAndDuplicateValuesBeforeRunning) {
  const fs::path w = fresh_test_dir();
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"--set", "engine=\"event\"", "--vary", "event_table=a/b,c"}, "event_table"},
      {{"--vary", "law.mu=1,1"}, "--vary law.mu"},
      {{"--vary", "law.mu=1,0.5,1.0"}, "--vary law.mu"}};
  for (const auto& [extra, name] : cases) {
    std::vector<std::string> args{"sweep", "--scene", kScene, "--out", "sw", "--quiet", "--no-plots"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run_stickslip(args, w);
    EXPECT_EQ(r.exit_code, 2) << extra.back() << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "parameter " + name)) << r.err;
    EXPECT_TRUE(listing(w).empty()) << extra.back();
  }
}

// A newline in --out split the `# command:` line of every CSV (a header line without '#'), and the
// plot script's traceback followed: the command is written $'...' on one line.
TEST(BedCliLimits, ANewlineInAnArgumentStaysInsideTheCommandHeader) {
  const fs::path w = fresh_test_dir();
  const std::string out = "run\nx";
  const auto r = run_stickslip({"bed", "--scene", kScene, "--time", "0.2", "--out", out, "--quiet"}, w);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(contains(r.err, "Traceback")) << r.err;
  for (const char* csv : {"profiles.csv", "contacts.csv", "beta_table.csv"}) {
    std::istringstream in(stickslip::testing::slurp(w / out / csv));
    std::string line;
    bool command = false;
    while (std::getline(in, line) && line.rfind('#', 0) == 0) command = command || contains(line, "$'run\\nx'");
    EXPECT_TRUE(command) << csv;
    EXPECT_EQ(line.find('#'), std::string::npos) << csv;  // the column line
    EXPECT_TRUE(contains(line, ",") && !contains(line, "x'")) << csv << ": " << line;
  }
}

// Switching to the soft engine at a restart: its stability limit binds the stages still to run (not
// the finished event stage), before anything changes.
TEST(BedCliLimits, ASwitchToTheSoftEngineIsValidatedForTheStagesToCome) {
  const fs::path w = fresh_test_dir();
  ASSERT_EQ(run_stickslip({"bed", "--scene", kScene, "--set", "engine=\"event\"", "--set", "law.kappa=1000", "--set",
                           "stages.0.steps_per_tc=5", "--out", "run", "--stop-at", "1", "--quiet", "--no-plots"},
                          w)
                .exit_code,
            0);
  const std::string checkpoint = stickslip::testing::slurp(w / "run" / "checkpoint.bin");
  const auto r = run_stickslip({"bed", "--restart", "run", "--set", "engine=soft", "--quiet", "--no-plots"}, w);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "parameter stages.1.steps_per_tc")) << r.err;
  EXPECT_EQ(stickslip::testing::slurp(w / "run" / "checkpoint.bin"), checkpoint);
}

}  // namespace
}  // namespace stickslip::bulk
