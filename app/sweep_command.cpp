// `stickslip sweep`: the cartesian product of `--vary` lists over a base scene, each point a
// `stickslip bed` run in DIR/points/<id>/, one row per point in DIR/sweep.csv (README "Sweeps").
#include <omp.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "app/bed_run.hpp"
#include "app/commands.hpp"
#include "app/sweep_ranks.hpp"
#include "collision/tables/collision_map.hpp"
#include "common/atomic_file.hpp"
#include "common/number_text.hpp"
#include "common/plot.hpp"

namespace stickslip::app {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Without a checkpoint_interval in the scene, a point still checkpoints this often (wall time), so
// that an interrupted sweep loses at most about this much of each running point.
constexpr double kSweepCheckpointWallSeconds = 60.0;

struct VaryList {
  std::string key;
  std::vector<std::string> values;  // as written
};

struct Point {
  std::string id;                     // the directory name under points/
  std::vector<std::string> settings;  // key=value, one per varied key
  bulk::Scene scene;
};

// "law.mu=0.01,0.03" → key and values; refused by name when malformed.
VaryList parse_vary(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ParameterError("--vary", text, "key=v1,v2,... with key a dotted scene path, e.g. law.mu=0.01,0.1");
  VaryList v{text.substr(0, eq), {}};
  std::stringstream list(text.substr(eq + 1));
  for (std::string item; std::getline(list, item, ',');) {
    if (item.empty())
      throw ParameterError("--vary " + v.key, text.substr(eq + 1), "a list of values without empty entries");
    v.values.push_back(item);
  }
  if (v.values.empty() || text.back() == ',')
    throw ParameterError("--vary " + v.key, text.substr(eq + 1), "a non-empty list of values, e.g. 0.01,0.1");
  // Two entries of one value (1,1 or 1,1.0) would run the same point twice: refused, like table's angles.
  auto parsed = [](const std::string& item) {
    try {
      return json::parse(item);
    } catch (const json::exception&) {
      return json(item);
    }
  };
  for (std::size_t a = 0; a < v.values.size(); ++a)
    for (std::size_t b = a + 1; b < v.values.size(); ++b)
      if (parsed(v.values[a]) == parsed(v.values[b]))
        throw ParameterError("--vary " + v.key, text.substr(eq + 1),
                             "distinct values (" + v.values[a] + " and " + v.values[b] + " are the same value)");
  return v;
}

std::string setting_key(const std::string& assignment) { return assignment.substr(0, assignment.find('=')); }

// A value short enough for a directory name: numbers to 4 significant digits, other text with
// every character that is not a letter, digit, '.', '-' or '+' replaced by '-'.
std::string short_value(const std::string& value) {
  if (const auto x = whole_number(value); x && std::isfinite(*x)) return fmt::format("{:.4g}", *x);
  std::string s = value.substr(0, 24);
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-' && c != '+') c = '-';
  return s;
}

// The points of the cartesian product, the first --vary varying slowest; every point's scene is
// built and validated here, before anything runs (a refused value names the point's settings).
std::vector<Point> make_points(const json& base_scene, const std::vector<VaryList>& vary) {
  std::size_t count = 1;
  for (const auto& v : vary) count *= v.values.size();
  std::vector<Point> points;
  for (std::size_t n = 0; n < count; ++n) {
    Point p;
    char index[32];
    std::snprintf(index, sizeof index, "%03zu", n);
    p.id = index;
    std::size_t rest = n, stride = count;
    json j = base_scene;
    for (const auto& v : vary) {
      stride /= v.values.size();
      const std::string& value = v.values[rest / stride];
      rest %= stride;
      p.settings.push_back(v.key + "=" + value);
      p.id += "_" + v.key + "=" + short_value(value);
      try {
        bulk::apply_setting(j, p.settings.back());
      } catch (const ParameterError& e) {
        throw e.renamed("--vary " + e.name());
      }
    }
    try {
      p.scene = checked_scene(j);
    } catch (const ParameterError& e) {
      std::string where;
      for (const auto& s : p.settings) where += (where.empty() ? "" : ", ") + s;
      throw e.renamed(e.name() + " (sweep point " + where + ")");
    }
    points.push_back(std::move(p));
  }
  return points;
}

// The top-level scalars (number, string, bool, null) of a summary.json, in its order; the
// provenance (command, code_version) is in sweep.csv's header instead.
json summary_scalars(const json& summary) {
  json s = json::object();
  for (const auto& [k, v] : summary.items())
    if (!v.is_structured() && k != "command" && k != "code_version") s[k] = v;
  return s;
}

// The main observables first, then every other key in summary.json's (alphabetical) order, so
// that keys added to summary.json later appear by themselves.
std::vector<std::string> summary_columns(const std::vector<json>& rows) {
  static const std::vector<std::string> first{"K",
                                              "K_stderr",
                                              "K_number_weighted",
                                              "K_number_weighted_stderr",
                                              "gross_sliding_fraction",
                                              "stick_slip_fraction",
                                              "sticking_fraction",
                                              "theta_q1",
                                              "theta_q2",
                                              "theta_q3",
                                              "T_o_fit",
                                              "T_o_fit_stderr",
                                              "U0_sq_over_T_o_fit",
                                              "T_o_eq6",
                                              "T_o_eq7",
                                              "T_o_eq8",
                                              "Nd2_one_minus_en2",
                                              "median_pair_beta",
                                              "collisions",
                                              "events",
                                              "wall_seconds",
                                              "engine"};
  std::set<std::string> present;
  std::vector<std::string> rest;
  for (const auto& r : rows)
    for (const auto& [k, v] : r.items())
      if (present.insert(k).second) rest.push_back(k);
  std::vector<std::string> columns;
  for (const auto& k : first)
    if (present.count(k)) columns.push_back(k);
  std::sort(rest.begin(), rest.end());
  for (const auto& k : rest)
    if (std::find(first.begin(), first.end(), k) == first.end()) columns.push_back(k);
  return columns;
}

std::string csv_cell(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string q = "\"";
  for (char c : text) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string csv_value(const json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return csv_cell(v.get<std::string>());
  return v.dump();  // numbers round-trip (nlohmann writes the shortest exact text), true / false
}

// A finished point: summary.json present, complete (it parses) and made from the point's scene.
bool finished_point(const fs::path& dir, const Point& p, json& summary) {
  const fs::path file = dir / "summary.json";
  if (!fs::is_regular_file(file)) return false;
  try {
    summary = json::parse(files::read_file(file));
  } catch (const json::exception&) {
    return false;
  }
  if (!summary.is_object() || !summary.contains("scene")) return false;
  if (summary["scene"] != bulk::to_json(p.scene))
    throw std::runtime_error(file.string() + " was made from another scene than the sweep's point " + p.id);
  return true;
}

// The progress of this rank's points on stderr: points done / total, the running points, ETA.
class SweepProgress {
 public:
  SweepProgress(std::string who, std::size_t total, bool quiet)
      : who_(std::move(who)), total_(total), quiet_(quiet), tty_(::isatty(2) != 0) {}
  // A point's progress, from the thread running it; the line (ETA) is redrawn at most once a second.

  void started(std::size_t i, const std::string& id) {
    std::lock_guard lock(mutex_);
    running_[i] = {id, 0.0, -1.0};
  }
  void progressed(std::size_t i, double fraction) {
    std::lock_guard lock(mutex_);
    auto& r = running_[i];
    if (r.id.empty()) return;
    if (r.first < 0) r.first = fraction;  // a resumed point starts part-way
    r.fraction = fraction;
    const double now = seconds();
    if (now - last_tick_ >= 1.0) {
      last_tick_ = now;
      report_locked(now, false);
    }
  }
  void finished(std::size_t i, const std::string& id, const std::string& outcome, bool ran) {
    std::lock_guard lock(mutex_);
    const auto it = running_.find(i);
    if (it != running_.end()) {
      work_done_ += 1.0 - std::max(0.0, it->second.first);
      running_.erase(it);
    }
    ++done_;
    if (!ran) ++kept_;
    if (quiet_) return;
    if (tty_) std::fprintf(stderr, "\r\033[K");
    std::fprintf(stderr, "%s: %zu/%zu points done: %s %s\n", who_.c_str(), done_, total_, id.c_str(), outcome.c_str());
    std::fflush(stderr);
  }
  void end() {
    if (!quiet_ && tty_) std::fprintf(stderr, "\r\033[K");
  }

 private:
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
  void report_locked(double wall_seconds, bool force_line) {
    if (quiet_ || running_.empty()) return;
    if (!tty_ && !force_line && wall_seconds - last_line_ < 10.0) return;
    last_line_ = wall_seconds;
    double work = work_done_, remaining = static_cast<double>(total_ - done_);
    std::string text;
    char buf[128];
    for (const auto& [i, r] : running_) {
      work += r.fraction - std::max(0.0, r.first);
      remaining -= r.fraction;
      std::snprintf(buf, sizeof buf, "  %s %.0f%%", r.id.substr(0, 3).c_str(), 100 * r.fraction);
      text += buf;
    }
    const double eta = work > 0 ? remaining * wall_seconds / work : -1;
    std::fprintf(stderr, "%s%s: %zu/%zu points done, running:%s  ETA %s%s", tty_ ? "\r\033[K" : "", who_.c_str(), done_,
                 total_, text.c_str(), format_seconds(eta).c_str(), tty_ ? "" : "\n");
    std::fflush(stderr);
  }

  struct Running {
    std::string id;
    double fraction = 0, first = -1;  // first: at the first report (-1: none yet)
  };
  std::mutex mutex_;
  std::string who_;
  std::size_t total_, done_ = 0, kept_ = 0;
  bool quiet_, tty_;
  double work_done_ = 0, last_line_ = -1e9, last_tick_ = 0;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  std::map<std::size_t, Running> running_;
};

struct Outcome {
  json summary;  // the scalars of summary.json; null if the point failed
  std::string error;
};

// One point, in DIR/points/<id>: kept if finished, continued from its checkpoint, or started.
Outcome run_point(const fs::path& dir, const Point& p, const Provenance& provenance, bool plots,
                  const bulk::KeptFiles& keep, std::size_t index, SweepProgress& progress) {
  const fs::path point_dir = dir / "points" / p.id;
  json summary;
  if (finished_point(point_dir, p, summary)) {
    progress.finished(index, p.id, "(kept: finished before)", false);
    return {summary_scalars(summary), ""};
  }
  bulk::Bed bed;
  const bool resumed = fs::is_regular_file(point_dir / "checkpoint.bin");
  if (resumed) {
    bed = bulk::read_checkpoint(point_dir.string());
    if (bulk::to_json(bed.scene()) != bulk::to_json(p.scene))
      throw std::runtime_error((point_dir / "checkpoint.bin").string() +
                               " was made from another scene than the sweep's point " + p.id);
  } else {
    bed = bulk::Bed(p.scene);
  }
  const bulk::RunDirectory run_dir(point_dir.string(), resumed, /*force=*/false);
  bulk::RunInfo info{provenance, 0.0, resumed};
  progress.started(index, p.id);
  const double interval = p.scene.checkpoint_interval > 0 ? 0.0 : kSweepCheckpointWallSeconds;
  run_in_directory(
      bed, run_dir, info, resumed,
      [&](const bulk::Progress& pr) {
        progress.progressed(index, pr.planned_steps > 0 ? double(pr.steps) / double(pr.planned_steps) : 1.0);
      },
      0.0, plots, interval, keep);
  summary = json::parse(files::read_file(point_dir / "summary.json"));
  char took[64];
  std::snprintf(took, sizeof took, "(%s%s)", resumed ? "resumed, " : "", format_seconds(info.wall_seconds).c_str());
  progress.finished(index, p.id, took, true);
  return {summary_scalars(summary), ""};
}

void write_sweep_csv(const fs::path& dir, const Provenance& provenance, const std::vector<VaryList>& vary,
                     const std::vector<Point>& points, const std::vector<Outcome>& outcomes) {
  std::vector<json> rows;
  for (const auto& o : outcomes)
    if (o.summary.is_object()) rows.push_back(o.summary);
  const std::vector<std::string> columns = summary_columns(rows);
  std::ostringstream csv;
  csv << "# code_version: " << provenance.version << '\n'
      << "# command: " << provenance.command_line << '\n'
      << "# one row per point (points/<id>/summary.json, id = row number from 000, the first --vary varying "
         "slowest); columns: the varied keys as written, then every scalar of summary.json (sweep.json holds the "
         "base scene); a failed point has empty summary cells\n";
  std::string header;
  for (const auto& v : vary) {
    if (!header.empty()) header += ',';
    header += csv_cell(v.key);
  }
  for (const auto& c : columns) header += "," + csv_cell(c);
  csv << header << '\n';
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::string line;
    for (std::size_t k = 0; k < vary.size(); ++k) {
      if (k) line += ',';
      line += csv_cell(points[i].settings[k].substr(vary[k].key.size() + 1));
    }
    for (const auto& c : columns) {
      line += ',';
      const json& s = outcomes[i].summary;
      if (s.is_object() && s.contains(c)) line += csv_value(s[c]);
    }
    csv << line << '\n';
  }
  files::write_file_atomic(dir / "sweep.csv", csv.str());
}

json sweep_record(const Provenance& provenance, const std::optional<std::string>& scene_file,
                  const std::vector<std::string>& settings, const json& base_scene, const std::vector<VaryList>& vary,
                  const std::vector<Point>& points, const bulk::KeptFiles& keep) {
  json j;
  j["code_version"] = provenance.version;
  j["command"] = provenance.command_line;
  j["scene_file"] = scene_file ? json(relative_to_repository(*scene_file)) : json(nullptr);
  j["settings"] = settings;
  j["base_scene"] = base_scene;  // the scene file with the --set overrides: a restart needs nothing else
  j["keep"] = keep_text(keep);   // what a finished point keeps besides its summary (--keep)
  j["vary"] = json::array();
  for (const auto& v : vary) j["vary"].push_back({{"key", v.key}, {"values", v.values}});
  j["points"] = json::array();
  for (const auto& p : points)
    j["points"].push_back({{"id", p.id}, {"dir", "points/" + p.id}, {"settings", p.settings}});
  j["notes"] = {
      "points are the cartesian product of the vary lists over base_scene, the first varying slowest; each "
      "points/<id> is a `stickslip bed` run directory; sweep.csv has one row per point"};
  return j;
}

bool make_plots(const fs::path& dir, std::size_t varied) {
  return run_plot_script(std::string(STICKSLIP_SCRIPTS_DIR) + "/plot_sweep.py", {dir.string(), std::to_string(varied)},
                         "stickslip sweep");
}

}  // namespace

