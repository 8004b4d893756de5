#pragma once
// The stickslip subcommands, each a plain function of its options (CLI parsing lives in main.cpp).
#include <optional>
#include <string>
#include <vector>

#include "collision/impact.hpp"
#include "collision/table.hpp"

namespace stickslip::app {

// The command line as typed, recorded in every output.
struct Invocation {
  std::string command_line;
};

// `stickslip impact`: one impact, JSON on stdout.
int run_impact(const Invocation& inv, const collision::ImpactSetup& setup, const collision::IntegratorSettings& settings);

// `stickslip table`: a sweep written as CSV (and the regime boundaries as a second CSV).
int run_table(const Invocation& inv, const collision::TableGrid& grid, const std::string& out_path,
              const std::string& boundaries_path);

// `stickslip precision`: error against run time on hard cases; DIR/precision.csv and .png.
int run_precision(const Invocation& inv, const std::string& out_dir, bool plot);

// `stickslip` with no subcommand: the built-in default job, a small e_n, β table for the paper's κ.
int run_default(const Invocation& inv);

// `stickslip bed`: the vibrated-bed DEM (bed_command.cpp, bulk/README.md).
// An option not given is empty; a given one is checked as given (an empty path, --time 0 or NaN
// are refused by name, not taken for "not given").
struct BedOptions {
  std::optional<std::string> scene_file;     // --scene
  std::optional<std::string> out_dir;        // --out (default bed_out, or the restart directory)
  std::optional<double> time;                // --time: total simulated time of the stage plan
  std::vector<std::string> settings;         // --set key=value
  std::optional<std::string> restart_dir;    // --restart DIR
  std::optional<double> stop_at;             // --stop-at T: checkpoint and stop at simulated time T
  std::optional<std::string> export_lammps;  // --export-lammps FILE
  bool no_plots = false;
  bool quiet = false;
  bool force = false;                        // --force: replace an existing --out directory of another run
};
int run_bed(const Invocation& inv, const BedOptions& options);

}  // namespace stickslip::app
