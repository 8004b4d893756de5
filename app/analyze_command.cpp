// `stickslip analyze --lammps`: a LAMMPS run of an exported deck into the outputs of `stickslip bed`.
#include <fmt/format.h>
#include <chrono>
#include <cstdio>

#include "app/bed_run.hpp"
#include "app/commands.hpp"
#include "bulk/io/lammps.hpp"
#include "bulk/io/output.hpp"

namespace stickslip::app {

int run_analyze(const Provenance& inv, const AnalyzeOptions& o) {
  using namespace bulk;
  if (o.lammps.empty()) throw contact::ParameterError("--lammps", "\"\"", "a non-empty path");
  if (o.out_dir.empty()) throw contact::ParameterError("--out", "\"\"", "a non-empty path");
  std::optional<Scene> scene;
  if (o.scene_file) {
    scene = load_scene(*o.scene_file);
    validate(*scene);
  }
  const LammpsDeck deck = read_lammps_deck(o.lammps, scene);
  const RunDirectory run_dir(o.out_dir, false, o.force);  // checked before the dumps are read
  const auto t0 = std::chrono::steady_clock::now();
  const LammpsRun run = analyse_lammps(deck);  // throws before anything is written
  RunInfo info{{relative_to_repository(inv.command_line), inv.version}, 0.0, false};
  info.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run_dir.finish(run.record(), info, !o.no_plots, nullptr);
  fmt::print(stderr,
             "stickslip analyze: wrote {}/summary.json, profiles.csv, contacts.csv ({} snapshots, {} contact "
             "frames, {} contacts ended, {} without states in the dump; {:.3g} s)\n",
             o.out_dir, run.snapshots, run.contact_frames, run.log.ended, run.contacts_without_states,
             info.wall_seconds);
  return 0;
}

}  // namespace stickslip::app
