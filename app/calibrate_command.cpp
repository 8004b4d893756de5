// `stickslip calibrate`: LSD parameters from measured restitution against impact angle (README
// "stickslip calibrate", docs/calibration.md). Everything is checked before the fit runs; the outputs
// are written into a staging directory and put in place at the end (nothing written on a refusal):
// DIR/calibration.json, fit.csv (the fitted model on a fine angle grid), fit.png, law.json (a bed
// scene with the fitted law) and lammps.in (the LAMMPS lines of the law).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/commands.hpp"
#include "collision/calibration/calibration.hpp"
#include "common/atomic_file.hpp"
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

double parse_number(const std::string& option, const std::string& text) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size()) throw ParameterError(option, text.empty() ? "\"\"" : text, "a number");
  return v;
}

// "--fix e_n=0.98,gamma_t_ratio=0" and "--bounds kappa=0.5:1,mu=0:1".
void parse_assignments(const std::string& option, const std::string& text,
                       const std::function<void(LsdParameter, const std::string&)>& set) {
  if (text.empty()) return;
  for (const auto& item : split(text, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) throw ParameterError(option, item, "NAME=VALUE, comma separated");
    set(lsd_parameter_from_string(item.substr(0, eq), option), item.substr(eq + 1));
  }
}

CalibrationOptions resolve(const CalibrateOptions& o, const RestitutionData& data) {
  CalibrationOptions c;
  c.contact = contact::contact_kind_from_string(o.contact);
  if (o.fit.empty()) throw ParameterError("--fit", "\"\"", "a comma-separated list of kappa, mu, gamma_t_ratio, e_n");
  for (const auto& name : split(o.fit, ',')) c.fit.push_back(lsd_parameter_from_string(name, "--fit"));
  parse_assignments("--fix", o.fix, [&](LsdParameter p, const std::string& v) {
    const std::string option = "--fix " + std::string(to_string(p));
    if (c.fixed[static_cast<std::size_t>(p)]) throw ParameterError(option, v, "each parameter once");
    c.fixed[static_cast<std::size_t>(p)] = parse_number(option, v);
  });
  parse_assignments("--bounds", o.bounds, [&](LsdParameter p, const std::string& v) {
    const std::string option = "--bounds " + std::string(to_string(p));
    const auto colon = v.find(':');
    if (colon == std::string::npos) throw ParameterError(option, v, "LOWER:UPPER");
    c.bounds[static_cast<std::size_t>(p)] = {parse_number(option + " lower", v.substr(0, colon)),
                                             parse_number(option + " upper", v.substr(colon + 1))};
  });
  c.grid_points = o.grid;
  c.max_local_fits = o.starts;
  DtSearchOptions dt;
  dt.tolerance = o.dt_tolerance;
  dt.max_steps_per_tc = o.max_steps_per_tc;
  dt.min_angle_deg = *std::min_element(data.angle_deg.begin(), data.angle_deg.end());
  dt.max_angle_deg = *std::max_element(data.angle_deg.begin(), data.angle_deg.end());
  c.time_step = dt;
  return c;
}

std::vector<contact::EndRule> end_rules(const std::string& end) {
  if (end == "both") return {contact::EndRule::overlap, contact::EndRule::force};
  try {
    return {contact::end_rule_from_string(end)};
  } catch (const ParameterError&) {
    throw ParameterError("--end", end, "overlap | force | both");
  }
}

void require_scale(const char* option, double v) {
  if (!(std::isfinite(v) && v > 0)) throw ParameterError(option, v, "finite, > 0");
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
  if (::access(ancestor.c_str(), W_OK | X_OK) != 0) throw ParameterError("--out", out, "a directory in a writable directory");
  return dir;
}

nlohmann::json provenance_json(const Provenance& inv, const CalibrateOptions& o) {
  return {{"code_version", inv.version}, {"command", inv.command_line}, {"data_file", o.data}};
}

