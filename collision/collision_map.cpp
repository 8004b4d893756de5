#include "collision/collision_map.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <sstream>

#include "collision/lookup.hpp"
#include "collision/table.hpp"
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
  std::ostringstream s;
  s.precision(10);
  s << "kappa=" << law.kappa << " mu=" << law.mu << " e_n=" << law.e_n << " end_rule=" << contact::to_string(law.end_rule)
    << " gamma_t_ratio=" << law.gamma_t_ratio;
  return s.str();
}

std::string describe_integrator(const IntegratorSettings& is, int phases) {
  std::ostringstream s;
  s << to_string(is.integrator);
  if (is.integrator == Integrator::verlet)
    s << " steps_per_tc=" << is.steps_per_tc << " phases=" << phases << " (mean over first-touch phases)";
  else if (is.integrator != Integrator::reference)
    s << " rtol=" << is.rtol << " atol_scale=" << is.atol_scale;
  return s.str();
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

}  // namespace

CollisionMap::CollisionMap(AngleSeries pair, AngleSeries wall, std::string provenance, double cpu_seconds)
    : pair_(std::move(pair)), wall_(std::move(wall)), provenance_(std::move(provenance)),
      build_cpu_seconds_(cpu_seconds) {}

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
  g.verlet_phases = grid.verlet_phases;
  g.gamma_t_ratio = law.gamma_t_ratio;
  g.k_n = law.k_n;
  g.refine_window_deg = grid.refine_window_deg;
  g.refine_step_deg = grid.refine_step_deg;
  const double last = 90.0 - grid.grazing_gap_deg;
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
  double last = 0.0;
  auto series_of = [&](ContactKind kind, const IntegratorSettings& integrator) {
    TableGrid g = map_table_grid(law, integrator, grid);
    g.contacts = {kind};
    last = g.angles_deg.back();
    const Table t = compute_table(g);
    std::vector<double> angle, e_n, beta;
    for (const auto& r : t.rows) {
      angle.push_back(r.angle_deg);
      e_n.push_back(r.e_n);
      beta.push_back(r.beta);
    }
    if (t.series.size() != 1) throw std::logic_error("compute_table returned no series for a contact kind");
    return AngleSeries(std::move(angle), std::move(e_n), std::move(beta), t.series[0].boundaries_deg,
                       t.series[0].regimes);
  };
  AngleSeries pair = series_of(ContactKind::pair, pair_integrator);
  AngleSeries wall = series_of(ContactKind::wall, wall_integrator);

  std::ostringstream p;
  p << "collision map (computed): integrator pair " << describe_integrator(pair_integrator, grid.verlet_phases)
    << ", wall " << describe_integrator(wall_integrator, grid.verlet_phases) << "; gamma nodes from 0 to " << last
    << " deg spaced min(" << grid.step_deg << " deg, " << grid.grazing_fraction << " (90 deg - gamma))";
  if (grid.refine_step_deg > 0)
    p << " + boundary and +-" << grid.refine_window_deg << " deg at " << grid.refine_step_deg
      << " deg around each regime boundary (reference, bisected to 1e-9 deg)";
  p << ", beta(90 deg) = -1 limit; Steffen interpolation within each regime; regimes of the reference map; " << describe_law(law)
    << "; code_version " << kVersion;
  return CollisionMap(std::move(pair), std::move(wall), p.str(), cpu_seconds() - c0);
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
  BetaLookup::Key key{law.kappa, law.mu, law.e_n, law.end_rule, ContactKind::pair};
  AngleSeries pair = table.series(key);
  key.contact = ContactKind::wall;
  AngleSeries wall = table.series(key);
  std::ostringstream p;
  p << "collision map (table " << table_path << "): " << header_line(table.metadata(), "integrator") << "; "
    << header_line(table.metadata(), "refinement") << "; table " << header_line(table.metadata(), "code_version")
    << "; beta(90 deg) = -1 limit; Steffen interpolation within each regime; regimes from the rows; " << describe_law(law)
    << "; code_version " << kVersion;
  return CollisionMap(std::move(pair), std::move(wall), p.str(), cpu_seconds() - c0);
}

}  // namespace stickslip::collision
