// Fitting the LSD law (and Walton's model) to measured restitution (calibration.hpp).
#include "collision/calibration/calibration.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include "collision/calibration/least_squares.hpp"

namespace stickslip::collision {

namespace {

std::size_t index(LsdParameter p) { return static_cast<std::size_t>(p); }

// Physical ranges of the parameters themselves (bounds and fixed values must lie inside).
constexpr Bounds kPhysical[] = {{0.0, 10.0}, {0.0, 100.0}, {0.0, 100.0}, {0.0, 1.0}};

bool fitted(const CalibrationOptions& o, LsdParameter p) {
  return std::find(o.fit.begin(), o.fit.end(), p) != o.fit.end();
}

// The e_n a contact of target e produces (the force rule ends early and raises it; docs/model.md).
double model_restitution(double target, contact::EndRule rule) {
  if (rule == contact::EndRule::overlap || target >= 1.0) return target;
  return contact::restitution_force_rule(contact::damping_ratio_for_restitution(target));
}

const MeasuredColumn* column(const RestitutionData& d, Observable o) {
  for (const auto& c : d.columns)
    if (c.what == o) return &c;
  return nullptr;
}

void validate_bounds_exclude_data(const RestitutionData& data, const CalibrationOptions& o) {
  const MeasuredColumn* en = column(data, Observable::e_n);
  if (!en || !fitted(o, LsdParameter::e_n)) return;
  const Bounds b = o.bounds[index(LsdParameter::e_n)];
  const double lo = model_restitution(b.lower, o.end_rule), hi = model_restitution(b.upper, o.end_rule);
  for (std::size_t i = 0; i < data.rows(); ++i) {
    const double slack = en->error.empty() ? 0.0 : 3.0 * en->error[i];
    if (en->value[i] >= lo - slack && en->value[i] <= hi + slack) return;
  }
  throw ParameterError("--bounds e_n", ParameterError::format(b.lower) + ":" + ParameterError::format(b.upper),
                       "bounds whose e_n range [" + ParameterError::format(lo) + ", " + ParameterError::format(hi) +
                           "] reaches the measured e_n (within 3 standard deviations)");
}

contact::LsdParameters law_of(const CalibrationOptions& o, const std::array<double, 4>& v) {
  contact::LsdParameters law;
  law.kappa = v[index(LsdParameter::kappa)];
  law.mu = v[index(LsdParameter::mu)];
  law.gamma_t_ratio = v[index(LsdParameter::gamma_t_ratio)];
  law.e_n = v[index(LsdParameter::e_n)];
  law.end_rule = o.end_rule;
  return law;
}

// σ of every measurement (1 when the data carry none), in column-major order of the residuals.
std::vector<double> sigmas(const RestitutionData& d) {
  std::vector<double> s;
  for (const auto& c : d.columns)
    for (std::size_t i = 0; i < d.rows(); ++i) s.push_back(c.error.empty() ? 1.0 : c.error[i]);
  return s;
}

// r = (model − data)/σ, column by column.
void weighted_residuals(const RestitutionData& d, const std::vector<double>& sigma,
                        const std::vector<ModelPoint>& model, std::vector<double>& r) {
  std::size_t k = 0;
  for (const auto& c : d.columns)
    for (std::size_t i = 0; i < d.rows(); ++i, ++k) r[k] = (model_value(model[i], c.what) - c.value[i]) / sigma[k];
}

FitSummary summarize(const RestitutionData& d, const std::vector<std::string>& names, const LeastSquaresFit& fit,
                     std::vector<ModelPoint> model, bool scale_by_residuals) {
  FitSummary s;
  const std::size_t m = names.size();
  s.chi2 = fit.chi2;
  s.dof = static_cast<int>(d.measurements()) - static_cast<int>(m);
  s.chi2_per_dof = s.dof > 0 ? s.chi2 / s.dof : std::numeric_limits<double>::quiet_NaN();
  const double scale = scale_by_residuals ? s.chi2_per_dof : 1.0;  // Var → Var · χ²/dof
  for (std::size_t k = 0; k < m; ++k) {
    const double var = fit.covariance.empty() ? std::numeric_limits<double>::quiet_NaN() : fit.covariance[k][k] * scale;
    s.parameters.push_back({names[k], fit.x[k], std::sqrt(var), fit.at_bound[k]});
  }
  s.correlation.assign(m, std::vector<double>(m, std::numeric_limits<double>::quiet_NaN()));
  if (!fit.covariance.empty())
    for (std::size_t i = 0; i < m; ++i)
      for (std::size_t k = 0; k < m; ++k)
        s.correlation[i][k] = fit.covariance[i][k] / std::sqrt(fit.covariance[i][i] * fit.covariance[k][k]);
  for (const auto& c : d.columns) {
    double sum = 0.0;
    for (std::size_t i = 0; i < d.rows(); ++i) sum += std::pow(model_value(model[i], c.what) - c.value[i], 2);
    s.rms_residual.push_back(std::sqrt(sum / d.rows()));
  }
  s.model = std::move(model);
  return s;
}

// Grid coordinate t ∈ (0, 1) → parameter: geometric for the scale parameters κ and μ (their effect
// spans decades), linear for γ_t/γ_n and e_n.
double grid_value(LsdParameter p, const Bounds& b, double t) {
  if (p == LsdParameter::kappa || p == LsdParameter::mu) {
    const double lo = std::max(b.lower, 1e-3 * b.upper);
    return std::max(b.lower, lo * std::pow(b.upper / lo, t));
  }
  return b.lower + (b.upper - b.lower) * t;
}

struct GridPoint {
  std::vector<double> x;
  double chi2 = 0.0;
};

// The starting points: the grid's discrete local minima (no axis neighbour lower), best first.
std::vector<std::vector<double>> grid_starts(const LeastSquaresProblem& problem, const CalibrationOptions& o,
                                             const CalibrationProgress& progress) {
  const std::size_t m = o.fit.size();
  const int per_axis = std::max(3, static_cast<int>(std::lround(std::pow(o.grid_points, 1.0 / m))));
  std::size_t total = 1;
  for (std::size_t k = 0; k < m; ++k) total *= per_axis;
  std::vector<GridPoint> grid(total);
  for (std::size_t g = 0; g < total; ++g) {
    std::size_t rest = g;
    for (std::size_t k = 0; k < m; ++k, rest /= per_axis) {
      const double t = (static_cast<double>(rest % per_axis) + 0.5) / per_axis;
      grid[g].x.push_back(grid_value(o.fit[k], o.bounds[index(o.fit[k])], t));
    }
    grid[g].chi2 = chi_squared(problem, grid[g].x);
    if (!std::isfinite(grid[g].chi2)) grid[g].chi2 = std::numeric_limits<double>::infinity();
    if (progress) progress("grid", static_cast<long>(g + 1), static_cast<long>(total));
  }
  std::vector<std::size_t> minima;
  for (std::size_t g = 0; g < total; ++g) {
    bool lowest = true;
    std::size_t stride = 1;
    for (std::size_t k = 0; k < m && lowest; ++k, stride *= per_axis) {
      const std::size_t i = (g / stride) % per_axis;
      if (i > 0 && grid[g - stride].chi2 < grid[g].chi2) lowest = false;
      if (i + 1 < static_cast<std::size_t>(per_axis) && grid[g + stride].chi2 < grid[g].chi2) lowest = false;
    }
    if (lowest) minima.push_back(g);
  }
  std::sort(minima.begin(), minima.end(), [&](auto a, auto b) { return grid[a].chi2 < grid[b].chi2; });
  if (minima.size() > static_cast<std::size_t>(o.max_local_fits)) minima.resize(o.max_local_fits);
  std::vector<std::vector<double>> starts;
  starts.reserve(minima.size());
  for (auto g : minima) starts.push_back(grid[g].x);
  return starts;
}

// One minimum: the same point (within 1e-3 of each box width), or the same χ² to 1e-9 — a flat valley
// along a parameter the data do not fix there (e.g. κ where every point slides), not distinct minima.
bool same_minimum(const LeastSquaresFit& a, const LeastSquaresFit& b, const LeastSquaresProblem& p) {
  if (std::abs(a.chi2 - b.chi2) <= 1e-9 * (1.0 + std::min(a.chi2, b.chi2))) return true;
  for (std::size_t k = 0; k < a.x.size(); ++k)
    if (std::abs(a.x[k] - b.x[k]) > 1e-3 * (p.upper[k] - p.lower[k])) return false;
  return true;
}

// Local fits from every start, distinct results best first.
std::vector<LeastSquaresFit> local_fits(const LeastSquaresProblem& problem,
                                        const std::vector<std::vector<double>>& starts,
                                        const CalibrationProgress& progress = {}) {
  std::vector<LeastSquaresFit> found;
  for (const auto& s : starts) {
    auto f = fit_least_squares(problem, s);
    if (progress) progress("local fits", static_cast<long>(&s - starts.data() + 1), static_cast<long>(starts.size()));
    const auto twin =
        std::find_if(found.begin(), found.end(), [&](const auto& g) { return same_minimum(f, g, problem); });
    if (twin == found.end())
      found.push_back(std::move(f));
    else if (f.chi2 < twin->chi2)
      *twin = std::move(f);
  }
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.chi2 < b.chi2; });
  return found;
}