namespace {

int run_sweep_on(const SweepRanks& ranks, const Provenance& inv, const SweepOptions& o);

}  // namespace

int run_sweep(const Provenance& inv, const SweepOptions& o) {
  const SweepRanks ranks;
  try {
    return run_sweep_on(ranks, inv, o);
  } catch (const ParameterError&) {
    if (ranks.root()) throw;
    return 2;  // every rank refuses the same input; rank 0 alone says so
  }
}

namespace {

int run_sweep_on(const SweepRanks& ranks, const Provenance& inv, const SweepOptions& o) {
  const Provenance provenance{relative_to_repository(inv.command_line), inv.version};
  auto error_out = [&](const std::string& text) {
    if (ranks.root()) std::fprintf(stderr, "%s", text.c_str());
  };
  // Everything is checked (every point's scene validated) before anything is written.
  std::optional<std::string> scene_file = o.scene_file;
  std::vector<std::string> settings = o.settings;
  std::vector<VaryList> vary;
  json base_scene;
  fs::path dir;
  json record;  // DIR/sweep.json of a restart
  if (o.jobs && *o.jobs < 1) throw ParameterError("--jobs", std::to_string(*o.jobs), "at least 1");
  // A finished point keeps summary.json, profiles.csv, beta_table.csv; contacts.csv and its final
  // checkpoint.bin only when asked (a running point checkpoints all the same, for --restart).
  bulk::KeptFiles keep = parse_keep(o.keep, {false, false});
  if (o.restart_dir) {
    if (o.restart_dir->empty()) throw ParameterError("--restart", "\"\"", "a sweep directory");
    if (o.scene_file || !o.settings.empty() || !o.vary.empty() || o.out_dir || o.force || o.keep)
      throw ParameterError("--restart", *o.restart_dir,
                           "alone: a restart continues the sweep recorded in DIR/sweep.json (no --scene, --set, "
                           "--vary, --out, --keep or --force)");
    dir = *o.restart_dir;
    try {
      record = json::parse(files::read_file(dir / "sweep.json"));
      base_scene = record.at("base_scene");
      for (const auto& v : record.at("vary"))
        vary.push_back({v.at("key").get<std::string>(), v.at("values").get<std::vector<std::string>>()});
      settings = record.at("settings").get<std::vector<std::string>>();
      // A sweep.json without "keep" was made before --keep, when every point kept both files.
      keep = parse_keep(record.value("keep", std::string("contacts,checkpoint")), keep);
    } catch (const std::exception& e) {
      throw ParameterError("--restart", *o.restart_dir,
                           "a sweep directory with a readable sweep.json (" + std::string(e.what()) + ")");
    }
  } else {
    if (!o.out_dir || o.out_dir->empty()) throw ParameterError("--out", "\"\"", "a directory for the sweep");
    if (o.scene_file && o.scene_file->empty()) throw ParameterError("--scene", "\"\"", "a scene file");
    if (o.vary.empty()) throw ParameterError("--vary", "(none)", "at least one --vary key=v1,v2,...");
    dir = *o.out_dir;
    std::set<std::string> keys;
    for (const auto& text : o.vary) {
      vary.push_back(parse_vary(text));
      if (!keys.insert(vary.back().key).second)
        throw ParameterError("--vary " + vary.back().key, text, "each key in one --vary only");
    }
    for (const auto& s : o.settings)
      if (keys.count(setting_key(s)))
        throw ParameterError("--set " + setting_key(s), s, "a key not also in --vary (the sweep sets it per point)");
    base_scene = scene_json_with_settings(o.scene_file, o.settings);
  }
  const std::vector<Point> points = make_points(base_scene, vary);
  if (o.restart_dir) {
    const auto& ids = record.at("points");
    bool same = ids.size() == points.size();
    for (std::size_t i = 0; same && i < points.size(); ++i) same = ids[i].at("id") == points[i].id;
    if (!same) throw ParameterError("--restart", dir.string(), "a sweep.json whose points are its vary lists'");
  }

  // Rank 0 owns DIR: its lock, its creation, sweep.json; the others wait for its verdict.
  files::FileLock lock;
  int setup = 0;
  std::string setup_error;
  if (ranks.root()) {
    try {
      bulk::claim_output_directory("--out", dir.string(), lock, "a running stickslip sweep");
      if (!o.restart_dir && fs::exists(dir)) {
        if (!o.force)
          throw ParameterError("--out", dir.string(),
                               "a new directory: it exists; pass --force to replace it or "
                               "--restart to continue the sweep in it");
        fs::remove_all(dir);
      }
      fs::create_directories(dir / "points");
      if (!o.restart_dir)
        files::write_file_atomic(
            dir / "sweep.json",
            sweep_record(provenance, scene_file, settings, base_scene, vary, points, keep).dump(2) + "\n");
    } catch (const ParameterError& e) {
      setup = 2;
      setup_error = std::string("stickslip: error: ") + e.what() + "\n";
    } catch (const std::exception& e) {
      setup = 1;
      setup_error = std::string("stickslip: error: ") + e.what() + "\n";
    }
  }
  setup = ranks.broadcast_from_root(setup);
  if (setup != 0) {
    error_out(setup_error);
    return setup;
  }

  // This rank's points (i % size), run by `jobs` threads, one Bed each.
  std::vector<std::size_t> mine;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (static_cast<int>(i % static_cast<std::size_t>(ranks.size())) == ranks.rank()) mine.push_back(i);
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const int jobs = o.jobs ? *o.jobs : std::max(1, static_cast<int>(cores) / ranks.local_size());
  const int threads = std::max(1, std::min<int>(jobs, static_cast<int>(mine.size())));
  // The event engine builds its collision map with OpenMP: one thread per point when points run
  // side by side, so that jobs × ranks threads share the cores instead of oversubscribing them.
  const bool one_omp_thread = threads > 1 || ranks.local_size() > 1;
  const std::string who = ranks.size() > 1 ? "stickslip sweep [rank " + std::to_string(ranks.rank()) + "/" +
                                                 std::to_string(ranks.size()) + "]"
                                           : "stickslip sweep";
  if (!o.quiet)
    std::fprintf(stderr,
                 "%s: %zu of %zu points here, %d at a time, in %s (interrupted? continue with: stickslip "
                 "sweep --restart %s)\n",
                 who.c_str(), mine.size(), points.size(), threads, dir.c_str(), dir.c_str());
  SweepProgress progress(who, mine.size(), o.quiet);
  std::vector<Outcome> outcomes(points.size());
  const auto t0 = std::chrono::steady_clock::now();
  // The points on `threads` OpenMP threads, each taking the next point when it is free. A point's own
  // OpenMP regions (the collision map's build) are nested: serial when points run side by side (the
  // outer region is active) or under several ranks of one machine; with one point at a time on one
  // rank they use the cores.
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::size_t k = 0; k < mine.size(); ++k) {
    if (one_omp_thread) omp_set_num_threads(1);
    const std::size_t i = mine[k];
    try {
      outcomes[i] = run_point(dir, points[i], provenance, !o.no_plots, keep, i, progress);
    } catch (const std::exception& e) {
      outcomes[i] = {json(nullptr), e.what()};
      progress.finished(i, points[i].id, std::string("FAILED: ") + e.what(), true);
    }
  }
  progress.end();

