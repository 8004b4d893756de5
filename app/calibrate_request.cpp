// `stickslip calibrate`'s options into the fit and its outputs (calibrate_request.hpp).
#include "app/calibrate_request.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>

#include "common/csv.hpp"

namespace stickslip::app {

namespace {

using namespace collision;

std::vector<contact::EndRule> end_rules(const std::string& end) {
  if (end == "both") return {contact::EndRule::overlap, contact::EndRule::force};
  try {
    return {contact::end_rule_from_string(end)};
  } catch (const ParameterError&) {
    throw ParameterError("--end", end, "overlap | force | both");
  }
}

// The time step search integrates the fitted contact in the units of k_n, m and d: beyond 1e±100 the
// products it forms (the moment of inertia 0.4 m (d/2)², ω_0² = k_n/m) leave the doubles (--mass 1e-300
// ran for minutes, --diameter 1e-300 ended in a non-finite β).
void require_scale(const char* option, double v) {
  if (!(std::isfinite(v) && v >= 1e-100 && v <= 1e100)) throw ParameterError(option, v, "[1e-100, 1e100]");
}

RestitutionData data_of(const CalibrateRequest& r) {
  if (r.data && !r.data_file.empty())
    throw ParameterError("--data", r.data_file, "either a file or the measurements, not both");
  if (r.data) {
    validate(*r.data);
    return *r.data;
  }
  if (r.data_file.empty()) throw ParameterError("--data", "\"\"", "a CSV file of measured restitution");
  return read_restitution_csv_file(r.data_file, "--data");
}

CalibrationOptions resolve(const CalibrateRequest& r, const RestitutionData& data) {
  CalibrationOptions c;
  c.contact = contact::contact_kind_from_string(r.contact);
  if (r.fit.empty()) throw ParameterError("--fit", "\"\"", "a comma-separated list of kappa, mu, gamma_t_ratio, e_n");
  for (const auto& name : r.fit) c.fit.push_back(lsd_parameter_from_string(name, "--fit"));
  for (const auto& [name, value] : r.fix) {
    const LsdParameter p = lsd_parameter_from_string(name, "--fix");
    if (c.fixed[static_cast<std::size_t>(p)])
      throw ParameterError("--fix " + name, ParameterError::format(value), "each parameter once");
    c.fixed[static_cast<std::size_t>(p)] = value;
  }
  for (const auto& [name, b] : r.bounds)
    c.bounds[static_cast<std::size_t>(lsd_parameter_from_string(name, "--bounds"))] = b;
  c.grid_points = r.grid;
  c.max_local_fits = r.starts;
  DtSearchOptions dt;
  dt.tolerance = r.dt_tolerance;
  dt.max_steps_per_tc = r.max_steps_per_tc;
  dt.min_angle_deg = *std::min_element(data.angle_deg.begin(), data.angle_deg.end());
  dt.max_angle_deg = *std::max_element(data.angle_deg.begin(), data.angle_deg.end());
  c.time_step = dt;
  return c;
}

nlohmann::json provenance_json(const Provenance& inv, const CalibrateRequest& r) {
  return {{"code_version", inv.version},
          {"command", inv.command_line},
          {"data_file", r.data_file.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.data_file)}};
}

std::string fit_csv_text(const CalibrationResult& r, const FitCurve& curve, const Provenance& inv) {
  // fit.csv's columns: the fitted law at each angle, then Walton's model there (empty cells without it).
  struct Row {
    const collision::ModelPoint& lsd;
    const collision::ModelPoint* walton;
  };
  using csv::general;
  const csv::Columns<Row> columns{
      {"angle_deg", [](csv::Buffer& b, const Row& w) { general(b, w.lsd.angle_deg, 10); }},
      {"e_n", [](csv::Buffer& b, const Row& w) { general(b, w.lsd.e_n, 10); }},
      {"beta", [](csv::Buffer& b, const Row& w) { general(b, w.lsd.beta, 10); }},
      {"e_t", [](csv::Buffer& b, const Row& w) { general(b, w.lsd.e_t, 10); }},
      {"regime", [](csv::Buffer& b, const Row& w) { csv::text(b, to_string(w.lsd.regime)); }},
      {"walton_e_n",
       [](csv::Buffer& b, const Row& w) {
         if (w.walton) general(b, w.walton->e_n, 10);
       }},
      {"walton_beta",
       [](csv::Buffer& b, const Row& w) {
         if (w.walton) general(b, w.walton->beta, 10);
       }},
      {"walton_e_t",
       [](csv::Buffer& b, const Row& w) {
         if (w.walton) general(b, w.walton->e_t, 10);
       }},
  };
  csv::Buffer o;
  auto out = std::back_inserter(o);
  fmt::format_to(out,
                 "# stickslip calibration: the fitted LSD law and Walton's model against impact angle\n"
                 "# code_version: {}\n# command: {}\n"
                 "# integrator: reference (event-located closed-form pieces; error ~1e-12 in beta)\n"
                 "# law: kappa = {:.10g}, mu = {:.10g}, gamma_t_ratio = {:.10g}, e_n = {:.10g}, end_rule = {}, "
                 "contact = {}\n",
                 inv.version, inv.command_line, r.law.kappa, r.law.mu, r.law.gamma_t_ratio, r.law.e_n,
                 contact::to_string(r.law.end_rule), contact::to_string(r.options.contact));
  if (r.walton)
    fmt::format_to(out, "# walton: e_n = {:.10g}, mu = {:.10g}, beta0 = {:.10g}\n", r.walton->parameters.e_n,
                   r.walton->parameters.mu, r.walton->parameters.beta0);
  fmt::format_to(out,
                 "# e_t = (1 - Ihat beta)/(1 + Ihat), Ihat = 2/5: tangential restitution of the centre, no spin "
                 "before\n");
  o.append(csv::header(columns));
  for (std::size_t i = 0; i < curve.lsd.size(); ++i)
    csv::append_row(o, columns, Row{curve.lsd[i], curve.walton.empty() ? nullptr : &curve.walton[i]});
  return fmt::to_string(o);
}

std::string lammps_text(const CalibrationResult& r, const Provenance& inv) {
  std::string o = fmt::format(
      "# stickslip calibration: the fitted law as LAMMPS gran/hooke/history (k_n = {:g}, m = {:g}, d = {:g})\n"
      "# code_version: {}\n# command: {}\n"
      "# pair gamma_n is per unit m_eff = m/2 and the wall's per unit m_eff = m: both give e_n = {:g} (overlap rule)\n",
      r.law.k_n, r.law.mass, r.law.diameter, inv.version, inv.command_line, r.law.e_n);
  for (const auto& l : lammps_lines(r.law)) o += l + '\n';
  return o;
}

// With --end both: every rule's chi² and parameters, and which one was kept.
nlohmann::json end_rule_comparison(const std::vector<CalibrationResult>& results, std::size_t best,
                                   const CalibrationResult& chosen) {
  nlohmann::json cmp = nlohmann::json::array();
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& x = i == best ? chosen : results[i];
    nlohmann::json params = nlohmann::json::object();
    for (const auto& p : x.lsd.parameters) params[p.name] = p.value;
    cmp.push_back({{"end_rule", contact::to_string(x.law.end_rule)},
                   {"chi2", x.lsd.chi2},
                   {"chi2_per_dof", x.lsd.chi2_per_dof},
                   {"parameters", params},
                   {"chosen", i == best}});
  }
  return cmp;
}

}  // namespace

