#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <filesystem>
#include <memory>
#include <sstream>

#include "app/commands.hpp"
#include "common/atomic_file.hpp"

namespace stickslip::app {

namespace {
struct TableOptions {
  collision::TableGrid grid;
  bool paper = false;
  std::vector<std::string> rules{"overlap"}, contacts{"pair"};
  std::string integrator = "reference", out, boundaries, distribution = "flux";
  std::vector<double> angle_range;
};
}  // namespace

Subcommand add_table(CLI::App& app) {
  auto* table = app.add_subcommand("table", "sweep a parameter grid of impacts; writes CSV");
  auto o = std::make_shared<TableOptions>();
  auto& grid = o->grid;
  table->add_flag("--paper", o->paper, "the paper's grid (kappa, mu, e_n, angles, pair and wall); other lists override");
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
  table->add_option("--out", o->out, "output CSV")->required();
  table->add_option("--boundaries", o->boundaries, "also write regime boundaries and fractions to this CSV");
  return {table, [o, table](const Provenance& inv) {
            collision::TableGrid g = o->grid;
            std::vector<std::string> contacts = o->contacts;
            if (o->paper) {
              const auto p = collision::paper_grid();
              if (g.kappa.empty()) g.kappa = p.kappa;
              if (g.mu.empty()) g.mu = p.mu;
              if (g.e_n.empty()) g.e_n = p.e_n;
              if (g.angles_deg.empty() && o->angle_range.empty()) g.angles_deg = p.angles_deg;
              if (table->count("--contact") == 0) contacts = {"pair", "wall"};
            }
            if (!o->angle_range.empty())
              g.angles_deg = collision::angle_range(o->angle_range[0], o->angle_range[1], o->angle_range[2]);
            g.end_rules.clear();
            for (const auto& r : o->rules) g.end_rules.push_back(contact::end_rule_from_string(r));
            g.contacts.clear();
            for (const auto& c : contacts) g.contacts.push_back(contact::contact_kind_from_string(c));
            g.integrator.integrator = collision::integrator_from_string(o->integrator);
            g.distribution = collision::angle_distribution_from_string(o->distribution);
            return run_table(inv, g, o->out, o->boundaries);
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
    const bool same = fs::weakly_canonical(fs::absolute(out_path), ec) ==
                          fs::weakly_canonical(fs::absolute(boundaries_path), ec) ||
                      fs::equivalent(out_path, boundaries_path, ec);
    if (same) throw ParameterError("--boundaries", boundaries_path, "a file other than --out");
  }
  // Progress on stderr: a live counter on a terminal, a line per 10% otherwise.
  const bool tty = isatty(fileno(stderr));
  long last_decile = -1;
  const auto progress = [&](long done, long total) {
    const long decile = 10 * done / total;
    if (tty) {
      std::fprintf(stderr, "\rstickslip table: %ld/%ld series", done, total);
      if (done == total) std::fprintf(stderr, "\n");
    } else if (decile != last_decile) {
      std::fprintf(stderr, "stickslip table: %ld/%ld series\n", done, total);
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
  std::fprintf(stderr, "stickslip table: %zu rows, %ld impacts in %.2f s -> %s\n", table.rows.size(), table.impacts,
               table.wall_seconds, out_path.c_str());
  return 0;
}

}  // namespace stickslip::app
