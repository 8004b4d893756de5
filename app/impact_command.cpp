#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "collision/impact_json.hpp"
#include "stickslip/version.hpp"

namespace stickslip::app {

int run_impact(const Provenance& inv, const collision::ImpactSetup& setup, const collision::IntegratorSettings& settings) {
  const auto result = collision::solve_impact(setup, settings);
  nlohmann::json j = collision::to_json(result);
  j["code_version"] = inv.version;
  j["command"] = inv.command_line;
  std::cout << j.dump(2) << '\n';
  return 0;
}

int run_default(const Provenance& inv) {
  using namespace collision;
  std::printf("# stickslip %s — default job: one pair impact per row, reference integrator (exact to ~1e-12)\n", inv.version.c_str());
  std::printf("# command: %s\n", inv.command_line.c_str());
  std::printf("# mu = 0.5, e_n target = 0.95, overlap end rule, gamma_t = 0, solid spheres, frozen normal\n");
  std::printf("# %8s %9s %10s %10s %10s %8s  %s\n", "kappa", "angle", "e_n", "beta", "walton", "slide", "regime");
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
      char walton[32] = "         -";
      if (r.regime == Regime::gross_sliding) std::snprintf(walton, sizeof walton, "%10.6f", walton_beta(0.5, 0.95, angle));
      std::printf("  %8.5f %9.3f %10.6f %10.6f %s %8.4f  %s\n", kappa, angle, r.e_n, r.beta, walton,
                  r.sliding_fraction, std::string(to_string(r.regime)).c_str());
    }
  }
  std::printf("# next: stickslip impact --help | stickslip table --paper --out beta.csv | "
              "stickslip bed --out runs/paper (the paper's vibrated bed, ~30 s) | stickslip precision\n");
  return 0;
}

}  // namespace stickslip::app
