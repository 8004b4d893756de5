#pragma once
// What `stickslip bed` and `stickslip sweep` share: the scene of a run (base scene + `--set`
// overrides), the run of one Bed into its RunDirectory (checkpoints, blow-up message, outputs),
// and the progress text.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bulk/bed/bed.hpp"
#include "bulk/bed/engines.hpp"
#include "bulk/io/output.hpp"

namespace stickslip::app {

// "1h02m", "3m05s", "42s"; "?" for an unknown (negative or non-finite) duration.
std::string format_seconds(double seconds);

// The command line with the repository's absolute prefix removed, so that committed outputs do
// not record the machine's paths (bench/bed/... instead of /home/.../bench/bed/...).
std::string relative_to_repository(std::string command);

// The scene JSON of `--scene FILE` (or the built-in default scene) with the `--set key=value`
// overrides applied in order (bulk::apply_setting: an unknown key is refused by name).
nlohmann::json scene_json_with_settings(const std::optional<std::string>& scene_file,
                                        const std::vector<std::string>& settings);

// `--time T`: refused by name unless finite and > 0.
void require_total_time(const std::optional<double>& time);

// The scene of that JSON, `--time` applied, validated and checked against the memory this process
// may use (bulk::validate, bulk::require_memory): everything a run refuses before it starts.
bulk::Scene checked_scene(const nlohmann::json& scene_json, const std::optional<double>& time = std::nullopt);

// `--keep LIST`: a comma list of `contacts` (contacts.csv) and `checkpoint` (the final
// checkpoint.bin), or `none`; `defaults` when absent. Refused by name otherwise.
bulk::KeptFiles parse_keep(const std::optional<std::string>& text, const bulk::KeptFiles& defaults);
std::string keep_text(const bulk::KeptFiles& keep);  // the LIST parse_keep reads back

// Runs `bed` in `dir` to the end of its stage plan, or to `stop_at` (> 0) — then it checkpoints
// and returns false. Checkpoints at the scene's checkpoint_interval and, with
// `checkpoint_wall_seconds` > 0, also whenever that much wall time has passed since the last one
// (a checkpoint between two chunks continues bitwise-identically, as a --stop-at does). When the
// plan is done: info.wall_seconds set, the outputs written (RunDirectory::finish, the files of
// `keep`; a checkpoint written during the run is gone unless kept), true returned.
// A BlowUp is rethrown naming the last good checkpoint kept in `dir`.
bool run_in_directory(bulk::Bed& bed, const bulk::RunDirectory& dir, bulk::RunInfo& info, bool continues_dir,
                      const std::function<void(const bulk::Progress&)>& on_progress, double stop_at, bool plots,
                      double checkpoint_wall_seconds = 0.0, const bulk::KeptFiles& keep = {});

}  // namespace stickslip::app
