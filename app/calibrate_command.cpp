// `stickslip calibrate`: LSD parameters from measured restitution against impact angle (README
// "stickslip calibrate", docs/calibration.md). Everything is checked before the fit runs; the outputs
// are written into a staging directory and put in place at the end (nothing written on a refusal):
// DIR/calibration.json, fit.csv (the fitted model on a fine angle grid), fit.png, law.json (a bed
// scene with the fitted law) and lammps.in (the LAMMPS lines of the law).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/calibrate_request.hpp"
#include "app/commands.hpp"
#include "collision/calibration/calibration.hpp"
#include "common/atomic_file.hpp"
#include "common/number_text.hpp"
#include "common/plot.hpp"

namespace stickslip::app {

namespace {

namespace fs = std::filesystem;
using namespace collision;

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep)) out.push_back(item);
  return out;
}

// A number as written: 1e-400 and 1e400 are refused as underflowing or overflowing (common/number_text.hpp).
double parse_number(const std::string& option, const std::string& text) {
  const std::optional<double> v = whole_number(text);
  if (!v) throw ParameterError(option, text.empty() ? "\"\"" : text, "a number");
  require_representable(option, text, *v);
  return *v;
}

// "--fix e_n=0.98,gamma_t_ratio=0" and "--bounds kappa=0.5:1,mu=0:1": NAME=VALUE items (the names are
// checked by plan_of).
std::vector<std::pair<std::string, std::string>> assignments(const std::string& option, const std::string& text) {
  std::vector<std::pair<std::string, std::string>> out;
  if (text.empty()) return out;
  for (const auto& item : split(text, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) throw ParameterError(option, item, "NAME=VALUE, comma separated");
    out.emplace_back(item.substr(0, eq), item.substr(eq + 1));
  }
  return out;
}

// The command line's texts into the request the Python module fills from its arguments.
CalibrateRequest request_of(const CalibrateOptions& o) {
  CalibrateRequest r;
  r.data_file = o.data;
  r.contact = o.contact;
  r.end = o.end;
  if (!o.fit.empty()) r.fit = split(o.fit, ',');
  for (const auto& [name, value] : assignments("--fix", o.fix))
    r.fix.emplace_back(name, parse_number("--fix " + name, value));
  for (const auto& [name, value] : assignments("--bounds", o.bounds)) {
    const std::string option = "--bounds " + name;
    const auto colon = value.find(':');
    if (colon == std::string::npos) throw ParameterError(option, value, "LOWER:UPPER");
    r.bounds.emplace_back(name, Bounds{parse_number(option + " lower", value.substr(0, colon)),
                                       parse_number(option + " upper", value.substr(colon + 1))});
  }
  r.dt_tolerance = o.dt_tolerance;
  r.max_steps_per_tc = o.max_steps_per_tc;
  r.k_n = o.k_n;
  r.mass = o.mass;
  r.diameter = o.diameter;
  r.grid = o.grid;
  r.starts = o.starts;
  return r;
}

// --out: a new directory, or one a previous calibration wrote (it is replaced whole).
fs::path output_directory(const std::string& out) {
  if (out.empty()) throw ParameterError("--out", "\"\"", "a directory");
  fs::path dir = fs::path(out).lexically_normal();
  if (dir.filename().empty()) dir = dir.parent_path();
  if (dir.empty() || dir.filename() == "." || dir.filename() == "..")
    throw ParameterError("--out", out, "a directory name (not . or ..): the directory is replaced whole");
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw ParameterError("--out", out, "a directory (this is a file)");
    if (!fs::is_empty(dir, ec) && !fs::exists(dir / "calibration.json", ec))
      throw ParameterError("--out", out, "a new or empty directory, or the output of an earlier calibration");
  }
  // Missing parents are made at the end, after the fit (nothing is written on a refusal); the nearest
  // existing ancestor must be a writable directory.
  fs::path ancestor = dir.parent_path().empty() ? fs::path(".") : dir.parent_path();
  while (!fs::exists(ancestor, ec) && ancestor.has_parent_path() && ancestor != ancestor.parent_path())
    ancestor = ancestor.parent_path();
  if (!fs::exists(ancestor, ec)) ancestor = ".";
  if (!fs::is_directory(ancestor, ec)) throw ParameterError("--out", out, "a path whose existing part is a directory");
  if (::access(ancestor.c_str(), W_OK | X_OK) != 0)
    throw ParameterError("--out", out, "a directory in a writable directory");
  return dir;
}

