// stickslip: LSD contact mechanics of granular spheres. Subcommands: impact, (table, bed later).
#include <CLI/CLI.hpp>
#include <iostream>
#include <sstream>

#include "app/commands.hpp"
#include "contact/lsd_parameters.hpp"
#include "stickslip/version.hpp"

namespace {

std::string join_command(int argc, char** argv) {
  std::ostringstream s;
  for (int i = 0; i < argc; ++i) {
    if (i) s << ' ';
    const std::string a = argv[i];
    if (a.find_first_of(" \t\"'$") != std::string::npos)
      s << '\'' << a << '\'';
    else
      s << a;
  }
  return s.str();
}

// Options of the LSD law shared by the subcommands.
struct LawOptions {
  stickslip::contact::LsdParameters law;
  std::string end_rule = "overlap";
  double gamma_n = -1.0;  // < 0: not given, use e_n

  void add(CLI::App* cmd) {
    cmd->add_option("--kappa", law.kappa, "k_t/k_n")->capture_default_str();
    cmd->add_option("--mu", law.mu, "Coulomb friction coefficient")->capture_default_str();
    cmd->add_option("--en", law.e_n, "target normal restitution e_n (calibrates gamma_n per contact m_eff)")
        ->capture_default_str();
    cmd->add_option("--gamma-n", gamma_n,
                    "normal damping per unit effective mass (LAMMPS convention; overrides --en)");
    cmd->add_option("--gamma-t-ratio", law.gamma_t_ratio, "gamma_t/gamma_n")->capture_default_str();
    cmd->add_option("--end", end_rule, "contact-end rule: overlap | force")->capture_default_str();
    cmd->add_option("--kn", law.k_n, "normal stiffness k_n [m g/d]")->capture_default_str();
  }
  stickslip::contact::LsdParameters resolve() const {
    auto p = law;
    p.end_rule = stickslip::contact::end_rule_from_string(end_rule);
    if (gamma_n >= 0.0) {
      p.damping_input = stickslip::contact::DampingInput::gamma_per_unit_mass;
      p.gamma_n = gamma_n;
    }
    return p;
  }
};

}  // namespace

