#pragma once
// β tables: a sweep of impacts over a parameter grid, regime boundaries in γ, and the fraction
// of collisions in gross sliding under an impact-angle distribution.
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "collision/solver/impact.hpp"
#include "common/provenance.hpp"

namespace stickslip::collision {

// Distribution of the impact angle γ over [0°, 90°) used for regime fractions.
enum class AngleDistribution {
  flux,     // P(γ) = sin 2γ: collisions of a dilute gas of non-rotating spheres (rate ∝ |g·n̂|)
  uniform,  // P(γ) = 2/π
};
std::string_view to_string(AngleDistribution d);
AngleDistribution angle_distribution_from_string(std::string_view s);  // throws ParameterError

struct TableGrid {
  std::vector<double> kappa, mu, e_n, angles_deg;
  std::vector<contact::EndRule> end_rules{contact::EndRule::overlap};
  std::vector<contact::ContactKind> contacts{contact::ContactKind::pair};
  IntegratorSettings integrator;  // verlet: phase-averaged over `verlet_phases` phases
  int verlet_phases = 16;
  double gamma_t_ratio = 0.0;
  double k_n = 1e8;
  double refine_window_deg = 0.5;  // around each regime boundary of the reference map ...
  double refine_step_deg = 0.05;   // ... add angles at this spacing (0 disables)
  AngleDistribution distribution = AngleDistribution::flux;
};

// Bounds that keep every table finite in time and memory (refused by name beyond them).
inline constexpr std::size_t kMaxTableAngles = 100000;  // angles of one series before refinement
inline constexpr double kMaxTableRows = 1e7;            // series × angles (≈ 1 GB of rows)
inline constexpr double kMaxRefinePerBoundary = 10000;  // refine_window / refine_step
inline constexpr double kMinRefineStepDeg = 1e-9;       // the boundaries' own bisection tolerance

void validate(const TableGrid& g);  // throws ParameterError

// start, start + step, … ≤ stop (degrees), refused by name unless 0 ≤ start ≤ stop < 90, step > 0 and
// at most kMaxTableAngles angles.
std::vector<double> angle_range(double start, double stop, double step);

// One table row: one parameter set and angle. For verlet the outcome is the mean over phases
// of the first touch within a step, with the standard deviation over phases.
struct TableRow {
  double kappa = 0, mu = 0, e_n_target = 0;
  contact::EndRule end_rule = contact::EndRule::overlap;
  contact::ContactKind contact = contact::ContactKind::pair;
  double angle_deg = 0;
  double e_n = 0, beta = 0;
  double e_n_phase_std = 0, beta_phase_std = 0;
  Regime regime = Regime::gross_sliding;  // of the reference map at this angle
  double sliding_fraction = 0;
  double contact_duration_over_tc = 0;
};

// Regime boundaries of one series (κ, μ, e_n, end rule, contact), located by bisection of the
// reference solver to 1e-9°, and the fraction of gross-sliding collisions.
struct SeriesSummary {
  double kappa = 0, mu = 0, e_n_target = 0;
  contact::EndRule end_rule = contact::EndRule::overlap;
  contact::ContactKind contact = contact::ContactKind::pair;
  std::vector<double> boundaries_deg;  // angles where the regime changes
  std::vector<Regime> regimes;         // regimes.size() == boundaries.size() + 1, from γ = 0 up
  double gross_sliding_fraction = 0;   // under the grid's angle distribution
  double sticking_fraction = 0;
};

struct Table {
  TableGrid grid;
  std::vector<TableRow> rows;
  std::vector<SeriesSummary> series;
  double wall_seconds = 0;
  long impacts = 0;
};

// Progress: called with (done, total) from the computing thread.
using Progress = std::function<void(long, long)>;
Table compute_table(const TableGrid& grid, const Progress& progress = {});

// Both files record the command and code version in their header.
void write_table_csv(std::ostream& out, const Table& t, const Provenance& meta);
void write_series_csv(std::ostream& out, const Table& t, const Provenance& meta);

// The paper's grid (issue "shipped tables"): κ ∈ {2/7, 0.67, 3/4, 0.95}, μ ∈ {0, …, 10},
// e_n ∈ {0.85, 0.9, 0.95, 1}, γ every 0.5° from 0.5° to 89.5°, pair and wall, overlap rule.
TableGrid paper_grid();

}  // namespace stickslip::collision
