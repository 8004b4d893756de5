// `stickslip bed`: its command-line options (the run itself is bed_command.cpp).
#include <CLI/CLI.hpp>
#include <memory>

#include "app/commands.hpp"

namespace stickslip::app {

Subcommand add_bed(CLI::App& app) {
  auto* bed = app.add_subcommand("bed",
                                 "vibrated-bed DEM (bulk/README.md): writes DIR/summary.json, profiles.csv, "
                                 "contacts.csv and PNG plots");
  auto o = std::make_shared<BedOptions>();
  bed->add_option("--scene", o->scene_file,
                  "scene file (JSON); default: the built-in paper scene "
                  "(= bulk/scene/scenes/default.json)");
  bed->add_option("--out", o->out_dir, "output directory (default bed_out, or the --restart directory)");
  bed->add_option("--time", o->time, "total simulated time; scales every stage of the plan");
  bed->add_option("--set", o->settings, "override a scene key: key=value (e.g. law.mu=10, stages.1.duration=5)");
  bed->add_option("--restart", o->restart_dir, "continue from DIR/checkpoint.bin (bitwise-identically)");
  bed->add_option("--stop-at", o->stop_at, "checkpoint and stop at this simulated time");
  bed->add_option("--export-lammps", o->export_lammps,
                  "write the scene as a LAMMPS input deck FILE "
                  "(+ FILE.data) of the bed's state (with --restart: the "
                  "checkpoint's, for its remaining stages) and exit");
  bed->add_option("--lammps-contact-window", o->lammps_contact_window,
                  "with --export-lammps: simulated time, from the first sampling stage's start, dumped every step "
                  "for the contact analysis (default 0.01; 0: none)");
  bed->add_option("--lammps-dump-limit", o->lammps_dump_limit_gb,
                  "with --export-lammps: the most the deck's dumps may take, in GB (default 4)");
  bed->add_option("--keep", o->keep,
                  "what a finished run keeps besides summary.json, profiles.csv and "
                  "beta_table.csv: a comma list of contacts (contacts.csv), checkpoint "
                  "(checkpoint.bin), or none (default: contacts,checkpoint)");
  bed->add_flag("--no-plots,--no-plot", o->no_plots, "do not make the PNG plots");
  bed->add_flag("--quiet", o->quiet, "no progress bar");
  bed->add_flag("--force", o->force, "replace the outputs of another run in the --out directory");
  return {bed, [o](const Provenance& inv) { return run_bed(inv, *o); }};
}

Subcommand add_analyze(CLI::App& app) {
  auto* a = app.add_subcommand("analyze",
                               "read a LAMMPS run of an exported deck (stickslip bed --export-lammps) back "
                               "into DIR/summary.json, profiles.csv, contacts.csv and PNG plots");
  auto o = std::make_shared<AnalyzeOptions>();
  a->add_option("--lammps", o->lammps, "the deck, or the directory holding it and its dumps")->required();
  a->add_option("--scene", o->scene_file, "scene file (default: the scene the deck records)");
  a->add_option("--out", o->out_dir, "output directory")->required();
  a->add_flag("--no-plots,--no-plot", o->no_plots, "do not make the PNG plots");
  a->add_flag("--force", o->force, "replace the outputs of another run in the --out directory");
  return {a, [o](const Provenance& inv) { return run_analyze(inv, *o); }};
}

}  // namespace stickslip::app