int main(int argc, char** argv) {
  using namespace stickslip;
  CLI::App app{"stickslip — linear spring–dashpot contact mechanics of granular spheres.\n"
               "Without a subcommand: the default job (a small e_n, beta table for the paper's kappa)."};
  app.set_version_flag("--version", std::string(kVersion));
  const app::Invocation inv{join_command(argc, argv)};

  // impact
  auto* impact = app.add_subcommand("impact", "one binary impact; prints a JSON object");
  LawOptions impact_law;
  impact_law.add(impact);
  std::string contact_name = "pair", integrator_name = "reference";
  collision::ImpactSetup setup;
  collision::IntegratorSettings settings;
  impact->add_option("--angle", setup.angle_deg, "impact angle gamma in degrees, 0 = head-on")->capture_default_str();
  impact->add_option("--contact", contact_name, "pair | wall")->capture_default_str();
  impact->add_option("--speed", setup.speed, "pre-collision contact-point speed |G|")->capture_default_str();
  impact->add_option("--integrator", integrator_name, "reference | cvode | cvode-adams | cvode-bdf | verlet")
      ->capture_default_str();
  impact->add_option("--steps-per-tc", settings.steps_per_tc, "verlet: dt = t_c/N")->capture_default_str();
  impact->add_option("--phase", settings.phase, "verlet: first touch at this fraction of a step")->capture_default_str();
  impact->add_option("--rtol", settings.rtol, "cvode relative tolerance")->capture_default_str();
  std::vector<double> spin_i, spin_j;
  impact->add_option("--spin-i", spin_i, "initial spin of i (3 numbers)")->expected(3);
  impact->add_option("--spin-j", spin_j, "initial spin of j (3 numbers)")->expected(3);

  // table
  auto* table = app.add_subcommand("table", "sweep a parameter grid of impacts; writes CSV");
  collision::TableGrid grid;
  bool paper = false;
  std::vector<std::string> table_rules{"overlap"}, table_contacts{"pair"};
  std::string table_integrator = "reference", table_out, table_boundaries, distribution = "flux";
  std::vector<double> angle_range;
  table->add_flag("--paper", paper, "the paper's grid (kappa, mu, e_n, angles, pair and wall); other lists override");
  table->add_option("--kappa", grid.kappa, "list of k_t/k_n");
  table->add_option("--mu", grid.mu, "list of friction coefficients");
  table->add_option("--en", grid.e_n, "list of target e_n");
  table->add_option("--angles", grid.angles_deg, "list of impact angles in degrees");
  table->add_option("--angle-range", angle_range, "start stop step (degrees), instead of --angles")->expected(3);
  table->add_option("--end", table_rules, "list of end rules: overlap force")->capture_default_str();
  table->add_option("--contact", table_contacts, "list: pair wall")->capture_default_str();
  table->add_option("--integrator", table_integrator, "reference | cvode | cvode-adams | cvode-bdf | verlet")
      ->capture_default_str();
  table->add_option("--steps-per-tc", grid.integrator.steps_per_tc, "verlet: dt = t_c/N")->capture_default_str();
  table->add_option("--phases", grid.verlet_phases, "verlet: first-touch phases averaged")->capture_default_str();
  table->add_option("--rtol", grid.integrator.rtol, "cvode relative tolerance")->capture_default_str();
  table->add_option("--gamma-t-ratio", grid.gamma_t_ratio, "gamma_t/gamma_n")->capture_default_str();
  table->add_option("--refine-step", grid.refine_step_deg, "angle step near regime boundaries (0: none)")
      ->capture_default_str();
  table->add_option("--refine-window", grid.refine_window_deg, "half-width of the refined window")->capture_default_str();
  table->add_option("--distribution", distribution, "impact-angle distribution for regime fractions: flux | uniform")
      ->capture_default_str();
  table->add_option("--out", table_out, "output CSV")->required();
  table->add_option("--boundaries", table_boundaries, "also write regime boundaries and fractions to this CSV");

  // precision
  auto* precision = app.add_subcommand("precision", "error against run time of verlet and cvode on hard cases");
  std::string precision_out = "bench/precision";
  bool no_plot = false;
  precision->add_option("--out", precision_out, "output directory")->capture_default_str();
  precision->add_flag("--no-plot", no_plot, "skip the PNG (needs python3-matplotlib)");

  // ---- bed (issue 4: bulk/) ----
  auto* bed = app.add_subcommand("bed", "vibrated-bed DEM (bulk/README.md): writes DIR/summary.json, profiles.csv, "
                                        "contacts.csv and PNG plots");
  app::BedOptions bed_options;
  bed->add_option("--scene", bed_options.scene_file, "scene file (JSON); default: the built-in paper scene "
                                                      "(= bulk/scenes/default.json)");
  bed->add_option("--out", bed_options.out_dir, "output directory (default bed_out, or the --restart directory)");
  bed->add_option("--time", bed_options.time, "total simulated time; scales every stage of the plan");
  bed->add_option("--set", bed_options.settings, "override a scene key: key=value (e.g. law.mu=10, stages.1.duration=5)");
  bed->add_option("--restart", bed_options.restart_dir, "continue from DIR/checkpoint.bin (bitwise-identically)");
  bed->add_option("--stop-at", bed_options.stop_at, "checkpoint and stop at this simulated time");
  bed->add_option("--export-lammps", bed_options.export_lammps, "write the scene as a LAMMPS input deck FILE "
                                                                 "(+ FILE.data) and exit");
  bed->add_flag("--no-plots", bed_options.no_plots, "do not make the PNG plots");
  bed->add_flag("--quiet", bed_options.quiet, "no progress bar");
  bed->add_flag("--force", bed_options.force, "replace an existing --out directory of another run");
  // ---- end bed ----

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    if (impact->parsed()) {
      setup.law = impact_law.resolve();
      setup.contact = contact::contact_kind_from_string(contact_name);
      settings.integrator = collision::integrator_from_string(integrator_name);
      if (!spin_i.empty()) setup.spin_i = {spin_i[0], spin_i[1], spin_i[2]};
      if (!spin_j.empty()) setup.spin_j = {spin_j[0], spin_j[1], spin_j[2]};
      return app::run_impact(inv, setup, settings);
    }
    if (table->parsed()) {
      if (paper) {
        const auto p = collision::paper_grid();
        if (grid.kappa.empty()) grid.kappa = p.kappa;
        if (grid.mu.empty()) grid.mu = p.mu;
        if (grid.e_n.empty()) grid.e_n = p.e_n;
        if (grid.angles_deg.empty() && angle_range.empty()) grid.angles_deg = p.angles_deg;
        if (table->count("--contact") == 0) table_contacts = {"pair", "wall"};
      }
      if (!angle_range.empty()) {
        if (!(angle_range[2] > 0) || !(angle_range[1] >= angle_range[0]))
          throw contact::ParameterError("angle_range", "start stop step", "step > 0, stop >= start");
        for (double a = angle_range[0]; a <= angle_range[1] + 1e-9; a += angle_range[2]) grid.angles_deg.push_back(a);
      }
      grid.end_rules.clear();
      for (const auto& r : table_rules) grid.end_rules.push_back(contact::end_rule_from_string(r));
      grid.contacts.clear();
      for (const auto& c : table_contacts) grid.contacts.push_back(contact::contact_kind_from_string(c));
      grid.integrator.integrator = collision::integrator_from_string(table_integrator);
      grid.distribution = collision::angle_distribution_from_string(distribution);
      return app::run_table(inv, grid, table_out, table_boundaries);
    }
    if (precision->parsed()) return app::run_precision(inv, precision_out, !no_plot);

    if (bed->parsed()) return app::run_bed(inv, bed_options);  // bed (issue 4)
    return app::run_default(inv);
  } catch (const contact::ParameterError& e) {
    std::cerr << "stickslip: error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "stickslip: error: " << e.what() << '\n';
    return 1;
  }
}