void print_summary(const CalibrationResult& r, const fs::path& dir) {
  fmt::print("stickslip calibrate: {}, {} end rule, chi2/dof = {:.4g} ({} dof){}\n",
             contact::to_string(r.options.contact), contact::to_string(r.law.end_rule), r.lsd.chi2_per_dof, r.lsd.dof,
             r.errors_from_residuals ? ", errors estimated from the residuals" : "");
  for (const auto& p : r.lsd.parameters)
    fmt::print("  {:<14} {:.6g} +- {:.2g}{}\n", p.name, p.value, p.stderr_, p.at_bound ? "  (at a bound)" : "");
  fmt::print("  local minima: {}\n", r.minima.size());
  if (r.walton) fmt::print("  walton: chi2/dof = {:.4g}\n", r.walton->summary.chi2_per_dof);
  if (r.time_step)
    fmt::print("  time step: {}\n", r.time_step->reached
                                        ? "N >= " + ParameterError::format(r.time_step->steps_per_tc) + " steps per t_c"
                                        : std::string("tolerance not met on the ladder"));
  fmt::print("  fit: {} impacts in {:.2f} s; time step: {:.2f} s -> {}\n", static_cast<std::size_t>(r.impacts),
             r.wall_seconds, r.time_step ? r.time_step->wall_seconds : 0.0, dir.string());
}

}  // namespace

Subcommand add_calibrate(CLI::App& app) {
  auto* cmd = app.add_subcommand("calibrate", "fit LSD parameters to measured restitution against impact angle");
  auto o = std::make_shared<CalibrateOptions>();
  cmd->add_option("--data", o->data, "CSV: # comments, header angle[,beta][,e_t][,e_n] with optional *_err")
      ->required();
  cmd->add_option("--contact", o->contact, "wall | pair")->capture_default_str();
  cmd->add_option("--fit", o->fit, "fitted parameters: comma list of kappa, mu, gamma_t_ratio, e_n")->required();
  cmd->add_option("--fix", o->fix, "fixed parameters: NAME=VALUE,... (gamma_t_ratio defaults to 0)");
  cmd->add_option("--bounds", o->bounds, "search ranges of fitted parameters: NAME=LOW:HIGH,...");
  cmd->add_option("--end", o->end, "contact-end rule: overlap | force | both")->capture_default_str();
  cmd->add_option("--dt-tolerance", o->dt_tolerance, "time step: |beta - beta_ref|, |e_n - e_n,ref| allowed")
      ->capture_default_str();
  cmd->add_option("--max-steps-per-tc", o->max_steps_per_tc, "time step: finest N = t_c/dt tried")
      ->capture_default_str();
  cmd->add_option("--kn", o->k_n, "k_n of law.json and the LAMMPS lines")->capture_default_str();
  cmd->add_option("--mass", o->mass, "particle mass m of law.json and the LAMMPS lines")->capture_default_str();
  cmd->add_option("--diameter", o->diameter, "particle diameter d of law.json and the LAMMPS lines")
      ->capture_default_str();
  cmd->add_option("--grid", o->grid, "global start: grid points over the fitted parameters")->capture_default_str();
  cmd->add_option("--starts", o->starts, "local fits from the best grid minima")->capture_default_str();
  cmd->add_option("--out", o->out, "output directory")->required();
  cmd->add_flag("--no-plots,--no-plot", o->no_plots, "skip fit.png (needs python3-matplotlib)");
  return {cmd, [o](const Provenance& inv) { return run_calibrate(inv, *o); }};
}

int run_calibrate(const Provenance& inv, const CalibrateOptions& o) {
  // Everything checked before the fit: the options, the data under every end rule, the destination.
  const CalibrateRequest request = request_of(o);
  const CalibrationPlan plan = plan_of(request);
  const fs::path dir = output_directory(o.out);
  const CalibrationOutput out = run_calibration(request, plan, inv);

  if (!dir.parent_path().empty()) fs::create_directories(dir.parent_path());
  const fs::path staged = files::make_staging_directory(dir);
  try {
    files::write_file_atomic(staged / "calibration.json", out.calibration.dump(2) + "\n");
    files::write_file_atomic(staged / "fit.csv", out.fit_csv);
    files::write_file_atomic(staged / "law.json", out.law.dump(2) + "\n");
    files::write_file_atomic(staged / "lammps.in", out.lammps);
    if (!o.no_plots)
      run_plot_script(
          STICKSLIP_SCRIPTS_DIR "/plot_calibration.py",
          {(staged / "fit.csv").string(), (staged / "calibration.json").string(), (staged / "fit.png").string()},
          "stickslip calibrate");
    files::commit_directory(staged, dir);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(staged, ec);
    throw;
  }
  print_summary(out.result, dir);
  return 0;
}

}  // namespace stickslip::app
