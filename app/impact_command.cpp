#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "app/impact_request.hpp"
#include "stickslip/version.hpp"

namespace stickslip::app {

namespace {

// Options of the LSD law, into the request's fields.
void add_law_options(CLI::App* cmd, ImpactRequest& r) {
  auto& law = r.law;
  cmd->add_option("--kappa", law.kappa, "k_t/k_n")->capture_default_str();
  cmd->add_option("--mu", law.mu, "Coulomb friction coefficient")->capture_default_str();
  cmd->add_option("--en", law.e_n, "target normal restitution e_n (calibrates gamma_n per contact m_eff)")
      ->capture_default_str();
  cmd->add_option("--gamma-n", r.gamma_n, "normal damping per unit effective mass (LAMMPS convention; overrides --en)");
  cmd->add_option("--gamma-t-ratio", law.gamma_t_ratio, "gamma_t/gamma_n")->capture_default_str();
  cmd->add_option("--end", r.end_rule, "contact-end rule: overlap | force")->capture_default_str();
  cmd->add_option("--kn", law.k_n, "normal stiffness k_n [m g/d]")->capture_default_str();
}

}  // namespace

Subcommand add_impact(CLI::App& app) {
  auto* impact = app.add_subcommand("impact", "one binary impact; prints a JSON object");
  auto o = std::make_shared<ImpactRequest>();
  add_law_options(impact, *o);
  impact->add_option("--angle", o->setup.angle_deg, "impact angle gamma in degrees, 0 = head-on")
      ->capture_default_str();
  impact->add_option("--contact", o->contact, "pair | wall")->capture_default_str();
  impact->add_option("--speed", o->setup.speed, "pre-collision contact-point speed |G|")->capture_default_str();
  impact->add_option("--integrator", o->integrator, "reference | cvode | cvode-adams | cvode-bdf | verlet")
      ->capture_default_str();
  impact->add_option("--steps-per-tc", o->settings.steps_per_tc, "verlet: dt = t_c/N")->capture_default_str();
  impact->add_option("--phase", o->settings.phase, "verlet: first touch at this fraction of a step")
      ->capture_default_str();
  impact->add_option("--rtol", o->settings.rtol, "cvode relative tolerance")->capture_default_str();
  impact->add_option("--spin-i", o->spin_i, "initial spin of i (3 numbers)")->expected(3);
  impact->add_option("--spin-j", o->spin_j, "initial spin of j (3 numbers)")->expected(3);
  return {impact, [o](const Provenance& inv) { return run_impact(inv, *o); }};
}

int run_impact(const Provenance& inv, const ImpactRequest& request) {
  std::cout << impact_json(request, inv).dump(2) << '\n';
  return 0;
}

int run_default(const Provenance& inv) {
  using namespace collision;
  fmt::print("# stickslip {} — default job: one pair impact per row, reference integrator (exact to ~1e-12)\n",
             inv.version);
  fmt::print("# command: {}\n", inv.command_line);
  fmt::print("# mu = 0.5, e_n target = 0.95, overlap end rule, gamma_t = 0, solid spheres, frozen normal\n");
  fmt::print("# {:>8} {:>9} {:>10} {:>10} {:>10} {:>8}  {}\n", "kappa", "angle", "e_n", "beta", "walton", "slide",
             "regime");
  for (double kappa : {2.0 / 7.0, 0.75}) {
    for (double angle : {1.0, 5.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 89.0}) {
      ImpactSetup s;
      s.law.kappa = kappa;
      s.law.mu = 0.5;
      s.law.e_n = 0.95;
      s.angle_deg = angle;
      IntegratorSettings is;
      is.integrator = Integrator::reference;
      const auto r = solve_impact(s, is);
      const std::string walton =
          r.regime == Regime::gross_sliding ? fmt::format("{:10.6f}", walton_beta(0.5, 0.95, angle)) : "         -";
      fmt::print("  {:8.5f} {:9.3f} {:10.6f} {:10.6f} {} {:8.4f}  {}\n", kappa, angle, r.e_n, r.beta, walton,
                 r.sliding_fraction, to_string(r.regime));
    }
  }
  fmt::print(
      "# next: stickslip impact --help | stickslip table --paper --out beta.csv | "
      "stickslip bed --out runs/paper (the paper's vibrated bed, ~30 s) | stickslip precision\n");
  return 0;
}

}  // namespace stickslip::app
