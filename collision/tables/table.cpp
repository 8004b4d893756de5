#include "collision/tables/table.hpp"

#include "collision/solver/integrators.hpp"
#include "common/csv.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <numbers>
#include <ostream>

namespace stickslip::collision {

using contact::ParameterError;

std::string_view to_string(AngleDistribution d) { return d == AngleDistribution::flux ? "flux" : "uniform"; }

AngleDistribution angle_distribution_from_string(std::string_view s) {
  if (s == "flux") return AngleDistribution::flux;
  if (s == "uniform") return AngleDistribution::uniform;
  throw ParameterError("angle_distribution", std::string(s), "flux | uniform");
}

TableGrid paper_grid() {
  TableGrid g;
  g.kappa = {2.0 / 7.0, 0.67, 0.75, 0.95};
  g.mu = {0, 0.01, 0.05, 0.1, 0.2, 0.3, 0.5, 1, 2, 5, 10};
  g.e_n = {0.85, 0.9, 0.95, 1.0};
  for (int i = 1; i < 180; ++i) g.angles_deg.push_back(0.5 * i);
  g.contacts = {contact::ContactKind::pair, contact::ContactKind::wall};
  return g;
}

void validate(const TableGrid& g) {
  auto nonempty = [](const char* name, std::size_t n) {
    if (n == 0) throw ParameterError(name, "empty list", "at least one value");
  };
  nonempty("kappa", g.kappa.size());
  nonempty("mu", g.mu.size());
  nonempty("e_n", g.e_n.size());
  nonempty("angles", g.angles_deg.size());
  nonempty("end_rule", g.end_rules.size());
  nonempty("contact", g.contacts.size());
  if (g.verlet_phases < 1 || g.verlet_phases > 4096) throw ParameterError("phases", g.verlet_phases, "[1, 4096]");
  if (!std::isfinite(g.refine_window_deg) || g.refine_window_deg < 0 || g.refine_window_deg > 90)
    throw ParameterError("refine_window", g.refine_window_deg, "[0, 90] degrees");
  const double finest = std::max(kMinRefineStepDeg, g.refine_window_deg / kMaxRefinePerBoundary);
  if (!std::isfinite(g.refine_step_deg) || g.refine_step_deg < 0 ||
      (g.refine_step_deg > 0 && (g.refine_step_deg < finest || g.refine_step_deg > 90)))
    throw ParameterError("refine_step", g.refine_step_deg,
                         "0 (no refinement) or [" + ParameterError::format(finest) +
                             ", 90] degrees (at most 1e4 angles per boundary, none finer than 1e-9)");
  if (g.angles_deg.size() > kMaxTableAngles)
    throw ParameterError("angles", std::to_string(g.angles_deg.size()) + " angles",
                         "at most " + std::to_string(kMaxTableAngles));
  const double series = double(g.kappa.size()) * g.mu.size() * g.e_n.size() * g.end_rules.size() * g.contacts.size();
  if (series * g.angles_deg.size() > kMaxTableRows)
    throw ParameterError(
        "grid", ParameterError::format(series) + " series x " + std::to_string(g.angles_deg.size()) + " angles",
        "at most 1e7 rows (split the table)");
  // Each law and angle is checked by the impact solver's own validation before any work starts.
  ImpactSetup probe;
  probe.law.gamma_t_ratio = g.gamma_t_ratio;
  probe.law.k_n = g.k_n;
  for (double k : g.kappa) {
    probe.law.kappa = k;
    contact::validate(probe.law);
  }
  probe.law.kappa = g.kappa.front();
  for (double m : g.mu) {
    probe.law.mu = m;
    contact::validate(probe.law);
  }
  for (double e : g.e_n) {
    probe.law.e_n = e;
    contact::validate(probe.law);
  }
  for (double a : g.angles_deg) {
    probe.angle_deg = a;
    validate(probe);
  }
  // The reference solver's sample budget depends on κ, e_n and the contact (not the angle): every
  // combination, or a later κ of the list was refused in the middle of the sweep.
  for (auto c : g.contacts)
    for (double k : g.kappa)
      for (double e : g.e_n) {
        ImpactSetup s = probe;
        s.contact = c, s.law.kappa = k, s.law.e_n = e;
        validate(s);
      }
  validate(g.integrator);
  // Velocity Verlet's stability limit depends on the series (κ, μ, e_n, end rule, contact): checked
  // for each here, so that no impact of the sweep is refused in the middle of it.
  if (g.integrator.integrator == Integrator::verlet)
    for (auto rule : g.end_rules)
      for (auto c : g.contacts)
        for (double k : g.kappa)
          for (double m : g.mu)
            for (double e : g.e_n) {
              ImpactSetup s;
              s.law.kappa = k, s.law.mu = m, s.law.e_n = e, s.law.end_rule = rule, s.contact = c;
              s.law.gamma_t_ratio = g.gamma_t_ratio, s.law.k_n = g.k_n;
              validate_verlet_stability(s, g.integrator);
            }
}

std::vector<double> angle_range(double start, double stop, double step) {
  if (!std::isfinite(start) || start < 0 || start >= 90)
    throw ParameterError("angle_range start", start, "[0, 90) degrees");
  if (!std::isfinite(stop) || stop < start || stop >= 90)
    throw ParameterError("angle_range stop", stop, "[start, 90) degrees");
  if (!std::isfinite(step) || step <= 0 || (stop - start) / step + 1 > double(kMaxTableAngles))
    throw ParameterError("angle_range step", step,
                         "> 0 with at most " + std::to_string(kMaxTableAngles) + " angles from start to stop");
  std::vector<double> a;
  for (double x = start; x <= stop + 1e-9; x += step) a.push_back(x);
  return a;
}

namespace {

struct SeriesKey {
  double kappa, mu, e_n;
  contact::EndRule rule;
  contact::ContactKind contact;
};

ImpactSetup setup_for(const TableGrid& g, const SeriesKey& k, double angle) {
  ImpactSetup s;
  s.law.kappa = k.kappa;
  s.law.mu = k.mu;
  s.law.e_n = k.e_n;
  s.law.end_rule = k.rule;
  s.law.gamma_t_ratio = g.gamma_t_ratio;
  s.law.k_n = g.k_n;
  s.contact = k.contact;
  s.angle_deg = angle;
  return s;
}

Regime reference_regime(const TableGrid& g, const SeriesKey& k, double angle) {
  return solve_impact(setup_for(g, k, angle), IntegratorSettings{}).regime;
}

double distribution_mass(AngleDistribution d, double a_deg, double b_deg) {
  const double a = a_deg * std::numbers::pi / 180, b = b_deg * std::numbers::pi / 180;
  if (d == AngleDistribution::flux) return 0.5 * (std::cos(2 * a) - std::cos(2 * b));  // ∫ sin 2γ dγ
  return (b - a) / (0.5 * std::numbers::pi);
}

SeriesSummary summarise(const TableGrid& g, const SeriesKey& k, const std::vector<double>& angles) {
  SeriesSummary s{k.kappa, k.mu, k.e_n, k.rule, k.contact, {}, {}, 0, 0};
  Regime prev = reference_regime(g, k, angles.front());
  s.regimes.push_back(prev);
  for (std::size_t i = 1; i < angles.size(); ++i) {
    const Regime cur = reference_regime(g, k, angles[i]);
    if (cur == prev) continue;
    double lo = angles[i - 1], hi = angles[i];
    while (hi - lo > 1e-9) {  // the regime at lo is prev
      const double mid = 0.5 * (lo + hi);
      (reference_regime(g, k, mid) == prev ? lo : hi) = mid;
    }
    s.boundaries_deg.push_back(0.5 * (lo + hi));
    s.regimes.push_back(cur);
    prev = cur;
  }
  // Regime fractions: the regime below the first angle is taken to hold down to γ = 0.
  double lo = 0.0;
  for (std::size_t i = 0; i < s.regimes.size(); ++i) {
    const double hi = i < s.boundaries_deg.size() ? s.boundaries_deg[i] : 90.0;
    const double mass = distribution_mass(g.distribution, lo, hi);
    if (s.regimes[i] == Regime::gross_sliding) s.gross_sliding_fraction += mass;
    if (s.regimes[i] == Regime::sticking) s.sticking_fraction += mass;
    lo = hi;
  }
  return s;
}

std::vector<double> refined_angles(const TableGrid& g, const SeriesSummary& s) {
  std::vector<double> a = g.angles_deg;
  if (g.refine_step_deg > 0) {
    for (double b : s.boundaries_deg) {
      a.push_back(b);
      for (double d = g.refine_step_deg; d <= g.refine_window_deg + 1e-12; d += g.refine_step_deg) {
        if (b - d > 0) a.push_back(b - d);
        if (b + d < 90) a.push_back(b + d);
      }
    }
  }
  std::sort(a.begin(), a.end());
  a.erase(std::unique(a.begin(), a.end(), [](double x, double y) { return std::abs(x - y) < 1e-9; }), a.end());
  return a;
}

TableRow row_for(const TableGrid& g, const SeriesKey& k, const SeriesSummary& s, double angle, long& impacts) {
  TableRow row{k.kappa, k.mu, k.e_n, k.rule, k.contact, angle, 0, 0, 0, 0, Regime::gross_sliding, 0, 0};
  // Reference regime from the boundaries (exact to 1e-9°).
  std::size_t idx = 0;
  while (idx < s.boundaries_deg.size() && angle >= s.boundaries_deg[idx]) ++idx;
  row.regime = s.regimes[idx];
  const ImpactSetup setup = setup_for(g, k, angle);
  const int phases = g.integrator.integrator == Integrator::verlet ? g.verlet_phases : 1;
  double sum_e = 0, sum_b = 0, sum_e2 = 0, sum_b2 = 0, sum_f = 0, sum_d = 0;
  for (int p = 0; p < phases; ++p) {
    IntegratorSettings is = g.integrator;
    is.phase = (p + 0.5) / phases;
    if (phases == 1) is.phase = g.integrator.phase;
    const auto r = solve_impact(setup, is);
    ++impacts;
    sum_e += r.e_n;
    sum_b += r.beta;
    sum_e2 += r.e_n * r.e_n;
    sum_b2 += r.beta * r.beta;
    sum_f += r.sliding_fraction;
    sum_d += r.contact_duration_over_tc;
  }
  row.e_n = sum_e / phases;
  row.beta = sum_b / phases;
  row.e_n_phase_std = phases > 1 ? std::sqrt(std::max(0.0, sum_e2 / phases - row.e_n * row.e_n)) : 0.0;
  row.beta_phase_std = phases > 1 ? std::sqrt(std::max(0.0, sum_b2 / phases - row.beta * row.beta)) : 0.0;
  row.sliding_fraction = sum_f / phases;
  row.contact_duration_over_tc = sum_d / phases;
  return row;
}

}  // namespace

Table compute_table(const TableGrid& grid, const Progress& progress) {
  validate(grid);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<SeriesKey> keys;
  for (auto rule : grid.end_rules)
    for (auto c : grid.contacts)
      for (double k : grid.kappa)
        for (double m : grid.mu)
          for (double e : grid.e_n) keys.push_back({k, m, e, rule, c});
  Table t;
  t.grid = grid;
  t.series.resize(keys.size());
  std::vector<std::vector<TableRow>> rows(keys.size());
  std::atomic<long> done{0}, impacts{0};
  std::sort(t.grid.angles_deg.begin(), t.grid.angles_deg.end());
  // An exception must not leave an OpenMP region (that aborts the program): the first one is kept,
  // the remaining series are skipped, and it is rethrown after the region.
  std::exception_ptr failure;
  std::atomic<bool> failed{false};
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (failed.load()) continue;
    try {
      t.series[i] = summarise(t.grid, keys[i], t.grid.angles_deg);
      long n = 0;
      for (double a : refined_angles(t.grid, t.series[i]))
        rows[i].push_back(row_for(t.grid, keys[i], t.series[i], a, n));
      impacts += n;
      const long d = ++done;
      if (progress && omp_get_thread_num() == 0 && d < static_cast<long>(keys.size()))
        progress(d, static_cast<long>(keys.size()));
    } catch (...) {
#pragma omp critical(stickslip_table_failure)
      if (!failure) failure = std::current_exception();
      failed = true;
    }
  }
  if (failure) std::rethrow_exception(failure);
  if (progress) progress(static_cast<long>(keys.size()), static_cast<long>(keys.size()));
  for (auto& r : rows) t.rows.insert(t.rows.end(), r.begin(), r.end());
  t.impacts = impacts;
  t.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return t;
}