CalibrationPlan plan_of(const CalibrateRequest& r) {
  const auto rules = end_rules(r.end);
  require_scale("--kn", r.k_n);
  require_scale("--mass", r.mass);
  require_scale("--diameter", r.diameter);
  CalibrationPlan plan;
  plan.data = data_of(r);
  for (auto rule : rules) {
    plan.per_rule.push_back(resolve(r, plan.data));
    plan.per_rule.back().end_rule = rule;
    validate(plan.data, plan.per_rule.back());
  }
  return plan;
}

FitCurve fit_curve(const CalibrationResult& r) {
  std::vector<double> angles;
  for (int i = 1; i < 360; ++i) angles.push_back(0.25 * i);
  FitCurve c;
  c.lsd = lsd_model(r.law, r.options.contact, angles);
  if (r.walton)
    for (double a : angles) c.walton.push_back(walton_model(r.walton->parameters, a));
  return c;
}

CalibrationOutput run_calibration(const CalibrateRequest& request, const CalibrationPlan& plan, const Provenance& inv,
                                  const CalibrationProgress& progress) {
  std::vector<CalibrationResult> results;
  for (const auto& c : plan.per_rule) {
    auto c_no_dt = c;
    c_no_dt.time_step.reset();  // only for the chosen rule, below
    results.push_back(calibrate(plan.data, c_no_dt, progress));
  }
  std::size_t best = 0;
  for (std::size_t i = 1; i < results.size(); ++i)
    if (results[i].lsd.chi2 < results[best].lsd.chi2) best = i;
  CalibrationOutput out;
  CalibrationResult& r = out.result;
  r = std::move(results[best]);
  r.law.k_n = request.k_n;
  r.law.mass = request.mass;
  r.law.diameter = request.diameter;
  r.options.time_step = plan.per_rule[best].time_step;
  r.time_step = required_steps_per_tc(r.law, r.options.contact, *r.options.time_step, progress);

  out.calibration = to_json(r);
  out.calibration["kind"] = "stickslip calibration";
  out.calibration.update(provenance_json(inv, request));
  if (results.size() > 1) out.calibration["end_rule_comparison"] = end_rule_comparison(results, best, r);
  out.law = law_scene_json(r.law);
  out.law["provenance"] = provenance_json(inv, request);
  out.law["provenance"]["what"] = "the law fitted by stickslip calibrate; run it with stickslip bed --scene law.json";
  out.curve = fit_curve(r);
  out.fit_csv = fit_csv_text(r, out.curve, inv);
  out.lammps = lammps_text(r, inv);
  return out;
}

}  // namespace stickslip::app