std::array<double, 4> all_values(const CalibrationOptions& o, const std::vector<double>& x) {
  std::array<double, 4> v{};
  for (LsdParameter p : kLsdParameters) v[index(p)] = o.fixed[index(p)].value_or(0.0);
  for (std::size_t k = 0; k < o.fit.size(); ++k) v[index(o.fit[k])] = x[k];
  return v;
}

WaltonFit fit_walton(const RestitutionData& d, const std::vector<double>& sigma, bool scale, double lsd_e_n) {
  const bool fit_en = column(d, Observable::e_n) != nullptr;
  LeastSquaresProblem problem;
  problem.residuals = d.measurements();
  problem.lower = {0.0, -1.0};
  problem.upper = {2.0, 1.0};
  std::vector<std::string> names{"mu", "beta0"};
  if (fit_en) {
    problem.lower.push_back(0.05);
    problem.upper.push_back(1.0);
    names.push_back("e_n");
  }
  const auto params = [&](const std::vector<double>& x) {
    return WaltonParameters{fit_en ? x[2] : lsd_e_n, x[0], x[1]};
  };
  const auto model = [&](const WaltonParameters& w) {
    std::vector<ModelPoint> pts;
    for (double a : d.angle_deg) pts.push_back(walton_model(w, a));
    return pts;
  };
  problem.residual = [&](const std::vector<double>& x, std::vector<double>& r) {
    weighted_residuals(d, sigma, model(params(x)), r);
  };
  std::vector<std::vector<double>> starts;
  for (double mu : {0.02, 0.05, 0.1, 0.2, 0.4, 0.8})
    for (double b0 : {-0.8, -0.4, 0.0, 0.4, 0.8}) {
      std::vector<double> x{mu, b0};
      if (fit_en) x.push_back(0.5 * (problem.lower[2] + problem.upper[2]));
      starts.push_back(x);
    }
  std::sort(starts.begin(), starts.end(),
            [&](const auto& a, const auto& b) { return chi_squared(problem, a) < chi_squared(problem, b); });
  starts.resize(4);
  const auto best = local_fits(problem, starts).front();
  WaltonFit w;
  w.parameters = params(best.x);
  if (!fit_en) w.fixed.push_back("e_n");
  w.summary = summarize(d, names, best, model(w.parameters), scale);
  return w;
}