namespace {
void write_metadata(std::ostream& out, const Table& t, const Provenance& meta, const char* what) {
  const auto& g = t.grid;
  out << "# stickslip " << what << "\n";
  out << "# code_version: " << meta.version << "\n";
  out << "# command: " << meta.command_line << "\n";
  out << "# integrator: " << to_string(g.integrator.integrator);
  if (g.integrator.integrator == Integrator::verlet)
    out << " steps_per_tc=" << g.integrator.steps_per_tc << " phases=" << g.verlet_phases
        << " (mean over first-touch phases (p+0.5)/phases of a step; *_phase_std = spread over phases)";
  else if (g.integrator.integrator != Integrator::reference)
    out << " rtol=" << g.integrator.rtol << " atol_scale=" << g.integrator.atol_scale;
  else
    out << " (event-located closed-form pieces; error ~1e-12 in beta)";
  out << "\n";
  out << "# model: LSD, gran/hooke/history cap semantics, solid spheres (I = m d^2/10), frozen normal (small-overlap "
         "limit), e_n target calibrated per contact m_eff, gamma_t_ratio="
      << g.gamma_t_ratio << ", k_n=" << g.k_n << " (outcome independent of k_n and speed)\n";
  out << "# regime: of the reference map; boundaries bisected to 1e-9 deg; angle_distribution for fractions: "
      << to_string(g.distribution) << (g.distribution == AngleDistribution::flux ? " (P = sin 2 gamma)" : " (P = 2/pi)")
      << "\n";
  out << "# refinement: +-" << g.refine_window_deg << " deg around each boundary at " << g.refine_step_deg << " deg\n";
  out << "# impacts: " << t.impacts << ", wall_seconds: " << t.wall_seconds << "\n";
}
}  // namespace

