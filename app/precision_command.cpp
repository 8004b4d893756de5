// `stickslip precision`: error against wall time per impact for verlet (N = 10 … 1e5 steps per t_c,
// averaged over first-touch phases) and cvode (Adams, BDF; rtol 1e-3 … 1e-12), on hard cases,
// against the reference solver.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <vector>

#include "app/commands.hpp"
#include "common/atomic_file.hpp"
#include "common/csv.hpp"
#include "common/plot.hpp"

namespace stickslip::app {

namespace {
using namespace collision;

struct Case {
  std::string name;
  ImpactSetup setup;
};

ImpactSetup make(double kappa, double mu, double angle) {
  ImpactSetup s;
  s.law.kappa = kappa;
  s.law.mu = mu;
  s.law.e_n = 0.95;
  s.angle_deg = angle;
  return s;
}

// Lower edge of the gross-sliding branch of (κ, μ), by bisection on the reference regime.
double gross_sliding_onset(double kappa, double mu) {
  double lo = 1, hi = 89.9;
  auto gross = [&](double a) { return solve_impact(make(kappa, mu, a), {}).regime == Regime::gross_sliding; };
  if (gross(lo) || !gross(hi)) return 60.0;
  while (hi - lo > 1e-10) {
    const double mid = 0.5 * (lo + hi);
    (gross(mid) ? hi : lo) = mid;
  }
  return hi;
}

struct Point {
  std::string case_name, integrator;
  double setting;  // steps per t_c or rtol
  double beta_err_mean, beta_err_max, en_err_mean, beta_mean_err, seconds_per_impact, rhs_per_impact;
};

Point measure(const Case& c, const ImpactResult& ref, IntegratorSettings is, int phases, double setting) {
  Point p{c.name, std::string(to_string(is.integrator)), setting, 0, 0, 0, 0, 0, 0};
  double beta_sum = 0;
  long impacts = 0, rhs = 0;
  const auto t0 = std::chrono::steady_clock::now();
  double elapsed = 0;
  int rounds = 0;
  do {  // repeat until the timing is ≥ 50 ms
    for (int k = 0; k < phases; ++k) {
      is.phase = (k + 0.5) / phases;
      const auto r = solve_impact(c.setup, is);
      if (rounds == 0) {
        const double db = std::abs(r.beta - ref.beta);
        p.beta_err_mean += db / phases;
        p.beta_err_max = std::max(p.beta_err_max, db);
        p.en_err_mean += std::abs(r.e_n - ref.e_n) / phases;
        beta_sum += r.beta;
      }
      ++impacts;
      rhs += r.rhs_evaluations;
    }
    ++rounds;
    elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  } while (elapsed < 0.05);
  p.beta_mean_err = std::abs(beta_sum / phases - ref.beta);
  p.seconds_per_impact = elapsed / impacts;
  p.rhs_per_impact = static_cast<double>(rhs) / impacts;
  return p;
}
}  // namespace

Subcommand add_precision(CLI::App& app) {
  struct Options {
    std::string out = "bench/precision";
    bool no_plots = false;
  };
  auto* precision = app.add_subcommand("precision", "error against run time of verlet and cvode on hard cases");
  auto o = std::make_shared<Options>();
  precision->add_option("--out", o->out, "output directory")->capture_default_str();
  precision->add_flag("--no-plots,--no-plot", o->no_plots, "skip the PNG (needs python3-matplotlib)");
  return {precision, [o](const Provenance& inv) { return run_precision(inv, o->out, !o->no_plots); }};
}

int run_precision(const Provenance& inv, const std::string& out_dir, bool plot) {
  // The destination is checked before the (minutes long) measurement.
  if (out_dir.empty()) throw ParameterError("--out", "\"\"", "a directory");
  std::error_code ec;
  if (std::filesystem::exists(out_dir, ec) && !std::filesystem::is_directory(out_dir, ec))
    throw ParameterError("--out", out_dir, "a directory (this is a file)");
  require_creatable_directory("--out", out_dir);
  std::filesystem::create_directories(out_dir);
  require_writable_file("--out", std::filesystem::path(out_dir) / "precision.csv");
  const double onset = gross_sliding_onset(2.0 / 7.0, 0.5);
  const std::vector<Case> cases{{"kappa0.75_mu10_gamma1", make(0.75, 10, 1)},
                                {"kappa2/7_mu0.5_gamma_onset_of_gross_sliding", make(2.0 / 7.0, 0.5, onset)},
                                {"kappa2/7_mu0.5_gamma89", make(2.0 / 7.0, 0.5, 89)}};
  std::vector<Point> points;
  const int phases = 16;
  for (const auto& c : cases) {
    const auto ref = solve_impact(c.setup, {});
    fmt::print(stderr, "precision: {} (gamma = {:.9f} deg, beta_ref = {:.12f})\n", c.name, c.setup.angle_deg, ref.beta);
    for (double n : {10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1e3, 2e3, 5e3, 1e4, 2e4, 5e4, 1e5}) {
      IntegratorSettings is;
      is.integrator = Integrator::verlet;
      is.steps_per_tc = n;
      points.push_back(measure(c, ref, is, phases, n));
    }
    for (auto integ : {Integrator::cvode_adams, Integrator::cvode_bdf})
      for (int e = 3; e <= 12; ++e) {
        IntegratorSettings is;
        is.integrator = integ;
        is.rtol = std::pow(10.0, -e);
        points.push_back(measure(c, ref, is, 1, is.rtol));
      }
  }
  const auto csv_path = std::filesystem::path(out_dir) / "precision.csv";
  // precision.csv's columns: the case, the integrator and its setting, then the errors against the reference.
  using csv::general, csv::scientific;
  const csv::Columns<Point> columns{
      {"case", [](csv::Buffer& b, const Point& p) { csv::text(b, p.case_name); }},
      {"integrator", [](csv::Buffer& b, const Point& p) { csv::text(b, p.integrator); }},
      {"setting", [](csv::Buffer& b, const Point& p) { general(b, p.setting, 6); }},
      {"beta_err_mean", [](csv::Buffer& b, const Point& p) { scientific(b, p.beta_err_mean, 4); }},
      {"beta_err_max", [](csv::Buffer& b, const Point& p) { scientific(b, p.beta_err_max, 4); }},
      {"beta_phase_mean_err", [](csv::Buffer& b, const Point& p) { scientific(b, p.beta_mean_err, 4); }},
      {"e_n_err_mean", [](csv::Buffer& b, const Point& p) { scientific(b, p.en_err_mean, 4); }},
      {"seconds_per_impact", [](csv::Buffer& b, const Point& p) { scientific(b, p.seconds_per_impact, 4); }},
      {"rhs_per_impact", [](csv::Buffer& b, const Point& p) { csv::fixed(b, p.rhs_per_impact, 1); }},
  };
  csv::Buffer o;
  fmt::format_to(std::back_inserter(o),
                 "# stickslip precision report\n# code_version: {}\n# command: {}\n"
                 "# reference: event-located closed-form solver (error ~1e-12); e_n target 0.95, overlap rule, pair, "
                 "gamma_t = 0\n"
                 "# verlet: errors over {} first-touch phases (mean, max) and of the phase-mean beta; cvode: one run\n"
                 "# seconds_per_impact: wall time on this machine (noisy, shared); rhs_per_impact: contact-law "
                 "evaluations\n",
                 inv.version, inv.command_line, phases);
  o.append(csv::header(columns));
  for (const auto& p : points) csv::append_row(o, columns, p);
  files::write_file_atomic(csv_path, fmt::to_string(o));
  fmt::print(stderr, "precision: wrote {}\n", csv_path.string());
  if (plot) {
    const auto png = std::filesystem::path(out_dir) / "precision.png";
    run_plot_script(STICKSLIP_SCRIPTS_DIR "/plot_precision.py", {csv_path.string(), png.string()},
                    "stickslip precision");
  }
  return 0;
}

}  // namespace stickslip::app
