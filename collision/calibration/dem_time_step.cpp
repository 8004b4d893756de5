// The DEM time step a law needs (dem_time_step.hpp).
#include "collision/calibration/dem_time_step.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "collision/solver/integrators.hpp"

namespace stickslip::collision {

void validate(const DtSearchOptions& o) {
  if (!(std::isfinite(o.tolerance) && o.tolerance > 0 && o.tolerance < 1))
    throw ParameterError("--dt-tolerance", o.tolerance, "(0, 1)");
  if (!(o.min_angle_deg > 0 && o.min_angle_deg <= o.max_angle_deg && o.max_angle_deg < 90))
    throw ParameterError("dt angle range", o.min_angle_deg, "0 < min <= max < 90 degrees");
  if (o.angles < 1 || o.angles > 1000) throw ParameterError("dt angles", o.angles, "1 ... 1000");
  if (o.phases < 1 || o.phases > 1000) throw ParameterError("dt phases", o.phases, "1 ... 1000");
  if (!(o.max_steps_per_tc >= 10 && o.max_steps_per_tc <= 1e6))
    throw ParameterError("--max-steps-per-tc", o.max_steps_per_tc, "[10, 1e6]");
}

std::vector<double> steps_ladder(double max_steps_per_tc) {
  std::vector<double> n;
  for (double decade = 10; decade <= max_steps_per_tc; decade *= 10)
    for (double f : {1.0, 1.4, 2.0, 3.0, 5.0, 7.0})
      if (decade * f <= max_steps_per_tc * (1 + 1e-12)) n.push_back(std::round(decade * f));
  return n;
}

namespace {

std::vector<double> check_angles(const DtSearchOptions& o) {
  std::vector<double> a;
  a.reserve(static_cast<std::size_t>(std::max(0, o.angles)));
  for (int i = 0; i < o.angles; ++i)
    a.push_back(o.angles == 1 ? o.min_angle_deg
                              : o.min_angle_deg + (o.max_angle_deg - o.min_angle_deg) * i / (o.angles - 1.0));
  return a;
}

// The worst |Δβ|, |Δe_n| of Verlet at N steps per t_c over the angles and phases.
DtRung evaluate_rung(const ImpactSetup& base, const std::vector<double>& angles,
                     const std::vector<ImpactResult>& reference, double steps_per_tc, int phases) {
  DtRung rung;
  rung.steps_per_tc = steps_per_tc;
  const long cases = static_cast<long>(angles.size()) * phases;
  std::vector<double> db(cases), de(cases);
#pragma omp parallel for schedule(dynamic, 4)
  for (long c = 0; c < cases; ++c) {
    ImpactSetup s = base;
    s.angle_deg = angles[c / phases];
    IntegratorSettings v;
    v.integrator = Integrator::verlet;
    v.steps_per_tc = steps_per_tc;
    v.phase = static_cast<double>(c % phases) / phases;
    const auto r = solve_impact(s, v);
    db[c] = std::abs(r.beta - reference[c / phases].beta);
    de[c] = std::abs(r.e_n - reference[c / phases].e_n);
  }
  double worst = -1;
  for (long c = 0; c < cases; ++c) {
    rung.max_beta_error = std::max(rung.max_beta_error, db[c]);
    rung.max_e_n_error = std::max(rung.max_e_n_error, de[c]);
    if (std::max(db[c], de[c]) > worst) {
      worst = std::max(db[c], de[c]);
      rung.worst_angle_deg = angles[c / phases];
    }
  }
  return rung;
}

}  // namespace

DtSearchResult required_steps_per_tc(const contact::LsdParameters& law, contact::ContactKind contact,
                                     const DtSearchOptions& options, const CalibrationProgress& progress) {
  validate(options);
  const auto t0 = std::chrono::steady_clock::now();
  DtSearchResult out;
  out.options = options;
  ImpactSetup base;
  base.law = law;
  base.contact = contact;
  validate(base);
  out.t_c = contact::timescales(law, contact).contact_duration(law.end_rule);
  const auto angles = check_angles(options);
  std::vector<ImpactResult> reference;
  for (double a : angles) {
    ImpactSetup s = base;
    s.angle_deg = a;
    reference.push_back(solve_impact(s, IntegratorSettings{}));
  }
  const double n_min = verlet_min_steps_per_tc(base);
  int passes_in_a_row = 0;
  double first_pass = 0.0;
  const auto ladder = steps_ladder(options.max_steps_per_tc);
  for (double n : ladder) {
    if (progress) progress("time step", static_cast<long>(out.ladder.size()), static_cast<long>(ladder.size()));
    if (n <= n_min) {
      DtRung unstable;
      unstable.steps_per_tc = n;
      unstable.stable = false;
      out.ladder.push_back(unstable);
      continue;
    }
    out.ladder.push_back(evaluate_rung(base, angles, reference, n, options.phases));
    const auto& r = out.ladder.back();
    const bool pass = r.max_beta_error <= options.tolerance && r.max_e_n_error <= options.tolerance;
    if (!pass) {
      passes_in_a_row = 0;
      continue;
    }
    if (passes_in_a_row++ == 0) first_pass = n;
    if (passes_in_a_row == 3) {
      out.reached = true;
      break;
    }
  }
  // The finest rungs may pass without two finer ones to confirm them: then the first of them counts.
  if (!out.reached && passes_in_a_row > 0) out.reached = true;
  if (out.reached) {
    out.steps_per_tc = first_pass;
    out.dt = out.t_c / first_pass;
  }
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace stickslip::collision