std::vector<RegimeComparison> compare_by_regime(const RestitutionData& d, const std::vector<double>& sigma,
                                                const FitSummary& lsd, const FitSummary& walton) {
  std::vector<RegimeComparison> out;
  for (Regime g : {Regime::sticking, Regime::stick_slip, Regime::gross_sliding}) {
    RegimeComparison c;
    c.regime = g;
    std::size_t k = 0;
    for (const auto& col : d.columns)
      for (std::size_t i = 0; i < d.rows(); ++i, ++k) {
        if (lsd.model[i].regime != g) continue;
        if (&col == &d.columns.front()) ++c.points;
        c.chi2_lsd += std::pow((model_value(lsd.model[i], col.what) - col.value[i]) / sigma[k], 2);
        c.chi2_walton += std::pow((model_value(walton.model[i], col.what) - col.value[i]) / sigma[k], 2);
      }
    if (c.points > 0) out.push_back(c);
  }
  return out;
}

}  // namespace

std::string_view to_string(LsdParameter p) {
  switch (p) {
    case LsdParameter::kappa:
      return "kappa";
    case LsdParameter::mu:
      return "mu";
    case LsdParameter::gamma_t_ratio:
      return "gamma_t_ratio";
    case LsdParameter::e_n:
      return "e_n";
  }
  return "?";
}