// The fitted model (and Walton's) on 0.25° … 89.75° every 0.25°.
std::string fit_csv(const CalibrationResult& r, const Provenance& inv) {
  std::vector<double> angles;
  for (int i = 1; i < 360; ++i) angles.push_back(0.25 * i);
  const auto lsd = lsd_model(r.law, r.options.contact, angles);
  std::ostringstream o;
  o.precision(10);
  o << "# stickslip calibration: the fitted LSD law and Walton's model against impact angle\n"
    << "# code_version: " << inv.version << "\n# command: " << inv.command_line << "\n"
    << "# integrator: reference (event-located closed-form pieces; error ~1e-12 in beta)\n"
    << "# law: kappa = " << r.law.kappa << ", mu = " << r.law.mu << ", gamma_t_ratio = " << r.law.gamma_t_ratio
    << ", e_n = " << r.law.e_n << ", end_rule = " << contact::to_string(r.law.end_rule)
    << ", contact = " << contact::to_string(r.options.contact) << "\n";
  if (r.walton)
    o << "# walton: e_n = " << r.walton->parameters.e_n << ", mu = " << r.walton->parameters.mu
      << ", beta0 = " << r.walton->parameters.beta0 << "\n";
  o << "# e_t = (1 - Ihat beta)/(1 + Ihat), Ihat = 2/5: tangential restitution of the centre, no spin before\n"
    << "angle_deg,e_n,beta,e_t,regime,walton_e_n,walton_beta,walton_e_t\n";
  for (const auto& p : lsd) {
    o << p.angle_deg << ',' << p.e_n << ',' << p.beta << ',' << p.e_t << ',' << to_string(p.regime);
    if (r.walton) {
      const auto w = walton_model(r.walton->parameters, p.angle_deg);
      o << ',' << w.e_n << ',' << w.beta << ',' << w.e_t << '\n';
    } else {
      o << ",,,\n";
    }
  }
  return o.str();
}

std::string lammps_text(const CalibrationResult& r, const Provenance& inv) {
  std::ostringstream o;
  o << "# stickslip calibration: the fitted law as LAMMPS gran/hooke/history (k_n = " << r.law.k_n
    << ", m = " << r.law.mass << ", d = " << r.law.diameter << ")\n"
    << "# code_version: " << inv.version << "\n# command: " << inv.command_line << "\n"
    << "# pair gamma_n is per unit m_eff = m/2 and the wall's per unit m_eff = m: both give e_n = " << r.law.e_n
    << " (overlap rule)\n";
  for (const auto& l : lammps_lines(r.law)) o << l << '\n';
  return o.str();
}

void print_summary(const CalibrationResult& r, const fs::path& dir) {
  std::printf("stickslip calibrate: %s, %s end rule, chi2/dof = %.4g (%d dof)%s\n", contact::to_string(r.options.contact).data(),
              contact::to_string(r.law.end_rule).data(), r.lsd.chi2_per_dof, r.lsd.dof,
              r.errors_from_residuals ? ", errors estimated from the residuals" : "");
  for (const auto& p : r.lsd.parameters)
    std::printf("  %-14s %.6g +- %.2g%s\n", p.name.c_str(), p.value, p.stderr_, p.at_bound ? "  (at a bound)" : "");
  std::printf("  local minima: %zu\n", r.minima.size());
  if (r.walton) std::printf("  walton: chi2/dof = %.4g\n", r.walton->summary.chi2_per_dof);
  if (r.time_step)
    std::printf("  time step: %s\n", r.time_step->reached
                                         ? ("N >= " + ParameterError::format(r.time_step->steps_per_tc) + " steps per t_c").c_str()
                                         : "tolerance not met on the ladder");
  std::printf("  fit: %zu impacts in %.2f s; time step: %.2f s -> %s\n", static_cast<std::size_t>(r.impacts), r.wall_seconds,
              r.time_step ? r.time_step->wall_seconds : 0.0, dir.c_str());
}

}  // namespace

