#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <filesystem>
#include <memory>
#include <sstream>

#include "app/commands.hpp"
#include "app/table_request.hpp"
#include "common/atomic_file.hpp"

namespace stickslip::app {

Subcommand add_table(CLI::App& app) {
  auto* table = app.add_subcommand("table", "sweep a parameter grid of impacts; writes CSV");
  auto o = std::make_shared<TableRequest>();
  auto& grid = o->grid;
  table->add_flag("--paper", o->paper,
                  "the paper's grid (kappa, mu, e_n, angles, pair and wall); other lists override");
  table->add_option("--kappa", grid.kappa, "list of k_t/k_n");
  table->add_option("--mu", grid.mu, "list of friction coefficients");
  table->add_option("--en", grid.e_n, "list of target e_n");
  auto* angles = table->add_option("--angles", grid.angles_deg, "list of impact angles in degrees");
  table->add_option("--angle-range", o->angle_range, "start stop step (degrees), instead of --angles")
      ->expected(3)
      ->excludes(angles);
  table->add_option("--end", o->rules, "list of end rules: overlap force")->capture_default_str();
  table->add_option("--contact", o->contacts, "list: pair wall")->capture_default_str();
  table->add_option("--integrator", o->integrator, "reference | cvode | cvode-adams | cvode-bdf | verlet")
      ->capture_default_str();
  table->add_option("--steps-per-tc", grid.integrator.steps_per_tc, "verlet: dt = t_c/N")->capture_default_str();
  table->add_option("--phases", grid.verlet_phases, "verlet: first-touch phases averaged")->capture_default_str();
  table->add_option("--rtol", grid.integrator.rtol, "cvode relative tolerance")->capture_default_str();
  table->add_option("--gamma-t-ratio", grid.gamma_t_ratio, "gamma_t/gamma_n")->capture_default_str();
  table->add_option("--refine-step", grid.refine_step_deg, "angle step near regime boundaries (0: none)")
      ->capture_default_str();
  table->add_option("--refine-window", grid.refine_window_deg, "half-width of the refined window")
      ->capture_default_str();
  table->add_option("--distribution", o->distribution, "impact-angle distribution for regime fractions: flux | uniform")
      ->capture_default_str();
  auto out = std::make_shared<std::string>(), boundaries = std::make_shared<std::string>();
  table->add_option("--out", *out, "output CSV")->required();
  table->add_option("--boundaries", *boundaries, "also write regime boundaries and fractions to this CSV");
  return {table, [o, table, out, boundaries](const Provenance& inv) {
            TableRequest r = *o;
            r.contacts_given = table->count("--contact") > 0;
            return run_table(inv, grid_of(r), *out, *boundaries);
          }};
}

int run_table(const Provenance& inv, const collision::TableGrid& grid, const std::string& out_path,
              const std::string& boundaries_path) {
  collision::validate(grid);
  // The destinations are checked before the computation, and both files are staged before either
  // replaces anything: a refused or failed run leaves no file behind.
  require_writable_file("--out", out_path);
  if (!boundaries_path.empty()) {
    require_writable_file("--boundaries", boundaries_path);
    namespace fs = std::filesystem;
    std::error_code ec;
    const bool same =
        fs::weakly_canonical(fs::absolute(out_path), ec) == fs::weakly_canonical(fs::absolute(boundaries_path), ec) ||
        fs::equivalent(out_path, boundaries_path, ec);
    if (same) throw ParameterError("--boundaries", boundaries_path, "a file other than --out");
  }
  // Progress on stderr: a live counter on a terminal, a line per 10% otherwise.
  const bool tty = isatty(fileno(stderr));
  long last_decile = -1;
  const auto progress = [&](long done, long total) {
    const long decile = 10 * done / total;
    if (tty) {
      fmt::print(stderr, "\rstickslip table: {}/{} series", done, total);
      if (done == total) fmt::print(stderr, "\n");
    } else if (decile != last_decile) {
      fmt::print(stderr, "stickslip table: {}/{} series\n", done, total);
    }
    last_decile = decile;
  };
  const auto table = collision::compute_table(grid, progress);
  std::ostringstream beta_csv, series_csv;
  collision::write_table_csv(beta_csv, table, inv);
  StagedFile beta(out_path, beta_csv.str());
  std::unique_ptr<StagedFile> series;
  if (!boundaries_path.empty()) {
    collision::write_series_csv(series_csv, table, inv);
    series = std::make_unique<StagedFile>(boundaries_path, series_csv.str());
  }
  beta.commit();
  if (series) series->commit();
  fmt::print(stderr, "stickslip table: {} rows, {} impacts in {:.2f} s -> {}\n", table.rows.size(), table.impacts,
             table.wall_seconds, out_path);
  return 0;
}

}  // namespace stickslip::app