LsdParameter lsd_parameter_from_string(std::string_view s, const std::string& option) {
  for (LsdParameter p : kLsdParameters)
    if (s == to_string(p)) return p;
  throw ParameterError(option, std::string(s), "kappa | mu | gamma_t_ratio | e_n");
}

std::array<Bounds, 4> default_bounds() { return {{{0.05, 2.0}, {0.0, 2.0}, {0.0, 2.0}, {0.05, 1.0}}}; }

void validate(const RestitutionData& data, const CalibrationOptions& o) {
  validate(data);
  if (o.fit.empty()) throw ParameterError("--fit", "\"\"", "at least one of kappa, mu, gamma_t_ratio, e_n");
  for (std::size_t k = 0; k < o.fit.size(); ++k) {
    const std::string name(to_string(o.fit[k]));
    if (std::count(o.fit.begin(), o.fit.end(), o.fit[k]) > 1)
      throw ParameterError("--fit", name, "each parameter once");
    if (o.fixed[index(o.fit[k])])
      throw ParameterError("--fix " + name, ParameterError::format(*o.fixed[index(o.fit[k])]),
                           "a parameter not also in --fit (it is fitted)");
  }
  for (LsdParameter p : kLsdParameters) {
    const std::string name(to_string(p));
    const Bounds phys = kPhysical[index(p)];
    const Bounds b = o.bounds[index(p)];
    const bool open_low = p == LsdParameter::kappa || p == LsdParameter::e_n;
    std::string range(open_low ? "(" : "[");
    range += ParameterError::format(phys.lower);
    range += ", ";
    range += ParameterError::format(phys.upper);
    range += "]";
    const auto inside = [&](double v) {
      return std::isfinite(v) && (open_low ? v > phys.lower : v >= phys.lower) && v <= phys.upper;
    };
    if (o.fixed[index(p)] && !inside(*o.fixed[index(p)]))
      throw ParameterError("--fix " + name, *o.fixed[index(p)], range);
    if (!fitted(o, p)) {
      if (!o.fixed[index(p)] && p != LsdParameter::gamma_t_ratio)
        throw ParameterError(name, "unset", "in --fit or in --fix (" + name + "=VALUE)");
      continue;
    }
    if (!inside(b.lower)) throw ParameterError("--bounds " + name + " lower", b.lower, range);
    if (!inside(b.upper)) throw ParameterError("--bounds " + name + " upper", b.upper, range);
    if (!(b.lower < b.upper)) throw ParameterError("--bounds " + name, b.lower, "lower < upper");
  }
  if (data.measurements() <= o.fit.size())
    throw ParameterError("data", std::to_string(data.measurements()) + " measurements",
                         "more than the " + std::to_string(o.fit.size()) + " fitted parameters");
  if (o.grid_points < 1 || o.grid_points > 100000) throw ParameterError("--grid", o.grid_points, "1 ... 100000");
  if (o.max_local_fits < 1 || o.max_local_fits > 1000) throw ParameterError("--starts", o.max_local_fits, "1 ... 1000");
  validate_bounds_exclude_data(data, o);
  if (o.time_step) validate(*o.time_step);
}