  // Rows gathered on rank 0, which alone writes sweep.csv and the plots.
  json here = json::array();
  for (std::size_t i : mine)
    here.push_back({{"index", i}, {"summary", outcomes[i].summary}, {"error", outcomes[i].error}});
  const std::vector<std::string> parts = ranks.gather_on_root(here.dump());
  if (!ranks.root())
    return std::none_of(mine.begin(), mine.end(), [&](std::size_t i) { return !outcomes[i].error.empty(); }) ? 0 : 1;
  for (const auto& part : parts)
    for (const auto& r : json::parse(part)) {
      const std::size_t i = r.at("index").get<std::size_t>();
      outcomes[i] = {r.at("summary"), r.at("error").get<std::string>()};
    }
  write_sweep_csv(dir, provenance, vary, points, outcomes);
  std::size_t failed = 0;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!outcomes[i].error.empty()) {
      ++failed;
      std::fprintf(stderr, "stickslip sweep: point %s failed: %s\n", points[i].id.c_str(), outcomes[i].error.c_str());
    }
  if (!o.no_plots) make_plots(dir, vary.size());
  // Points of one law share its collision map (collision::shared_collision_map): one build per law here.
  const std::size_t maps = collision::shared_collision_map_builds();
  std::fprintf(stderr, "stickslip sweep: wrote %s/sweep.csv (%zu points%s) in %s; %zu collision map%s built\n",
               dir.c_str(), points.size(), failed ? (", " + std::to_string(failed) + " failed").c_str() : "",
               format_seconds(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()).c_str(),
               maps, maps == 1 ? "" : "s");
  return failed ? 1 : 0;
}

}  // namespace

