// stickslip._core: the command line's own functions for Python (docs/python.md). Each call reads its
// keyword arguments by name into the request the CLI builds from its options (app/*_request.hpp,
// app/bed_run.hpp), runs the same code with the GIL released, and hands back what the CLI writes.
// The Python layer (stickslip/__init__.py) gives the functions their signatures and numpy arrays.
#define PYBIND11_DETAILED_ERROR_MESSAGES  // a failed conversion names its types
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>
#include <limits>
#include <sstream>
#include <tuple>

#include "app/bed_run.hpp"
#include "app/calibrate_request.hpp"
#include "app/impact_request.hpp"
#include "app/table_request.hpp"
#include "arguments.hpp"
#include "bulk/io/output.hpp"
#include "common/parameter_error.hpp"
#include "interrupt.hpp"

namespace py = pybind11;

namespace stickslip::python {

namespace {

// impact(args, command) -> the JSON text `stickslip impact` prints.
std::string impact(const py::dict& args, const std::string& command) {
  Arguments a(args);
  app::ImpactRequest r;
  a.number("kappa", r.law.kappa);
  a.number("mu", r.law.mu);
  a.number("e_n", r.law.e_n);
  a.optional_number("gamma_n", r.gamma_n);
  a.number("gamma_t_ratio", r.law.gamma_t_ratio);
  a.word("end_rule", r.end_rule);
  a.number("k_n", r.law.k_n);
  a.number("angle", r.setup.angle_deg);
  a.word("contact", r.contact);
  a.number("speed", r.setup.speed);
  a.word("integrator", r.integrator);
  a.number("steps_per_tc", r.settings.steps_per_tc);
  a.number("phase", r.settings.phase);
  a.number("rtol", r.settings.rtol);
  a.numbers("spin_i", r.spin_i);
  a.numbers("spin_j", r.spin_j);
  a.require_all_used();
  const Provenance inv{command};
  return without_gil([&] { return app::impact_json(r, inv).dump(2); });
}

app::TableRequest table_request(Arguments& a) {
  app::TableRequest r;
  auto& g = r.grid;
  a.flag("paper", r.paper);
  a.numbers("kappa", g.kappa);
  a.numbers("mu", g.mu);
  a.numbers("e_n", g.e_n);
  a.numbers("angles", g.angles_deg);
  a.numbers("angle_range", r.angle_range);
  a.words("end_rule", r.rules);
  r.contacts_given = a.words("contact", r.contacts);
  a.word("integrator", r.integrator);
  a.number("steps_per_tc", g.integrator.steps_per_tc);
  a.integer("phases", g.verlet_phases);
  a.number("rtol", g.integrator.rtol);
  a.number("gamma_t_ratio", g.gamma_t_ratio);
  a.number("refine_step", g.refine_step_deg);
  a.number("refine_window", g.refine_window_deg);
  a.word("distribution", r.distribution);
  return r;
}

// One column of `rows` as a numpy array (numbers) or a list (words).
template <class Row, class F>
py::array_t<double> number_column(const std::vector<Row>& rows, F field) {
  py::array_t<double> out(static_cast<py::ssize_t>(rows.size()));
  auto v = out.template mutable_unchecked<1>();
  for (std::size_t i = 0; i < rows.size(); ++i) v(static_cast<py::ssize_t>(i)) = field(rows[i]);
  return out;
}
template <class Row, class F>
py::list word_column(const std::vector<Row>& rows, F field) {
  py::list out;
  for (const auto& r : rows) out.append(std::string(field(r)));
  return out;
}

// The columns of table.csv (collision::write_table_csv), at full precision.
py::dict row_columns(const std::vector<collision::TableRow>& rows) {
  using R = collision::TableRow;
  py::dict c;
  c["kappa"] = number_column(rows, [](const R& r) { return r.kappa; });
  c["mu"] = number_column(rows, [](const R& r) { return r.mu; });
  c["e_n_target"] = number_column(rows, [](const R& r) { return r.e_n_target; });
  c["end_rule"] = word_column(rows, [](const R& r) { return contact::to_string(r.end_rule); });
  c["contact"] = word_column(rows, [](const R& r) { return contact::to_string(r.contact); });
  c["angle_deg"] = number_column(rows, [](const R& r) { return r.angle_deg; });
  c["e_n"] = number_column(rows, [](const R& r) { return r.e_n; });
  c["beta"] = number_column(rows, [](const R& r) { return r.beta; });
  c["e_n_phase_std"] = number_column(rows, [](const R& r) { return r.e_n_phase_std; });
  c["beta_phase_std"] = number_column(rows, [](const R& r) { return r.beta_phase_std; });
  c["regime"] = word_column(rows, [](const R& r) { return collision::to_string(r.regime); });
  c["sliding_fraction"] = number_column(rows, [](const R& r) { return r.sliding_fraction; });
  c["contact_duration_over_tc"] = number_column(rows, [](const R& r) { return r.contact_duration_over_tc; });
  return c;
}

// The columns of the boundaries CSV (collision::write_series_csv); regimes and boundaries per series as lists.
py::dict series_columns(const std::vector<collision::SeriesSummary>& series) {
  using S = collision::SeriesSummary;
  py::dict c;
  c["kappa"] = number_column(series, [](const S& s) { return s.kappa; });
  c["mu"] = number_column(series, [](const S& s) { return s.mu; });
  c["e_n_target"] = number_column(series, [](const S& s) { return s.e_n_target; });
  c["end_rule"] = word_column(series, [](const S& s) { return contact::to_string(s.end_rule); });
  c["contact"] = word_column(series, [](const S& s) { return contact::to_string(s.contact); });
  c["gross_sliding_fraction"] = number_column(series, [](const S& s) { return s.gross_sliding_fraction; });
  c["sticking_fraction"] = number_column(series, [](const S& s) { return s.sticking_fraction; });
  py::list regimes, boundaries;
  for (const auto& s : series) {
    py::list r;
    for (auto x : s.regimes) r.append(std::string(collision::to_string(x)));
    regimes.append(r);
    boundaries.append(py::array_t<double>(static_cast<py::ssize_t>(s.boundaries_deg.size()), s.boundaries_deg.data()));
  }
  c["regimes"] = regimes;
  c["boundaries_deg"] = boundaries;
  return c;
}

// table(args, command, progress) -> columns, series, the two CSV texts the CLI writes, and counts.
py::dict table(const py::dict& args, const std::string& command, const py::object& progress) {
  Arguments a(args);
  const app::TableRequest r = table_request(a);
  a.require_all_used();
  const Provenance inv{command};
  std::string csv, boundaries_csv;
  const collision::Table t = without_gil([&] {
    const collision::TableGrid grid = app::grid_of(r);
    auto report = [&](long done, long total) {
      check_interrupt(progress, [&] { return py::make_tuple(done, total); });
    };
    collision::Table result = collision::compute_table(grid, report);
    std::ostringstream rows_text, series_text;
    collision::write_table_csv(rows_text, result, inv);
    collision::write_series_csv(series_text, result, inv);
    csv = rows_text.str();
    boundaries_csv = series_text.str();
    return result;
  });
  py::dict out;
  out["columns"] = row_columns(t.rows);
  out["series"] = series_columns(t.series);
  out["csv"] = csv;
  out["boundaries_csv"] = boundaries_csv;
  out["impacts"] = t.impacts;
  out["wall_seconds"] = t.wall_seconds;
  return out;
}

// The measurements given as arrays: angle with one or more of beta, e_t, e_n (each with its *_err
// or none); nothing given: the data come from a file (`data`).
std::optional<collision::RestitutionData> measurements(Arguments& a) {
  using collision::Observable;
  collision::RestitutionData d;
  const bool angles = a.numbers("angle", d.angle_deg);
  for (auto [name, error, what] :
       {std::tuple{"beta", "beta_err", Observable::beta}, std::tuple{"e_t", "e_t_err", Observable::e_t},
        std::tuple{"e_n", "e_n_err", Observable::e_n}}) {
    collision::MeasuredColumn c;
    c.what = what;
    const bool given = a.numbers(name, c.value);
    if (a.numbers(error, c.error) && !given)
      throw ParameterError(error, "given", std::string("its column ") + name + " too");
    if (given) d.columns.push_back(std::move(c));
  }
  if (!angles && d.columns.empty()) return std::nullopt;
  if (!angles) throw ParameterError("angle", "not given", "the impact angles of the measurements (degrees)");
  return d;
}

app::CalibrateRequest calibrate_request(Arguments& a) {
  app::CalibrateRequest r;
  r.data = measurements(a);
  if (a.word("data", r.data_file) && r.data_file.empty()) throw ParameterError("data", "\"\"", "a path to a CSV file");
  a.word("contact", r.contact);
  a.word("end_rule", r.end);
  a.words("fit", r.fit);
  a.named_numbers("fix", r.fix);
  std::vector<std::pair<std::string, std::pair<double, double>>> bounds;
  if (a.named_ranges("bounds", bounds))
    for (const auto& [name, b] : bounds) r.bounds.emplace_back(name, collision::Bounds{b.first, b.second});
  a.number("dt_tolerance", r.dt_tolerance);
  a.number("max_steps_per_tc", r.max_steps_per_tc);
  a.number("k_n", r.k_n);
  a.number("mass", r.mass);
  a.number("diameter", r.diameter);
  a.integer("grid", r.grid);
  a.integer("starts", r.starts);
  return r;
}

// The CLI's option names of a calibration as the keyword arguments': --end -> end_rule, --kn -> k_n,
// --fix e_n -> fix['e_n'], --bounds kappa lower -> bounds['kappa'] lower (the rest: with_keyword_name).
ParameterError calibrate_keyword_name(const ParameterError& e) {
  const std::string& n = e.name();
  if (n == "--end") return e.renamed("end_rule");
  if (n == "--kn") return e.renamed("k_n");
  for (const std::string option : {"--fix ", "--bounds "}) {
    if (n.rfind(option, 0) != 0) continue;
    const std::string rest = n.substr(option.size());
    const auto blank = rest.find(' ');
    const std::string key = rest.substr(0, blank), tail = blank == std::string::npos ? "" : rest.substr(blank);
    std::string keyword = option.substr(2, option.size() - 3);  // "--fix " -> "fix"
    keyword += "['" + key + "']";
    keyword += tail;
    return e.renamed(keyword);
  }
  return with_keyword_name(e);
}

// The fitted curve (fit.csv's columns) at full precision.
py::dict fit_columns(const app::FitCurve& c) {
  using P = collision::ModelPoint;
  py::dict out;
  out["angle_deg"] = number_column(c.lsd, [](const P& p) { return p.angle_deg; });
  out["e_n"] = number_column(c.lsd, [](const P& p) { return p.e_n; });
  out["beta"] = number_column(c.lsd, [](const P& p) { return p.beta; });
  out["e_t"] = number_column(c.lsd, [](const P& p) { return p.e_t; });
  out["regime"] = word_column(c.lsd, [](const P& p) { return collision::to_string(p.regime); });
  const double nan = std::numeric_limits<double>::quiet_NaN();  // no Walton fit: empty cells in fit.csv
  const std::vector<P> walton = c.walton.empty() ? std::vector<P>(c.lsd.size(), P{nan, nan, nan, nan}) : c.walton;
  out["walton_e_n"] = number_column(walton, [](const P& p) { return p.e_n; });
  out["walton_beta"] = number_column(walton, [](const P& p) { return p.beta; });
  out["walton_e_t"] = number_column(walton, [](const P& p) { return p.e_t; });
  return out;
}

// calibrate(args, command, progress) -> calibration.json's text, law.json's, fit.csv's and lammps.in's, the fit's
// columns.
py::dict calibrate(const py::dict& args, const std::string& command, const py::object& progress) {
  Arguments a(args);
  const app::CalibrateRequest r = calibrate_request(a);
  a.require_all_used();
  const Provenance inv{command};
  const app::CalibrationOutput out = without_gil([&] {
    try {
      const app::CalibrationPlan plan = app::plan_of(r);
      auto report = [&](std::string_view stage, long done, long total) {
        check_interrupt(progress, [&] { return py::make_tuple(std::string(stage), done, total); });
      };
      return app::run_calibration(r, plan, inv, report);
    } catch (const ParameterError& e) {
      throw calibrate_keyword_name(e);
    }
  });
  py::dict d;
  d["calibration"] = out.calibration.dump();
  d["law"] = out.law.dump();
  d["fit"] = fit_columns(out.curve);
  d["fit_csv"] = out.fit_csv;
  d["lammps"] = out.lammps;
  return d;
}

// Scenes travel as their JSON text (bulk/scene/scene.hpp's mapping); the Python Scene holds it.
std::string scene_json(const std::optional<std::string>& path) {
  const std::vector<std::string> none;
  return app::scene_json_with_settings(path, none).dump();
}
std::string apply_setting(const std::string& scene, const std::string& assignment) {
  nlohmann::json j = nlohmann::json::parse(scene);
  bulk::apply_setting(j, assignment);
  return j.dump();
}
// The scene of a dict: strict (an unknown key or a wrong type refused by name), on top of the defaults.
std::string scene_from_json(const std::string& scene) {
  return bulk::to_json(bulk::scene_from_json(nlohmann::json::parse(scene))).dump();
}
void validate_scene(const std::string& scene, const std::optional<double>& time) {
  without_gil([&] {
    app::require_total_time(time);
    app::checked_scene(nlohmann::json::parse(scene), time);
    return 0;
  });
}

// run_bed(scene, out, time, force, plots, progress, command): `stickslip bed --out OUT` on the scene.
// An interruption raises and leaves OUT as a killed `stickslip bed` does: absent (or as it was), or
// holding its last complete checkpoint; never a partial set of outputs.
void run_bed(const std::string& scene_text, const std::string& out, const std::optional<double>& time, bool force,
             bool plots, const py::object& progress, const std::string& command) {
  const nlohmann::json scene_json = nlohmann::json::parse(scene_text);
  without_gil([&] {
    if (out.empty()) throw ParameterError("--out", "\"\"", "a non-empty path");
    app::require_total_time(time);
    const bulk::Scene scene = app::checked_scene(scene_json, time);
    bulk::Bed bed(scene);
    const bulk::RunDirectory run_dir(out, false, force);
    // As the CLI's: the command with the repository's prefix removed (no machine paths in outputs).
    bulk::RunInfo info{{app::relative_to_repository(command), kVersion}, 0.0, false};
    auto report = [&](const bulk::Progress& p) {
      check_interrupt(progress, [&] {
        py::dict d;
        d["time"] = p.time;
        d["total_time"] = p.total_time;
        d["stage"] = p.stage;
        d["steps"] = p.steps;
        d["planned_steps"] = p.planned_steps;
        d["wall_seconds"] = p.wall_seconds;
        return py::make_tuple(d);
      });
    };
    app::run_in_directory(bed, run_dir, info, false, report, 0.0, plots);
    return 0;
  });
}

}  // namespace

}  // namespace stickslip::python

PYBIND11_MODULE(_core, m) {
  using namespace stickslip::python;
  m.doc() = "stickslip's command-line functions; use the stickslip package, not this module";
  m.attr("version") = std::string(stickslip::kVersion);
  // A refused parameter: a ValueError whose message is the CLI's (names the parameter and the range).
  py::register_exception<stickslip::ParameterError>(m, "ParameterError", PyExc_ValueError);
  m.def("impact", &impact, py::arg("args"), py::arg("command"));
  m.def("table", &table, py::arg("args"), py::arg("command"), py::arg("progress"));
  m.def("calibrate", &calibrate, py::arg("args"), py::arg("command"), py::arg("progress"));
  m.def("scene_json", &scene_json, py::arg("path"));
  m.def("apply_setting", &apply_setting, py::arg("scene"), py::arg("assignment"));
  m.def("scene_from_json", &scene_from_json, py::arg("scene"));
  m.def("validate_scene", &validate_scene, py::arg("scene"), py::arg("time"));
  m.def("run_bed", &run_bed, py::arg("scene"), py::arg("out"), py::arg("time"), py::arg("force"), py::arg("plots"),
        py::arg("progress"), py::arg("command"));
}
