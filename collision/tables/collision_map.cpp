#include "collision/tables/collision_map.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <ctime>
#include <sstream>

#include <omp.h>

#include "collision/tables/lookup.hpp"
#include "collision/tables/table.hpp"
#include "stickslip/version.hpp"

namespace stickslip::collision {

using contact::ContactKind;
using contact::ParameterError;

namespace {

void require_restitution_input(const contact::LsdParameters& law) {
  if (law.damping_input != contact::DampingInput::restitution)
    throw ParameterError("damping_input", std::string(contact::to_string(law.damping_input)),
                         "restitution (the tables are computed for a target e_n)");
}

std::string describe_law(const contact::LsdParameters& law) {
  return fmt::format("kappa={:.10g} mu={:.10g} e_n={:.10g} end_rule={} gamma_t_ratio={:.10g}", law.kappa, law.mu,
                     law.e_n, contact::to_string(law.end_rule), law.gamma_t_ratio);
}

std::string describe_integrator(const IntegratorSettings& is, const PhaseSeries& series, const MapGrid& grid,
                                const std::string& note) {
  std::string s(to_string(is.integrator));
  if (is.integrator == Integrator::verlet)
    s += fmt::format(
        " steps_per_tc={:g} resolved in the first-touch phase ({} phase nodes in {} step-count branches, linear in "
        "phase within a branch, bisected from {} per step to a midpoint miss <= {:g} or width {:g}{}{})",
        is.steps_per_tc, series.node_phases().size(), series.branch_count(), grid.phase_nodes, grid.phase_tolerance,
        grid.min_phase_width, note.empty() ? "" : "; ", note);
  else if (is.integrator != Integrator::reference)
    s += fmt::format(" rtol={:g} atol_scale={:g}", is.rtol, is.atol_scale);
  return s;
}

// The value after "name=" in the table's header lines, or NaN when absent.
double header_value(const std::string& metadata, const std::string& name) {
  const auto at = metadata.find(name + "=");
  if (at == std::string::npos) return std::nan("");
  try {
    return std::stod(metadata.substr(at + name.size() + 1));
  } catch (const std::exception&) {
    return std::nan("");
  }
}

// The header line starting with "# <key>:", without the "# ".
std::string header_line(const std::string& metadata, const std::string& key) {
  std::istringstream in(metadata);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("# " + key + ":", 0) == 0) return line.substr(2);
  return key + ": (not recorded)";
}

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

// One contact kind's series from compute_table with a phase-independent integrator (reference or
// cvode): its γ nodes (refined around the regime boundaries) and the reference regimes. The reference
// one's nodes and regimes are also those every phase node of a verlet map shares.
AngleSeries table_series(const contact::LsdParameters& law, ContactKind kind, const IntegratorSettings& integrator,
                         const MapGrid& grid) {
  TableGrid g = map_table_grid(law, integrator, grid);
  g.contacts = {kind};
  const Table t = compute_table(g);
  if (t.series.size() != 1) throw std::logic_error("compute_table returned no series for a contact kind");
  std::vector<double> angle, e_n, beta;
  for (const auto& r : t.rows) {
    angle.push_back(r.angle_deg);
    e_n.push_back(r.e_n);
    beta.push_back(r.beta);
  }
  return AngleSeries(std::move(angle), std::move(e_n), std::move(beta), t.series[0].boundaries_deg,
                     t.series[0].regimes);
}

// The verlet solver at each of `phases` and each γ node (without the appended 90° one): e_n and β,
// phase-major. In parallel; the first exception is rethrown after the OpenMP region (one must not leave it).
struct PhaseNodes {
  std::vector<double> e_n, beta;
};
PhaseNodes solve_phase_nodes(const ImpactSetup& setup, const IntegratorSettings& verlet,
                             const std::vector<double>& angles, const std::vector<double>& phases) {
  const std::size_t na = angles.size();
  PhaseNodes out{std::vector<double>(phases.size() * na), std::vector<double>(phases.size() * na)};
  std::exception_ptr failure;
#pragma omp parallel for schedule(dynamic, 16)
  for (std::size_t i = 0; i < out.e_n.size(); ++i) {
    try {
      ImpactSetup s = setup;
      s.angle_deg = angles[i % na];
      IntegratorSettings is = verlet;
      is.phase = phases[i / na];
      const ImpactResult r = solve_impact(s, is);
      out.e_n[i] = r.e_n;
      out.beta[i] = r.beta;
    } catch (...) {
#pragma omp critical(stickslip_map_failure)
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  return out;
}

// A verlet map's series of one contact kind: uniform phase nodes in each step-count branch, then each
// interval between two nodes of a branch bisected while linear interpolation in the phase misses the
// solver at its midpoint by more than grid.phase_tolerance in β or e_n at any γ node (β can change
// steeply within a branch where a step falls near the end of the repulsive force, t*, whose cap
// μ|F_n| then lets the last step slide).
PhaseSeries verlet_series(const contact::LsdParameters& law, ContactKind kind, const IntegratorSettings& verlet,
                          const MapGrid& grid, std::string* note) {
  TableGrid checked = map_table_grid(law, verlet, grid);
  checked.contacts = {kind};
  validate(checked);  // the verlet stability limit of this series, before any solve
  const AngleSeries ref = table_series(law, kind, IntegratorSettings{}, grid);
  ImpactSetup setup;
  setup.law = law;
  setup.contact = kind;
  const PhaseBranches branches = verlet_phase_branches(setup, verlet);
  std::vector<double> phases;
  std::vector<int> branch_of;
  place_phase_nodes(branches, grid.phase_nodes, phases, branch_of);
  const std::vector<double> angles(ref.node_angles_deg().begin(), ref.node_angles_deg().end() - 1);  // no 90° node
  const std::size_t na = angles.size();
  struct Node {
    double phase;
    int branch;
    std::vector<double> e_n, beta;
  };
  std::vector<Node> nodes;
  const PhaseNodes first = solve_phase_nodes(setup, verlet, angles, phases);
  for (std::size_t p = 0; p < phases.size(); ++p) {
    const auto from = first.e_n.begin() + static_cast<long>(p * na);
    const auto from_b = first.beta.begin() + static_cast<long>(p * na);
    nodes.push_back(
        {phases[p], branch_of[p], {from, from + static_cast<long>(na)}, {from_b, from_b + static_cast<long>(na)}});
  }
  std::vector<std::pair<std::size_t, std::size_t>> open;  // intervals (node index, node index) to test
  for (std::size_t p = 0; p + 1 < nodes.size(); ++p)
    if (nodes[p].branch == nodes[p + 1].branch) open.emplace_back(p, p + 1);
  while (!open.empty() && nodes.size() < static_cast<std::size_t>(grid.max_phase_nodes)) {
    std::vector<double> mids;
    mids.reserve(open.size());
    for (const auto& [a, b] : open) mids.push_back(0.5 * (nodes[a].phase + nodes[b].phase));
    const PhaseNodes mid = solve_phase_nodes(setup, verlet, angles, mids);
    std::vector<std::pair<std::size_t, std::size_t>> next;
    for (std::size_t k = 0; k < open.size(); ++k) {
      const auto [a, b] = open[k];
      Node m{mids[k], nodes[a].branch, {}, {}};
      double miss = 0.0;
      for (std::size_t i = 0; i < na; ++i) {
        m.e_n.push_back(mid.e_n[k * na + i]);
        m.beta.push_back(mid.beta[k * na + i]);
        miss = std::max({miss, std::abs(m.beta[i] - 0.5 * (nodes[a].beta[i] + nodes[b].beta[i])),
                         std::abs(m.e_n[i] - 0.5 * (nodes[a].e_n[i] + nodes[b].e_n[i]))});
      }
      nodes.push_back(std::move(m));
      if (miss > grid.phase_tolerance && nodes[b].phase - nodes[a].phase > grid.min_phase_width) {
        next.emplace_back(a, nodes.size() - 1);
        next.emplace_back(nodes.size() - 1, b);
      }
    }
    open = std::move(next);
  }
  if (!open.empty())
    *note = "phase refinement stopped at max_phase_nodes = " + std::to_string(grid.max_phase_nodes) + " with " +
            std::to_string(open.size()) + " intervals above phase_tolerance";
  std::sort(nodes.begin(), nodes.end(), [](const Node& x, const Node& y) { return x.phase < y.phase; });
  std::vector<AngleSeries> series;
  phases.clear();
  branch_of.clear();
  for (auto& n : nodes) {
    phases.push_back(n.phase);
    branch_of.push_back(n.branch);
    series.emplace_back(angles, std::move(n.e_n), std::move(n.beta), ref.boundaries_deg(), ref.regimes());
  }
  return PhaseSeries(std::move(phases), std::move(branch_of), std::move(series));
}

PhaseSeries series_of(const contact::LsdParameters& law, ContactKind kind, const IntegratorSettings& integrator,
                      const MapGrid& grid, std::string* note) {
  if (integrator.integrator == Integrator::verlet) return verlet_series(law, kind, integrator, grid, note);
  return PhaseSeries(table_series(law, kind, integrator, grid));
}

}  // namespace

CollisionMap::CollisionMap(PhaseSeries pair, PhaseSeries wall, std::string provenance, double cpu_seconds)
    : pair_(std::move(pair)),
      wall_(std::move(wall)),
      provenance_(std::move(provenance)),
      build_cpu_seconds_(cpu_seconds) {}

double map_grazing_gap_deg(const contact::LsdParameters& law, const MapGrid& grid) {
  contact::validate(law);
  // The γ → 90° end bridges to β = −1 on Walton's line (angle_series.hpp): the last node must slide.
  // Friction strong enough (large μ, or a soft tangential spring) keeps a contact sticking closer to
  // grazing: 90° − γ_onset ∝ 1/μ. The gap shrinks tenfold until both kinds slide there.
  auto slides = [&](double gap) {
    for (ContactKind kind : {ContactKind::pair, ContactKind::wall}) {
      ImpactSetup s;
      s.law = law;
      s.contact = kind;
      s.angle_deg = 90.0 - gap;
      const ImpactResult r = solve_impact(s, IntegratorSettings{});
      if (!bridges_to_grazing(r.regime, r.beta)) return false;
    }
    return true;
  };
  for (double gap = grid.grazing_gap_deg; gap >= kMinGrazingGapDeg * (1 - 1e-9); gap *= 0.1)
    if (slides(gap)) return gap;
  throw ParameterError(
      "mu", law.mu,
      "a friction that slides before grazing incidence: at kappa = " + ParameterError::format(law.kappa) +
          " the contacts still stick at 90 - " + ParameterError::format(kMinGrazingGapDeg) +
          " deg, the map's closest node to grazing (90 deg - gamma of the sliding onset falls as 1/mu)");
}

TableGrid map_table_grid(const contact::LsdParameters& law, const IntegratorSettings& integrator, const MapGrid& grid) {
  contact::validate(law);
  require_restitution_input(law);
  if (!std::isfinite(grid.step_deg) || grid.step_deg <= 0 || grid.step_deg > 90)
    throw ParameterError("map step", grid.step_deg, "(0, 90] degrees");
  if (!std::isfinite(grid.grazing_fraction) || grid.grazing_fraction <= 0 || grid.grazing_fraction > 1)
    throw ParameterError("map grazing_fraction", grid.grazing_fraction, "(0, 1]");
  if (!std::isfinite(grid.grazing_gap_deg) || grid.grazing_gap_deg < 1e-6 || grid.grazing_gap_deg >= 90)
    throw ParameterError("map grazing_gap", grid.grazing_gap_deg, "[1e-6, 90) degrees");
  TableGrid g;
  g.kappa = {law.kappa};
  g.mu = {law.mu};
  g.e_n = {law.e_n};
  g.end_rules = {law.end_rule};
  g.contacts = {ContactKind::pair, ContactKind::wall};
  g.integrator = integrator;
  g.gamma_t_ratio = law.gamma_t_ratio;
  g.k_n = law.k_n;
  g.refine_window_deg = grid.refine_window_deg;
  g.refine_step_deg = grid.refine_step_deg;
  const double last = 90.0 - map_grazing_gap_deg(law, grid);
  for (double a = 0.0; a < last - 1e-9;) {
    g.angles_deg.push_back(a);
    a = std::min(a + grid.step_deg, a + grid.grazing_fraction * (90.0 - a));
  }
  g.angles_deg.push_back(last);  // then the γ = 90° limit node of AngleSeries
  return g;
}

CollisionMap CollisionMap::build(const contact::LsdParameters& law, const IntegratorSettings& integrator,
                                 const MapGrid& grid) {
  return build(law, integrator, integrator, grid);
}

CollisionMap CollisionMap::build(const contact::LsdParameters& law, const IntegratorSettings& pair_integrator,
                                 const IntegratorSettings& wall_integrator, const MapGrid& grid) {
  const double c0 = cpu_seconds();
  if (!(grid.phase_nodes >= 2 && grid.phase_nodes <= grid.max_phase_nodes && grid.max_phase_nodes <= 65536))
    throw ParameterError("map phase_nodes", grid.phase_nodes, "[2, max_phase_nodes <= 65536] per step");
  if (!(grid.phase_tolerance > 0) || !(grid.min_phase_width > 0 && grid.min_phase_width < 1))
    throw ParameterError("map phase_tolerance", grid.phase_tolerance, "> 0, with min_phase_width in (0, 1)");
  const double last = map_table_grid(law, pair_integrator, grid).angles_deg.back();
  std::string pair_note, wall_note;
  PhaseSeries pair = series_of(law, ContactKind::pair, pair_integrator, grid, &pair_note);
  PhaseSeries wall = series_of(law, ContactKind::wall, wall_integrator, grid, &wall_note);

  std::string p = fmt::format(
      "collision map (computed): integrator pair {}, wall {}; gamma nodes from 0 to {:g} deg spaced min({:g} deg, "
      "{:g} (90 deg - gamma))",
      describe_integrator(pair_integrator, pair, grid, pair_note),
      describe_integrator(wall_integrator, wall, grid, wall_note), last, grid.step_deg, grid.grazing_fraction);
  if (grid.refine_step_deg > 0)
    p += fmt::format(
        " + boundary and +-{:g} deg at {:g} deg around each regime boundary (reference, bisected to 1e-9 deg)",
        grid.refine_window_deg, grid.refine_step_deg);
  p += fmt::format(
      ", beta(90 deg) = -1 limit; Steffen interpolation within each regime; regimes of the reference map; {}; "
      "code_version {}",
      describe_law(law), kVersion);
  return CollisionMap(std::move(pair), std::move(wall), std::move(p), cpu_seconds() - c0);
}

CollisionMap CollisionMap::from_csv(const std::string& table_path, const contact::LsdParameters& law) {
  const double c0 = cpu_seconds();
  contact::validate(law);
  require_restitution_input(law);
  const BetaLookup table = BetaLookup::from_csv(table_path);
  const double table_gamma_t = header_value(table.metadata(), "gamma_t_ratio");
  if (!(std::abs(table_gamma_t - law.gamma_t_ratio) <= 1e-12 * std::max(1.0, law.gamma_t_ratio)))
    throw ParameterError("gamma_t_ratio", law.gamma_t_ratio,
                         "the table's gamma_t_ratio = " + std::to_string(table_gamma_t) + " (" + table_path + ")");
  const std::string integrator = header_line(table.metadata(), "integrator");
  if (integrator.find("verlet") != std::string::npos)
    throw ParameterError("event_table", table_path,
                         "a table of the reference or cvode solver: a verlet table holds means over first-touch "
                         "phases, which no contact of the DEM has (event_map = verlet builds the phase-resolved map)");
  BetaLookup::Key key{law.kappa, law.mu, law.e_n, law.end_rule, ContactKind::pair};
  PhaseSeries pair(table.series(key));
  key.contact = ContactKind::wall;
  PhaseSeries wall(table.series(key));
  std::string p = fmt::format(
      "collision map (table {}): {}; {}; table {}; beta(90 deg) = -1 limit; Steffen interpolation within each "
      "regime; regimes from the rows; {}; code_version {}",
      table_path, integrator, header_line(table.metadata(), "refinement"),
      header_line(table.metadata(), "code_version"), describe_law(law), kVersion);
  return CollisionMap(std::move(pair), std::move(wall), std::move(p), cpu_seconds() - c0);
}

const AngleSeries& CollisionMap::series(ContactKind kind) const {
  const PhaseSeries& s = phased(kind);
  if (s.phase_resolved())
    throw std::logic_error("collision map: the series of a phase-resolved (verlet) map depends on the phase");
  return s.node_series().front();
}

}  // namespace stickslip::collision
