// calibration.json, law.json and the LAMMPS lines of a calibration (calibration.hpp).
#include <fmt/format.h>
#include <cmath>
#include <nlohmann/json.hpp>

#include "collision/calibration/calibration.hpp"

namespace stickslip::collision {

namespace {

using nlohmann::json;

// NaN (an undetermined error or correlation) as JSON null.
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json summary_json(const RestitutionData& d, const FitSummary& s) {
  json params = json::object(), rms = json::object(), names = json::array();
  for (const auto& p : s.parameters) {
    params[p.name] = {{"value", p.value}, {"stderr", number(p.stderr_)}, {"at_bound", p.at_bound}};
    names.push_back(p.name);
  }
  json matrix = json::array();
  for (const auto& row : s.correlation) {
    json r = json::array();
    for (double v : row) r.push_back(number(v));
    matrix.push_back(r);
  }
  for (std::size_t c = 0; c < d.columns.size(); ++c) rms[std::string(to_string(d.columns[c].what))] = s.rms_residual[c];
  return {{"best", params},
          {"correlation", {{"parameters", names}, {"matrix", matrix}}},
          {"chi2", s.chi2},
          {"dof", s.dof},
          {"chi2_per_dof", number(s.chi2_per_dof)},
          {"rms_residual", rms}};
}

json data_json(const CalibrationResult& r) {
  json rows = json::array();
  const auto& d = r.data;
  for (std::size_t i = 0; i < d.rows(); ++i) {
    json row{{"angle", d.angle_deg[i]}};
    for (const auto& c : d.columns) {
      const std::string n(to_string(c.what));
      row[n] = c.value[i];
      if (!c.error.empty()) row[n + "_err"] = c.error[i];
    }
    const auto& m = r.lsd.model[i];
    row["model"] = {{"beta", m.beta}, {"e_t", m.e_t}, {"e_n", m.e_n}, {"regime", to_string(m.regime)}};
    if (r.walton) {
      const auto& w = r.walton->summary.model[i];
      row["walton"] = {{"beta", w.beta}, {"e_t", w.e_t}, {"e_n", w.e_n}, {"regime", to_string(w.regime)}};
    }
    rows.push_back(row);
  }
  return rows;
}

json minima_json(const CalibrationResult& r) {
  json out = json::array();
  const int dof = r.lsd.dof;
  for (const auto& m : r.minima) {
    json params = json::object();
    for (LsdParameter p : r.options.fit) params[std::string(to_string(p))] = m.values[static_cast<std::size_t>(p)];
    out.push_back({{"parameters", params},
                   {"chi2", m.chi2},
                   {"chi2_per_dof", number(dof > 0 ? m.chi2 / dof : NAN)},
                   {"converged", m.converged},
                   {"at_bound", m.at_bound},
                   {"iterations", m.iterations}});
  }
  return out;
}

json time_step_json(const DtSearchResult& t) {
  json ladder = json::array();
  for (const auto& r : t.ladder)
    ladder.push_back({{"steps_per_tc", r.steps_per_tc},
                      {"stable", r.stable},
                      {"max_beta_error", r.stable ? json(r.max_beta_error) : json(nullptr)},
                      {"max_e_n_error", r.stable ? json(r.max_e_n_error) : json(nullptr)},
                      {"worst_angle_deg", r.stable ? json(r.worst_angle_deg) : json(nullptr)}});
  json j{{"integrator", "verlet (velocity Verlet as the soft DEM runs it), max over first-touch phases"},
         {"reference", "reference solver (exact to ~1e-12)"},
         {"tolerance", t.options.tolerance},
         {"angle_range_deg", {t.options.min_angle_deg, t.options.max_angle_deg}},
         {"angles", t.options.angles},
         {"phases", t.options.phases},
         {"max_steps_per_tc", t.options.max_steps_per_tc},
         {"reached", t.reached},
         {"t_c", t.t_c},
         {"ladder", ladder},
         {"wall_seconds", t.wall_seconds}};
  if (t.reached) {
    j["steps_per_tc"] = t.steps_per_tc;
    j["dt"] = t.dt;
    j["statement"] = fmt::format(
        "these parameters need N >= {:g} steps per contact (dt <= t_c/{:g}) for |beta - beta_ref| and "
        "|e_n - e_n,ref| <= {:g} at every first-touch phase",
        t.steps_per_tc, t.steps_per_tc, t.options.tolerance);
  } else {
    j["statement"] = fmt::format("no N <= {:g} meets the tolerance", t.options.max_steps_per_tc);
  }
  return j;
}

}  // namespace

json law_scene_json(const contact::LsdParameters& law) {
  return {{"law",
           {{"kappa", law.kappa},
            {"mu", law.mu},
            {"e_n", law.e_n},
            {"gamma_t_ratio", law.gamma_t_ratio},
            {"end_rule", contact::to_string(law.end_rule)},
            {"damping_input", contact::to_string(law.damping_input)},
            {"k_n", law.k_n},
            {"mass", law.mass},
            {"diameter", law.diameter}}}};
}

std::vector<std::string> lammps_lines(const contact::LsdParameters& law) {
  auto pc = contact::coefficients(law, contact::ContactKind::pair);
  auto wc = contact::coefficients(law, contact::ContactKind::wall);
  // gran/hooke/history: Kn Kt gamma_n gamma_t xmu dampflag; gamma per unit effective mass, as here.
  // (+ 0.0: e_n = 1 gives γ = −ln 1 · … = −0, which LAMMPS would read as it is but a reader would not.)
  for (auto* c : {&pc, &wc}) c->gamma_n += 0.0, c->gamma_t += 0.0;
  std::vector<std::string> lines{
      fmt::format("pair_style gran/hooke/history {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} 1", pc.k_n, pc.k_t, pc.gamma_n,
                  pc.gamma_t, pc.mu),
      "pair_coeff * *",
      fmt::format("fix wall all wall/gran hooke/history {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} 1 zplane 0.0 NULL",
                  wc.k_n, wc.k_t, wc.gamma_n, wc.gamma_t, wc.mu)};
  if (law.end_rule == contact::EndRule::force)
    lines.insert(lines.begin(),
                 "# the fit used the force end rule; LAMMPS gran/hooke/history has only the overlap rule");
  return lines;
}

json to_json(const CalibrationResult& r) {
  const auto& o = r.options;
  json fixed = json::object(), bounds = json::object();
  for (LsdParameter p : kLsdParameters) {
    const auto i = static_cast<std::size_t>(p);
    const std::string n(to_string(p));
    if (std::find(o.fit.begin(), o.fit.end(), p) != o.fit.end())
      bounds[n] = {o.bounds[i].lower, o.bounds[i].upper};
    else
      fixed[n] = o.fixed[i].value_or(0.0);
  }
  json j = summary_json(r.data, r.lsd);
  j["fixed"] = fixed;
  j["bounds"] = bounds;
  j["contact"] = contact::to_string(o.contact);
  j["end_rule"] = contact::to_string(o.end_rule);
  j["solver"] = "reference (event-located closed-form pieces; error ~1e-12 in beta)";
  j["errors"] = r.errors_from_residuals
                    ? "the data carry no errors: sigma = 1 for every point, standard errors scaled by sqrt(chi2/dof), "
                      "i.e. estimated from the residuals"
                    : "one standard deviation per point as given (columns *_err); standard errors not rescaled";
  j["global_start"] = o.global_start ? json{{"grid_points", o.grid_points}, {"local_fits", o.max_local_fits}}
                                     : json("none (one local fit from the given start)");
  j["local_minima"] = minima_json(r);
  j["law"] = law_scene_json(r.law)["law"];
  j["data"] = data_json(r);
  j["data_source"] = r.data.comments;
  if (r.walton) {
    json w = summary_json(r.data, r.walton->summary);
    w["model"] = "Walton: e_n constant, beta = min(beta0, -1 + (7/2) mu (1 + e_n) cot gamma)";
    w["fixed"] = json::object();
    for (const auto& f : r.walton->fixed) w["fixed"][f] = r.walton->parameters.e_n;
    j["walton"] = w;
    json cmp = json::array();
    for (const auto& c : r.comparison)
      cmp.push_back({{"lsd_regime", to_string(c.regime)},
                     {"points", c.points},
                     {"chi2_lsd", c.chi2_lsd},
                     {"chi2_walton", c.chi2_walton},
                     {"better", c.chi2_lsd < c.chi2_walton   ? "lsd"
                                : c.chi2_lsd > c.chi2_walton ? "walton"
                                                             : "equal"}});
    j["comparison_by_regime"] = cmp;
  }
  if (r.time_step) j["time_step"] = time_step_json(*r.time_step);
  j["lammps"] = {
      {"k_n", r.law.k_n}, {"mass", r.law.mass}, {"diameter", r.law.diameter}, {"lines", lammps_lines(r.law)}};
  j["impacts"] = r.impacts;  // of the fits (reference solver); the time-step search is counted apart
  j["fit_wall_seconds"] = r.wall_seconds;
  return j;
}

}  // namespace stickslip::collision
