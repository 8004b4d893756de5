// `stickslip bed`: the vibrated-bed DEM (bulk/).
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/bed_run.hpp"
#include "app/commands.hpp"
#include "bulk/bed/bed.hpp"
#include "bulk/io/lammps.hpp"
#include "bulk/io/output.hpp"
#include "common/atomic_file.hpp"
#include "stickslip/version.hpp"

namespace stickslip::app {

namespace {

// Progress bar with ETA on stderr: redrawn in place on a terminal, a line every 10 s otherwise.
struct ProgressBar {
  bool tty = ::isatty(2) != 0;
  double last_line = -1e9;
  void operator()(const bulk::Progress& p) {
    // Progress and ETA by time steps (stages differ in dt, so simulated time is a poor measure).
    const double frac = p.planned_steps > 0 ? double(p.steps) / double(p.planned_steps) : 1.0;
    const double rate = p.wall_seconds > 0 ? double(p.steps_this_process) / p.wall_seconds : 0.0;
    const double eta = rate > 0 ? double(p.planned_steps - p.steps) / rate : -1;
    char bar[41];
    const int filled = static_cast<int>(40 * std::min(1.0, frac));
    for (int i = 0; i < 40; ++i) bar[i] = i < filled ? '#' : '.';
    bar[40] = 0;
    if (tty) {
      std::fprintf(stderr, "\r[%s] %5.1f%%  t = %.4g / %.4g  stage %d  ETA %s   ", bar, 100 * frac, p.time,
                   p.total_time, p.stage, format_seconds(eta).c_str());
    } else if (p.wall_seconds - last_line >= 10.0) {
      last_line = p.wall_seconds;
      std::fprintf(stderr, "stickslip bed: %5.1f%%  t = %.4g / %.4g  stage %d  ETA %s\n", 100 * frac, p.time,
                   p.total_time, p.stage, format_seconds(eta).c_str());
    }
    std::fflush(stderr);
  }
};

}  // namespace

namespace {

void require_path(const char* option, const std::optional<std::string>& value) {
  if (value && value->empty()) throw contact::ParameterError(option, "\"\"", "a non-empty path");
}

// The checkpoint of `--restart DIR`; a finished run that kept none is refused by name (its
// summary.json stands, there is nothing to continue from).
bulk::Bed restart_checkpoint(const std::string& dir) {
  namespace fs = std::filesystem;
  if (!fs::exists(fs::path(dir) / "checkpoint.bin") && fs::is_regular_file(fs::path(dir) / "summary.json"))
    throw contact::ParameterError(
        "--restart", dir,
        "a run directory with a checkpoint: " + dir +
            " holds a finished run that kept no "
            "checkpoint.bin (its summary.json stands; a run keeps it with --keep checkpoint)");
  return bulk::read_checkpoint(dir);
}

}  // namespace

int run_bed(const Provenance& inv, const BedOptions& o) {
  using namespace bulk;
  namespace fs = std::filesystem;
  require_path("--scene", o.scene_file);
  require_path("--out", o.out_dir);
  require_path("--restart", o.restart_dir);
  require_path("--export-lammps", o.export_lammps);
  require_total_time(o.time);
  const KeptFiles keep = parse_keep(o.keep, KeptFiles{});
  if (o.stop_at && !(std::isfinite(*o.stop_at) && *o.stop_at > 0))
    throw contact::ParameterError("--stop-at", *o.stop_at, "> 0 (a simulated time)");
  // A restart continues the checkpoint's scene; only its engine may change (--set engine=...).
  std::optional<EngineKind> switch_engine;
  if (o.restart_dir && o.settings.size() == 1 && o.settings[0].rfind("engine=", 0) == 0) {
    nlohmann::json j = to_json(default_scene());
    apply_setting(j, o.settings[0]);
    switch_engine = scene_from_json(j).engine;
  }
  if (o.restart_dir && (o.scene_file || (!o.settings.empty() && !switch_engine) || o.time))
    throw contact::ParameterError("--restart", *o.restart_dir,
                                  "alone: a restart continues the checkpoint's scene (no --scene, --set or --time; "
                                  "only --set engine=... at the end of a stage)");
  if (o.export_lammps) {
    for (const std::string& f : {*o.export_lammps, *o.export_lammps + ".data"})
      if (fs::is_directory(f))
        throw contact::ParameterError("--export-lammps", *o.export_lammps, "a file path (" + f + " is a directory)");
    require_creatable_directory("--export-lammps", fs::path(*o.export_lammps).parent_path(), *o.export_lammps);
  }
  // Everything is validated, and the output directory locked, before any computation.
  Bed bed;
  bool restarted = false;
  if (o.restart_dir) {
    bed = restart_checkpoint(*o.restart_dir);
    restarted = true;
    if (switch_engine) bed.continue_with(*switch_engine);
    if (bed.finished())
      throw contact::ParameterError("--restart", *o.restart_dir,
                                    "an unfinished run: this run already finished (its summary.json stands; "
                                    "start a new run to continue the simulation)");
    if (o.stop_at && *o.stop_at <= bed.clock().time)
      throw contact::ParameterError("--stop-at", *o.stop_at,
                                    "a time after the checkpoint's t = " + std::to_string(bed.clock().time));
  } else {
    Scene scene = checked_scene(scene_json_with_settings(o.scene_file, o.settings), o.time);
    bed = Bed(scene);
  }
  const std::string out = o.out_dir ? *o.out_dir : (o.restart_dir ? *o.restart_dir : "bed_out");
  RunInfo info{{relative_to_repository(inv.command_line), inv.version}, 0.0, restarted};
  if (o.export_lammps) {
    LammpsExportOptions lo;
    if (o.lammps_contact_window) {
      if (!(std::isfinite(*o.lammps_contact_window) && *o.lammps_contact_window >= 0))
        throw contact::ParameterError("--lammps-contact-window", *o.lammps_contact_window, ">= 0 (simulated time)");
      lo.contact_window = *o.lammps_contact_window;
    }
    if (o.lammps_dump_limit_gb) {
      if (!(std::isfinite(*o.lammps_dump_limit_gb) && *o.lammps_dump_limit_gb > 0))
        throw contact::ParameterError("--lammps-dump-limit", *o.lammps_dump_limit_gb, "> 0 (GB)");
      lo.dump_limit_bytes = *o.lammps_dump_limit_gb * 1e9;
    }
    // The deck's folder is made, as --out makes the run's (the README's loop writes run/in.bed).
    const fs::path folder = fs::path(*o.export_lammps).parent_path();
    if (!folder.empty()) fs::create_directories(folder);
    export_lammps(*o.export_lammps, bed, info, lo);
    std::fprintf(stderr, "stickslip bed: wrote %s and %s.data\n", o.export_lammps->c_str(), o.export_lammps->c_str());
    return 0;
  }
  const bool same_run = restarted && fs::path(out).lexically_normal() == fs::path(*o.restart_dir).lexically_normal();
  const RunDirectory run_dir(out, same_run, o.force);

  ProgressBar bar;
  bool completed = false;
  try {
    completed =
        run_in_directory(bed, run_dir, info, same_run,
                         o.quiet ? std::function<void(const Progress&)>{} : std::function<void(const Progress&)>(bar),
                         o.stop_at.value_or(0.0), !o.no_plots, 0.0, keep);
  } catch (const BlowUp&) {
    if (!o.quiet && bar.tty) std::fprintf(stderr, "\n");
    throw;
  }
  if (!o.quiet && bar.tty) std::fprintf(stderr, "\n");
  if (!completed) {
    std::fprintf(stderr, "stickslip bed: stopped at t = %.6g; continue with: stickslip bed --restart %s\n",
                 bed.clock().time, out.c_str());
    return 0;
  }
  const double rate = info.wall_seconds > 0 ? bed.work() / info.wall_seconds : 0.0;
  std::fprintf(stderr, "stickslip bed: wrote %s/summary.json, profiles.csv%s%s (%.3g %s/s)\n", out.c_str(),
               keep.contacts ? ", contacts.csv" : "", keep.checkpoint ? ", checkpoint.bin" : "", rate,
               std::string(bed.engine().work_unit()).c_str());
  return 0;
}

}  // namespace stickslip::app
