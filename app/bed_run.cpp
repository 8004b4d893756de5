// What `stickslip bed` and `stickslip sweep` share (bed_run.hpp).
#include "app/bed_run.hpp"

#include <fmt/format.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace stickslip::app {

std::string format_seconds(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  if (t >= 3600) return fmt::format("{}h{:02}m", t / 3600, (t % 3600) / 60);
  if (t >= 60) return fmt::format("{}m{:02}s", t / 60, t % 60);
  return fmt::format("{}s", t);
}

std::string relative_to_repository(std::string command) {
  const std::string root = std::filesystem::path(STICKSLIP_SCRIPTS_DIR).parent_path().string() + "/";
  for (std::size_t at = command.find(root); at != std::string::npos; at = command.find(root, at))
    command.erase(at, root.size());
  return command;
}

nlohmann::json scene_json_with_settings(const std::optional<std::string>& scene_file,
                                        const std::vector<std::string>& settings) {
  nlohmann::json j = bulk::to_json(scene_file ? bulk::load_scene(*scene_file) : bulk::default_scene());
  for (const auto& a : settings) bulk::apply_setting(j, a);
  return j;
}

void require_total_time(const std::optional<double>& time) {
  if (time && !(std::isfinite(*time) && *time > 0))
    throw contact::ParameterError("--time", *time, "> 0 (the total simulated time of the stage plan)");
}

bulk::Scene checked_scene(const nlohmann::json& scene_json, const std::optional<double>& time) {
  bulk::Scene scene = bulk::scene_from_json(scene_json);
  if (time) bulk::set_total_time(scene, *time);
  bulk::validate(scene);
  bulk::require_memory(scene, bulk::available_memory_bytes());  // before the state is allocated
  return scene;
}

bulk::KeptFiles parse_keep(const std::optional<std::string>& text, const bulk::KeptFiles& defaults) {
  if (!text) return defaults;
  if (*text == "none") return {false, false};
  bulk::KeptFiles keep{false, false};
  std::stringstream list(*text);
  std::string item;
  bool any = false;
  while (std::getline(list, item, ',')) {
    if (item == "contacts")
      keep.contacts = true;
    else if (item == "checkpoint")
      keep.checkpoint = true;
    else
      throw contact::ParameterError("--keep", *text, "a comma list of contacts, checkpoint (or none)");
    any = true;
  }
  if (!any || text->back() == ',')
    throw contact::ParameterError("--keep", *text, "a comma list of contacts, checkpoint (or none)");
  return keep;
}

std::string keep_text(const bulk::KeptFiles& keep) {
  if (keep.contacts && keep.checkpoint) return "contacts,checkpoint";
  if (keep.contacts) return "contacts";
  return keep.checkpoint ? "checkpoint" : "none";
}

bool run_in_directory(bulk::Bed& bed, const bulk::RunDirectory& dir, bulk::RunInfo& info, bool continues_dir,
                      const std::function<void(const bulk::Progress&)>& on_progress, double stop_at, bool plots,
                      double checkpoint_wall_seconds, const bulk::KeptFiles& keep) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  auto last_checkpoint_wall = t0;
  double last_checkpoint = continues_dir ? bed.clock().time : -1.0;
  auto checkpoint = [&](const bulk::Bed& b) {
    dir.checkpoint(b);
    last_checkpoint = b.clock().time;
    last_checkpoint_wall = clock::now();
  };
  // Bed::run reports progress between two chunks, where the state is whole: a checkpoint there is
  // what --stop-at writes.
  std::function<void(const bulk::Progress&)> progress = on_progress;
  if (checkpoint_wall_seconds > 0)
    progress = [&](const bulk::Progress& p) {
      if (std::chrono::duration<double>(clock::now() - last_checkpoint_wall).count() >= checkpoint_wall_seconds)
        checkpoint(bed);
      if (on_progress) on_progress(p);
    };
  bool completed = false;
  try {
    completed = bed.run(checkpoint, progress, stop_at);
  } catch (const bulk::BlowUp& e) {
    char kept[64];
    std::snprintf(kept, sizeof kept, "%.9g", last_checkpoint);
    throw bulk::BlowUp(std::string(e.what()) +
                       (last_checkpoint >= 0
                            ? "; the last good checkpoint (t = " + std::string(kept) + ") is kept in " + dir.path()
                            : "; no checkpoint was written (set checkpoint_interval to keep one)"));
  }
  info.wall_seconds = std::chrono::duration<double>(clock::now() - t0).count();
  if (!completed) {
    dir.checkpoint(bed);
    return false;
  }
  dir.finish(bulk::record_of(bed), info, plots, &bed, keep);
  return true;
}

}  // namespace stickslip::app
