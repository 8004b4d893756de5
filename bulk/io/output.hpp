#pragma once
// Output files of `stickslip bed` (bulk/README.md "Outputs"). Every file carries the scene, the
// code version, the command, the integrator and dt. A run's directory is replaced whole
// (RunDirectory): all its files are written into a temporary sibling and put in place together,
// so a killed or failed run leaves the previous complete directory, never a mix.
#include <functional>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "common/atomic_file.hpp"

#include "bulk/bed/bed.hpp"
#include "common/provenance.hpp"

namespace stickslip::bulk {

struct RunInfo {
  Provenance provenance;  // the command (paths relative to the repository) and the code version
  double wall_seconds = 0.0;
  bool restarted = false;
};

using files::read_file;
using files::write_file_atomic;

// What the outputs say of the dynamics that made the run (every file's header, summary.json,
// beta_table.csv's impact solver).
struct EngineDescription {
  std::string name, integrator, time_step_text;
  collision::IntegratorSettings pair_map, wall_map;        // Engine::map_integrator of each contact kind
  std::function<void(nlohmann::json&, double)> summarize;  // engine-specific keys (may be empty)
};
EngineDescription describe(const Engine& engine);

// Everything the outputs are made of, whichever source made the run: a Bed (soft DEM, event
// engine) or LAMMPS dumps read back (bulk/io/lammps.hpp). Refers to its parts; they must outlive it.
struct RunRecord {
  const Scene& scene;
  Sampler sampler;  // its own copy: the run's samples with what the engine held back (Bed::sampler)
  const ContactLog& log;
  double time = 0.0;  // simulated time at the end
  long steps = 0;     // time steps (quanta) of the whole run
  EngineDescription engine;
  // The time between two samples as taken (0: sample_interval): the soft engine samples every
  // lround(sample_interval/dt) ≥ 1 steps, so below dt it is dt, not sample_interval.
  double sample_interval = 0.0;
};
RunRecord record_of(const Bed& bed);  // refers into `bed` for the scene and the log

// The files of a finished run that may be left out (bulk/README.md "Outputs"): the per-contact
// records (contacts.csv, ~15 kB per simulated time unit of the default scene) and the final
// checkpoint (checkpoint.bin, which holds the contact log too). Every statistic of summary.json is
// computed from the run in memory, so it is the same whichever are kept.
struct KeptFiles {
  bool contacts = true;
  bool checkpoint = true;
};

// summary.json, profiles.csv, beta_table.csv and (with keep.contacts) contacts.csv in `dir`
// (created if missing; the staging directory of RunDirectory::finish).
void write_outputs(const std::string& dir, const RunRecord& run, const RunInfo& info, const KeptFiles& keep = {});

// The profile plots (PNG) through bulk/io/plot_profiles.py; returns false with a warning on stderr
// when python3 with matplotlib is not available.
bool write_plots(const std::string& dir);

// Checkpoint of `bed` as dir/checkpoint.bin (one atomic file; the run directory is replaced
// whole by RunDirectory::checkpoint).
void write_checkpoint(const std::string& dir, const Bed& bed);
Bed read_checkpoint(const std::string& dir);  // validated; throws std::runtime_error

// DIR claimed as the output directory of a run or of a sweep, before any computation: a directory
// name (not empty, '.' or '..', no trailing '/'), not an existing file, its parent a directory that
// exists or can be made (made here) and is writable; DIR.lock taken in `lock` (`holder`: who holds it
// when it is locked, for the message). Throws contact::ParameterError naming `option`.
void claim_output_directory(const std::string& option, const std::string& dir, files::FileLock& lock,
                            const std::string& holder);

// The output directory DIR of one run, held for the run's lifetime:
//  - a second run into DIR is refused while this one lives (flock on DIR.lock, released at exit,
//    even by SIGKILL);
//  - an existing DIR is refused unless `same_run` (DIR holds the checkpoint being continued) or
//    `force` (replace another run's directory); DIR an existing file is refused;
//  - every checkpoint and the final outputs replace DIR whole (files::commit_directory): a kill at
//    any moment leaves the previous complete DIR or the new complete one, plus at most a
//    temporary sibling DIR.tmp-*, which the next run into DIR removes.
// Everything is checked in the constructor, before any computation.
class RunDirectory {
 public:
  RunDirectory(const std::string& dir, bool same_run, bool force);
  // A run that failed before DIR existed leaves no DIR.lock either.
  ~RunDirectory();
  RunDirectory(const RunDirectory&) = delete;
  RunDirectory& operator=(const RunDirectory&) = delete;
  const std::string& path() const { return dir_; }
  // DIR becomes a directory holding only checkpoint.bin of `bed`.
  void checkpoint(const Bed& bed) const;
  // DIR becomes the finished run: checkpoint.bin (of `checkpoint_of`, when given and kept),
  // summary.json, profiles.csv, contacts.csv (when kept), beta_table.csv and, with `plots`, the PNG
  // plots (a failing plot leaves none of the PNGs and does not fail the run). A checkpoint of the
  // run written before is gone then unless kept.
  void finish(const RunRecord& run, const RunInfo& info, bool plots, const Bed* checkpoint_of,
              const KeptFiles& keep = {}) const;

 private:
  std::string dir_;
  files::FileLock lock_;
};

}  // namespace stickslip::bulk