Subcommand add_calibrate(CLI::App& app) {
  auto* cmd = app.add_subcommand("calibrate", "fit LSD parameters to measured restitution against impact angle");
  auto o = std::make_shared<CalibrateOptions>();
  cmd->add_option("--data", o->data, "CSV: # comments, header angle[,beta][,e_t][,e_n] with optional *_err")->required();
  cmd->add_option("--contact", o->contact, "wall | pair")->capture_default_str();
  cmd->add_option("--fit", o->fit, "fitted parameters: comma list of kappa, mu, gamma_t_ratio, e_n")->required();
  cmd->add_option("--fix", o->fix, "fixed parameters: NAME=VALUE,... (gamma_t_ratio defaults to 0)");
  cmd->add_option("--bounds", o->bounds, "search ranges of fitted parameters: NAME=LOW:HIGH,...");
  cmd->add_option("--end", o->end, "contact-end rule: overlap | force | both")->capture_default_str();
  cmd->add_option("--dt-tolerance", o->dt_tolerance, "time step: |beta - beta_ref|, |e_n - e_n,ref| allowed")
      ->capture_default_str();
  cmd->add_option("--max-steps-per-tc", o->max_steps_per_tc, "time step: finest N = t_c/dt tried")->capture_default_str();
  cmd->add_option("--kn", o->k_n, "k_n of law.json and the LAMMPS lines")->capture_default_str();
  cmd->add_option("--mass", o->mass, "particle mass m of law.json and the LAMMPS lines")->capture_default_str();
  cmd->add_option("--diameter", o->diameter, "particle diameter d of law.json and the LAMMPS lines")->capture_default_str();
  cmd->add_option("--grid", o->grid, "global start: grid points over the fitted parameters")->capture_default_str();
  cmd->add_option("--starts", o->starts, "local fits from the best grid minima")->capture_default_str();
  cmd->add_option("--out", o->out, "output directory")->required();
  cmd->add_flag("--no-plots,--no-plot", o->no_plots, "skip fit.png (needs python3-matplotlib)");
  return {cmd, [o](const Provenance& inv) { return run_calibrate(inv, *o); }};
}

int run_calibrate(const Provenance& inv, const CalibrateOptions& o) {
  // Everything checked before the fit: the data, the options under every end rule, the destination.
  const auto rules = end_rules(o.end);
  require_scale("--kn", o.k_n);
  require_scale("--mass", o.mass);
  require_scale("--diameter", o.diameter);
  const fs::path dir = output_directory(o.out);
  const auto data = read_restitution_csv_file(o.data, "--data");
  std::vector<CalibrationOptions> per_rule;
  for (auto rule : rules) {
    per_rule.push_back(resolve(o, data));
    per_rule.back().end_rule = rule;
    validate(data, per_rule.back());
  }
  std::vector<CalibrationResult> results;
  for (const auto& c : per_rule) {
    auto c_no_dt = c;
    c_no_dt.time_step.reset();  // only for the chosen rule, below
    results.push_back(calibrate(data, c_no_dt));
  }
  std::size_t best = 0;
  for (std::size_t i = 1; i < results.size(); ++i)
    if (results[i].lsd.chi2 < results[best].lsd.chi2) best = i;
  CalibrationResult r = std::move(results[best]);
  r.law.k_n = o.k_n;
  r.law.mass = o.mass;
  r.law.diameter = o.diameter;
  r.options.time_step = per_rule[best].time_step;
  r.time_step = required_steps_per_tc(r.law, r.options.contact, *r.options.time_step);

  nlohmann::json j = to_json(r);
  j["kind"] = "stickslip calibration";
  j.update(provenance_json(inv, o));
  if (rules.size() > 1) {
    nlohmann::json cmp = nlohmann::json::array();
    for (std::size_t i = 0; i < results.size(); ++i) {
      const auto& x = i == best ? r : results[i];
      nlohmann::json params = nlohmann::json::object();
      for (const auto& p : x.lsd.parameters) params[p.name] = p.value;
      cmp.push_back({{"end_rule", contact::to_string(x.law.end_rule)}, {"chi2", x.lsd.chi2},
                     {"chi2_per_dof", x.lsd.chi2_per_dof}, {"parameters", params}, {"chosen", i == best}});
    }
    j["end_rule_comparison"] = cmp;
  }
  nlohmann::json law = law_scene_json(r.law);
  law["provenance"] = provenance_json(inv, o);
  law["provenance"]["what"] = "the law fitted by stickslip calibrate; run it with stickslip bed --scene law.json";

  if (!dir.parent_path().empty()) fs::create_directories(dir.parent_path());
  const fs::path staged = files::make_staging_directory(dir);
  try {
    files::write_file_atomic(staged / "calibration.json", j.dump(2) + "\n");
    files::write_file_atomic(staged / "fit.csv", fit_csv(r, inv));
    files::write_file_atomic(staged / "law.json", law.dump(2) + "\n");
    files::write_file_atomic(staged / "lammps.in", lammps_text(r, inv));
    if (!o.no_plots)
      run_plot_script(STICKSLIP_SCRIPTS_DIR "/plot_calibration.py",
                      {(staged / "fit.csv").string(), (staged / "calibration.json").string(), (staged / "fit.png").string()},
                      "stickslip calibrate");
    files::commit_directory(staged, dir);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(staged, ec);
    throw;
  }
  print_summary(r, dir);
  return 0;
}

}  // namespace stickslip::app