double model_value(const ModelPoint& p, Observable o) {
  switch (o) {
    case Observable::beta:
      return p.beta;
    case Observable::e_t:
      return p.e_t;
    case Observable::e_n:
      return p.e_n;
  }
  return 0.0;
}

std::vector<ModelPoint> lsd_model(const contact::LsdParameters& law, contact::ContactKind contact,
                                  const std::vector<double>& angles_deg) {
  std::vector<ModelPoint> out;
  ImpactSetup s;
  s.law = law;
  s.contact = contact;
  for (double a : angles_deg) {
    s.angle_deg = a;
    const auto r = solve_impact(s, IntegratorSettings{});
    out.push_back({a, r.e_n, r.beta, tangential_restitution_from_beta(r.beta), r.regime});
  }
  return out;
}

ModelPoint walton_model(const WaltonParameters& w, double angle_deg) {
  const double sliding = walton_beta(w.mu, w.e_n, angle_deg);  // −1 + (7/2) μ (1 + e_n) cot γ
  const double beta = std::min(w.beta0, sliding);
  return {angle_deg, w.e_n, beta, tangential_restitution_from_beta(beta),
          sliding < w.beta0 ? Regime::gross_sliding : Regime::sticking};
}

CalibrationResult calibrate(const RestitutionData& data, const CalibrationOptions& options,
                            const CalibrationProgress& progress) {
  validate(data, options);
  const auto t0 = std::chrono::steady_clock::now();
  CalibrationResult out;
  out.data = data;
  out.options = options;
  out.errors_from_residuals = !data.has_errors();
  const auto sigma = sigmas(data);
  long impacts = 0;

  LeastSquaresProblem problem;
  problem.residuals = data.measurements();
  for (LsdParameter p : options.fit) {
    problem.lower.push_back(options.bounds[index(p)].lower);
    problem.upper.push_back(options.bounds[index(p)].upper);
  }
  problem.residual = [&](const std::vector<double>& x, std::vector<double>& r) {
    weighted_residuals(data, sigma, lsd_model(law_of(options, all_values(options, x)), options.contact, data.angle_deg),
                       r);
    impacts += static_cast<long>(data.rows());
  };
  std::vector<std::vector<double>> starts;
  if (options.global_start) {
    starts = grid_starts(problem, options, progress);
  } else {
    starts.emplace_back();
    for (LsdParameter p : options.fit) starts.back().push_back(options.start[index(p)]);
  }
  const auto fits = local_fits(problem, starts, progress);
  for (const auto& f : fits) {
    LocalMinimum m;
    m.values = all_values(options, f.x);
    m.chi2 = f.chi2;
    m.converged = f.converged;
    m.at_bound = std::any_of(f.at_bound.begin(), f.at_bound.end(), [](bool b) { return b; });
    m.iterations = f.iterations;
    out.minima.push_back(m);
  }
  const auto& best = fits.front();
  out.law = law_of(options, all_values(options, best.x));
  std::vector<std::string> names;
  for (LsdParameter p : options.fit) names.emplace_back(to_string(p));
  out.lsd =
      summarize(data, names, best, lsd_model(out.law, options.contact, data.angle_deg), out.errors_from_residuals);
  impacts += static_cast<long>(data.rows());
  if (options.walton) {
    out.walton = fit_walton(data, sigma, out.errors_from_residuals, out.lsd.model.front().e_n);
    out.comparison = compare_by_regime(data, sigma, out.lsd, out.walton->summary);
  }
  if (options.time_step) out.time_step = required_steps_per_tc(out.law, options.contact, *options.time_step, progress);
  out.impacts = impacts;
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace stickslip::collision
