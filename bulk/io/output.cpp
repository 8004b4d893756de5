#include "bulk/io/output.hpp"

#include "bulk/io/run_files.hpp"

#include "common/plot.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace stickslip::bulk {

namespace fs = std::filesystem;
using nlohmann::json;

EngineDescription describe(const Engine& e) {
  return {std::string(e.name()),
          e.integrator(),
          e.time_step_text(),
          e.map_integrator(contact::ContactKind::pair),
          e.map_integrator(contact::ContactKind::wall),
          [&e](nlohmann::json& summary, double wall_seconds) { e.summarize(summary, wall_seconds); }};
}

namespace {
// The mean time between the samples of the sampling stages, weighted by their planned samples.
double sample_interval_taken(const Bed& bed) {
  const Scene& s = bed.scene();
  double samples = 0, time = 0;
  for (int k = 0; k < static_cast<int>(s.stages.size()); ++k) {
    if (!s.stages[k].sample) continue;
    const StageGrid g = bed.engine().grid(k);
    const long sampled = g.quanta / g.sample_every;  // the stage's samples: whole sampling intervals
    const double n = static_cast<double>(sampled);
    samples += n;
    time += n * static_cast<double>(g.sample_every) * g.quantum;
  }
  return samples > 0 ? time / samples : s.sample_interval;
}
}  // namespace

RunRecord record_of(const Bed& bed) {
  return {bed.scene(),
          bed.sampler(),
          bed.contact_log(),
          bed.clock().time,
          bed.clock().total_steps,
          describe(bed.engine()),
          sample_interval_taken(bed)};
}

void write_outputs(const std::string& dir, const RunRecord& run, const RunInfo& info, const KeptFiles& keep) {
  fs::create_directories(dir);
  const RunStatistics stats = statistics_of(run);
  const std::string header = csv_header(run, info);
  const auto beta_rows = collision::beta_table_rows(run.scene.law, run.engine.pair_map, run.engine.wall_map);
  // Each file atomically; the directory as a whole is put in place by RunDirectory::finish.
  write_file_atomic(fs::path(dir) / "beta_table.csv", beta_table_csv(header, run.engine, beta_rows));
  write_file_atomic(fs::path(dir) / "profiles.csv", profiles_csv(header, stats.bed));
  if (keep.contacts) write_file_atomic(fs::path(dir) / "contacts.csv", contacts_csv(header, run.log));
  write_file_atomic(fs::path(dir) / "summary.json", summary_json(run, info, stats));
}

bool write_plots(const std::string& dir) {
  return run_plot_script(std::string(STICKSLIP_PLOT_SCRIPT_DIR) + "/plot_profiles.py", {dir}, "stickslip bed");
}

void write_checkpoint(const std::string& dir, const Bed& bed) {
  fs::create_directories(dir);
  write_file_atomic(fs::path(dir) / "checkpoint.bin", bed.serialize());
}

void claim_output_directory(const std::string& option, const std::string& dir, files::FileLock& lock,
                            const std::string& holder) {
  const fs::path target(dir);
  if (target.filename().empty() || target.filename() == "." || target.filename() == "..")
    throw contact::ParameterError(option, dir, "a directory name (not empty, '.' or '..', no trailing '/')");
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  files::require_creatable_directory(option, parent, dir);
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (!fs::is_directory(parent))
    throw contact::ParameterError(option, dir, "a path whose parent " + parent.string() + " is a writable directory");
  if (fs::exists(fs::symlink_status(target)) && !fs::is_directory(target))
    throw contact::ParameterError(option, dir, "a directory (" + dir + " exists and is not a directory)");
  if (::access(parent.c_str(), W_OK) != 0)
    throw contact::ParameterError(option, dir,
                                  "a path in a writable directory (" + parent.string() + " is not writable)");
  fs::path lock_path = target;
  lock_path += ".lock";
  if (!lock.try_lock(lock_path))
    throw contact::ParameterError(
        option, dir, "a directory no other run is writing (" + lock_path.string() + " is locked by " + holder + ")");
}

RunDirectory::RunDirectory(const std::string& dir, bool same_run, bool force) : dir_(dir) {
  const fs::path target(dir);
  claim_output_directory("--out", dir, lock_, "a running stickslip bed");
  files::remove_stray_temporaries(target);
  if (fs::exists(target) && !same_run && !force)
    throw contact::ParameterError(
        "--out", dir, "a new directory: " + dir + " exists (another run's outputs); pass --force to replace it");
  // The staging directory is created beside DIR: fail now, not after the run, if that cannot be done.
  const fs::path probe = files::make_staging_directory(target);
  std::error_code ec;
  fs::remove(probe, ec);
}

RunDirectory::~RunDirectory() {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(dir_, ec))) lock_.release_and_remove();
}

void RunDirectory::checkpoint(const Bed& bed) const {
  const fs::path staged = files::make_staging_directory(dir_);
  try {
    write_checkpoint(staged.string(), bed);
    files::commit_directory(staged, dir_);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(staged, ec);
    throw;
  }
}

void RunDirectory::finish(const RunRecord& run, const RunInfo& info, bool plots, const Bed* checkpoint_of,
                          const KeptFiles& keep) const {
  const fs::path staged = files::make_staging_directory(dir_);
  try {
    if (checkpoint_of && keep.checkpoint) write_checkpoint(staged.string(), *checkpoint_of);
    // beta.png plots the contacts of contacts.csv: with plots it is written and, unless kept,
    // removed after them, so that the plots are the same whichever files are kept.
    KeptFiles written = keep;
    written.contacts = keep.contacts || plots;
    write_outputs(staged.string(), run, info, written);
    if (plots && !write_plots(staged.string())) {
      std::error_code ec;
      for (const auto& e : fs::directory_iterator(staged))
        if (e.path().extension() == ".png") fs::remove(e.path(), ec);
    }
    if (!keep.contacts) fs::remove(staged / "contacts.csv");
    files::commit_directory(staged, dir_);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(staged, ec);
    throw;
  }
}

Bed read_checkpoint(const std::string& dir) {
  const fs::path p = fs::path(dir) / "checkpoint.bin";
  if (!fs::is_regular_file(p)) throw std::runtime_error("no checkpoint at " + p.string());
  return Bed::deserialize(read_file(p));
}

}  // namespace stickslip::bulk
