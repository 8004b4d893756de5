#pragma once
// Output files of `stickslip bed` (bulk/README.md "Outputs"). Every file carries the scene, the
// code version, the command, the integrator and dt. All files of a run are written to temporary
// names first and renamed into place together at the end, so a failed run leaves none behind.
#include <string>

#include "bulk/bed.hpp"

namespace stickslip::bulk {

struct RunInfo {
  std::string command_line;
  std::string version;
  double wall_seconds = 0.0;
  bool restarted = false;
};

// Writes `bytes` to `path` atomically: temporary file in the same directory, fsync, rename, fsync
// of the directory. Throws std::runtime_error on failure.
void write_file_atomic(const std::string& path, const std::string& bytes);
std::string read_file(const std::string& path);

// summary.json, profiles.csv, contacts.csv in `dir` (created if missing).
void write_outputs(const std::string& dir, const Bed& bed, const RunInfo& info);

// The profile plots (PNG) through bulk/plot_profiles.py; returns false with a warning on stderr
// when python3 with matplotlib is not available.
bool write_plots(const std::string& dir);

// Checkpoint of `bed` as dir/checkpoint.bin (atomic).
void write_checkpoint(const std::string& dir, const Bed& bed);
Bed read_checkpoint(const std::string& dir);  // validated; throws std::runtime_error

// The LAMMPS input deck of the scene (pair gran/hooke/history, fix wall/gran hooke/history with
// wiggle, fix nve/sphere) and its data file `path + ".data"` with the bed's initial state.
void export_lammps(const std::string& path, const Bed& bed, const RunInfo& info);

}  // namespace stickslip::bulk