namespace {
// The columns of each file (common/csv.hpp: a header and its rows from one list).
const csv::Columns<TableRow>& table_columns() {
  using csv::Buffer;
  static const csv::Columns<TableRow> columns = {
      {"kappa", [](Buffer& o, const TableRow& r) { csv::general(o, r.kappa, 10); }},
      {"mu", [](Buffer& o, const TableRow& r) { csv::general(o, r.mu, 10); }},
      {"e_n_target", [](Buffer& o, const TableRow& r) { csv::general(o, r.e_n_target, 10); }},
      {"end_rule", [](Buffer& o, const TableRow& r) { csv::text(o, contact::to_string(r.end_rule)); }},
      {"contact", [](Buffer& o, const TableRow& r) { csv::text(o, contact::to_string(r.contact)); }},
      {"angle_deg", [](Buffer& o, const TableRow& r) { csv::general(o, r.angle_deg, 15); }},
      {"e_n", [](Buffer& o, const TableRow& r) { csv::general(o, r.e_n, 12); }},
      {"beta", [](Buffer& o, const TableRow& r) { csv::general(o, r.beta, 12); }},
      {"e_n_phase_std", [](Buffer& o, const TableRow& r) { csv::general(o, r.e_n_phase_std, 4); }},
      {"beta_phase_std", [](Buffer& o, const TableRow& r) { csv::general(o, r.beta_phase_std, 4); }},
      {"regime", [](Buffer& o, const TableRow& r) { csv::text(o, to_string(r.regime)); }},
      {"sliding_fraction", [](Buffer& o, const TableRow& r) { csv::general(o, r.sliding_fraction, 8); }},
      {"contact_duration_over_tc",
       [](Buffer& o, const TableRow& r) { csv::general(o, r.contact_duration_over_tc, 10); }},
  };
  return columns;
}

const csv::Columns<SeriesSummary>& series_columns() {
  using csv::Buffer;
  static const csv::Columns<SeriesSummary> columns = {
      {"kappa", [](Buffer& o, const SeriesSummary& s) { csv::general(o, s.kappa, 10); }},
      {"mu", [](Buffer& o, const SeriesSummary& s) { csv::general(o, s.mu, 10); }},
      {"e_n_target", [](Buffer& o, const SeriesSummary& s) { csv::general(o, s.e_n_target, 10); }},
      {"end_rule", [](Buffer& o, const SeriesSummary& s) { csv::text(o, contact::to_string(s.end_rule)); }},
      {"contact", [](Buffer& o, const SeriesSummary& s) { csv::text(o, contact::to_string(s.contact)); }},
      {"gross_sliding_fraction", [](Buffer& o, const SeriesSummary& s) { csv::fixed(o, s.gross_sliding_fraction, 8); }},
      {"sticking_fraction", [](Buffer& o, const SeriesSummary& s) { csv::fixed(o, s.sticking_fraction, 8); }},
      {"regimes",
       [](Buffer& o, const SeriesSummary& s) {
         for (std::size_t i = 0; i < s.regimes.size(); ++i)
           csv::text(o, i ? ";" : ""), csv::text(o, to_string(s.regimes[i]));
       }},
      {"boundaries_deg",
       [](Buffer& o, const SeriesSummary& s) {
         for (std::size_t i = 0; i < s.boundaries_deg.size(); ++i)
           csv::text(o, i ? ";" : ""), csv::fixed(o, s.boundaries_deg[i], 9);
       }},
  };
  return columns;
}

template <class Row>
void write_rows(std::ostream& out, const csv::Columns<Row>& columns, const std::vector<Row>& rows) {
  out << csv::header(columns);
  csv::Buffer buf;
  for (const Row& r : rows) {
    buf.clear();
    csv::append_row(buf, columns, r);
    out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  }
}
}  // namespace

void write_table_csv(std::ostream& out, const Table& t, const Provenance& meta) {
  write_metadata(out, t, meta, "beta table");
  write_rows(out, table_columns(), t.rows);
}

void write_series_csv(std::ostream& out, const Table& t, const Provenance& meta) {
  write_metadata(out, t, meta, "regime boundaries");
  write_rows(out, series_columns(), t.series);
}

}  // namespace stickslip::collision
