#pragma once
// The stickslip subcommands. Each file registers its own options on the command line (add_*) and
// runs as a plain function of them (run_*); main.cpp only dispatches.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "collision/solver/impact.hpp"
#include "collision/tables/table.hpp"
#include "common/provenance.hpp"

namespace CLI {
class App;
}

namespace stickslip::app {

// A registered subcommand: its node of the command line and what to run once it was parsed.
struct Subcommand {
  CLI::App* cli = nullptr;
  std::function<int(const Provenance&)> run;
};

// `stickslip impact`: one impact, JSON on stdout (impact_command.cpp).
Subcommand add_impact(CLI::App& app);
struct ImpactRequest;  // impact_request.hpp
int run_impact(const Provenance& inv, const ImpactRequest& request);

// `stickslip table`: a sweep written as CSV and the regime boundaries as a second CSV (table_command.cpp).
Subcommand add_table(CLI::App& app);
int run_table(const Provenance& inv, const collision::TableGrid& grid, const std::string& out_path,
              const std::string& boundaries_path);

// `stickslip precision`: error against run time on hard cases; DIR/precision.csv and .png.
Subcommand add_precision(CLI::App& app);
int run_precision(const Provenance& inv, const std::string& out_dir, bool plot);

// `stickslip` with no subcommand: the built-in default job, a small e_n, β table for the paper's κ.
int run_default(const Provenance& inv);

// `stickslip bed`: the vibrated-bed DEM (options: bed_options.cpp; run: bed_command.cpp; bulk/README.md).
// An option not given is empty; a given one is checked as given (an empty path, --time 0 or NaN
// are refused by name, not taken for "not given").
struct BedOptions {
  std::optional<std::string> scene_file;        // --scene
  std::optional<std::string> out_dir;           // --out (default bed_out, or the restart directory)
  std::optional<double> time;                   // --time: total simulated time of the stage plan
  std::vector<std::string> settings;            // --set key=value
  std::optional<std::string> restart_dir;       // --restart DIR
  std::optional<double> stop_at;                // --stop-at T: checkpoint and stop at simulated time T
  std::optional<std::string> export_lammps;     // --export-lammps FILE
  std::optional<double> lammps_contact_window;  // --lammps-contact-window T (simulated time)
  std::optional<double> lammps_dump_limit_gb;   // --lammps-dump-limit GB
  bool no_plots = false;
  bool quiet = false;
  bool force = false;               // --force: replace an existing --out directory of another run
  std::optional<std::string> keep;  // --keep contacts,checkpoint | none (default: both)
};
Subcommand add_bed(CLI::App& app);
int run_bed(const Provenance& inv, const BedOptions& options);

// `stickslip analyze --lammps`: a LAMMPS run of an exported deck read back into the outputs of
// `stickslip bed` (analyze_command.cpp; bulk/io/lammps.hpp).
struct AnalyzeOptions {
  std::string lammps;                     // --lammps DECK_OR_DIR
  std::optional<std::string> scene_file;  // --scene (default: the deck's own)
  std::string out_dir;                    // --out
  bool no_plots = false;
  bool force = false;
};
Subcommand add_analyze(CLI::App& app);
int run_analyze(const Provenance& inv, const AnalyzeOptions& options);

// `stickslip sweep`: the cartesian product of --vary lists over a scene, each point a `bed` run
// (sweep_command.cpp; README "Sweeps").
struct SweepOptions {
  std::optional<std::string> scene_file;   // --scene
  std::vector<std::string> vary;           // --vary key=v1,v2,...
  std::vector<std::string> settings;       // --set key=value
  std::optional<std::string> out_dir;      // --out DIR
  std::optional<int> jobs;                 // --jobs N (default: the cores)
  std::optional<std::string> restart_dir;  // --restart DIR
  std::optional<std::string> keep;         // --keep contacts,checkpoint | none (default: none)
  bool no_plots = false;
  bool quiet = false;
  bool force = false;
};
Subcommand add_sweep(CLI::App& app);
int run_sweep(const Provenance& inv, const SweepOptions& options);

// `stickslip calibrate`: LSD parameters fitted to measured restitution (calibrate_command.cpp;
// collision/calibration/calibration.hpp; docs/calibration.md).
struct CalibrateOptions {
  std::string data, contact = "wall", fit, fix, bounds, end = "overlap", out;
  double dt_tolerance = 0.01, max_steps_per_tc = 1e4, k_n = 1e8, mass = 1.0, diameter = 1.0;
  int grid = 400, starts = 8;
  bool no_plots = false;
};
Subcommand add_calibrate(CLI::App& app);
int run_calibrate(const Provenance& inv, const CalibrateOptions& options);

}  // namespace stickslip::app