Subcommand add_sweep(CLI::App& app) {
  auto* sweep =
      app.add_subcommand("sweep",
                         "many `bed` runs: the cartesian product of --vary lists over a scene; DIR/points/<id>/ each, "
                         "DIR/sweep.csv (one row per point), DIR/sweep.json and PNG plots (README \"Sweeps\")");
  auto o = std::make_shared<SweepOptions>();
  sweep->add_option("--scene", o->scene_file, "base scene file (JSON); default: the built-in paper scene");
  sweep->add_option("--vary", o->vary,
                    "a varied scene key and its values: key=v1,v2,... (repeatable; the first "
                    "varies slowest)");
  sweep->add_option("--set", o->settings, "override a scene key for every point: key=value (as `bed --set`)");
  sweep->add_option("--out", o->out_dir, "the sweep's directory (must not exist, unless --force)");
  sweep->add_option("--jobs", o->jobs,
                    "points run at once in this process (default: all cores, shared by the MPI "
                    "ranks of a machine)");
  sweep->add_option("--restart", o->restart_dir,
                    "continue the interrupted sweep in DIR (finished points kept, "
                    "the others resumed from their checkpoints)");
  sweep->add_option("--keep", o->keep,
                    "what a finished point keeps besides summary.json, profiles.csv and "
                    "beta_table.csv: a comma list of contacts (contacts.csv), checkpoint "
                    "(checkpoint.bin), or none (default: none; a running point checkpoints "
                    "all the same, for --restart)");
  sweep->add_flag("--no-plots,--no-plot", o->no_plots, "no PNG plots (neither the points' nor the sweep's)");
  sweep->add_flag("--quiet", o->quiet, "no progress on stderr");
  sweep->add_flag("--force", o->force, "replace an existing --out directory");
  return {sweep, [o](const Provenance& inv) { return run_sweep(inv, *o); }};
}

}  // namespace stickslip::app
