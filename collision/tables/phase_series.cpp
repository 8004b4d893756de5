#include "collision/tables/phase_series.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace stickslip::collision {

PhaseSeries::PhaseSeries(AngleSeries series) : phases_{0.0}, branches_{0}, branch_first_{0, 1} {
  series_.push_back(std::move(series));
}

PhaseSeries::PhaseSeries(std::vector<double> node_phases, std::vector<int> node_branches,
                         std::vector<AngleSeries> series)
    : phases_(std::move(node_phases)), branches_(std::move(node_branches)), series_(std::move(series)) {
  if (phases_.empty() || phases_.size() != branches_.size() || phases_.size() != series_.size())
    throw std::invalid_argument("phase series: one branch and one angle series per phase node required");
  if (branches_.front() != 0) throw std::invalid_argument("phase series: the first node must be in branch 0");
  for (std::size_t i = 0; i < phases_.size(); ++i) {
    if (!(phases_[i] >= 0.0 && phases_[i] < 1.0)) throw std::invalid_argument("phase series: node phases in [0, 1)");
    if (i > 0 && !(phases_[i] > phases_[i - 1])) throw std::invalid_argument("phase series: phases must increase");
    if (i > 0 && branches_[i] != branches_[i - 1] && branches_[i] != branches_[i - 1] + 1)
      throw std::invalid_argument("phase series: branches must be consecutive");
    if (series_[i].boundaries_deg() != series_[0].boundaries_deg() || series_[i].regimes() != series_[0].regimes())
      throw std::invalid_argument("phase series: all nodes must share one set of regime intervals");
  }
  for (std::size_t i = 0; i < phases_.size(); ++i)
    if (i == 0 || branches_[i] != branches_[i - 1]) branch_first_.push_back(i);
  branch_first_.push_back(phases_.size());
}

AngleSeries::Point PhaseSeries::at(double angle_deg, double phase) const {
  if (series_.size() == 1) return series_[0].at(angle_deg);
  const double p = phase - std::floor(phase);
  // The branch: the last one whose first node is at or below p (p below node 0 cannot happen: it is at 0).
  std::size_t b = 0;
  while (b + 2 < branch_first_.size() && phases_[branch_first_[b + 1]] <= p) ++b;
  const std::size_t lo = branch_first_[b], hi = branch_first_[b + 1] - 1;
  if (lo == hi) return series_[lo].at(angle_deg);
  const double q = std::clamp(p, phases_[lo], phases_[hi]);  // the gap of ≤ 1e-12 before the next branch
  const auto above =
      std::upper_bound(phases_.begin() + static_cast<long>(lo), phases_.begin() + static_cast<long>(hi), q);
  const std::size_t k = static_cast<std::size_t>(above - phases_.begin()) - 1;
  const double w = (q - phases_[k]) / (phases_[k + 1] - phases_[k]);
  const AngleSeries::Point a = series_[k].at(angle_deg), c = series_[k + 1].at(angle_deg);
  return {a.e_n + w * (c.e_n - a.e_n), a.beta + w * (c.beta - a.beta), a.regime};
}

PhaseBranches verlet_phase_branches(const ImpactSetup& setup, const IntegratorSettings& verlet, int samples,
                                    double tolerance) {
  if (verlet.integrator != Integrator::verlet) throw std::invalid_argument("phase branches: a verlet integrator");
  auto steps_at = [&](double phase) {
    IntegratorSettings is = verlet;
    is.phase = phase;
    return solve_impact(setup, is).steps;
  };
  std::vector<double> p;
  p.reserve(static_cast<std::size_t>(samples) + 1);
  for (int s = 0; s < samples; ++s) p.push_back(static_cast<double>(s) / samples);
  p.push_back(1.0 - std::ldexp(1.0, -40));
  PhaseBranches b;
  long prev = steps_at(p[0]);
  b.first.push_back(p[0]);
  b.steps.push_back(prev);
  for (std::size_t i = 1; i < p.size(); ++i) {
    const long cur = steps_at(p[i]);
    if (cur == prev) continue;
    double lo = p[i - 1], hi = p[i];  // steps_at(lo) == prev, steps_at(hi) == cur
    while (hi - lo > tolerance) {
      const double mid = 0.5 * (lo + hi);
      (steps_at(mid) == prev ? lo : hi) = mid;
    }
    b.last.push_back(lo);
    b.first.push_back(hi);
    b.steps.push_back(cur);
    prev = cur;
  }
  b.last.push_back(p.back());
  return b;
}

void place_phase_nodes(const PhaseBranches& b, int nodes_per_step, std::vector<double>& phases,
                       std::vector<int>& branches) {
  phases.clear();
  branches.clear();
  for (std::size_t i = 0; i < b.first.size(); ++i) {
    const double width = b.last[i] - b.first[i];
    const int n = width > 0.0 ? std::max(2, 1 + static_cast<int>(std::ceil(nodes_per_step * width))) : 1;
    for (int k = 0; k < n; ++k) {
      phases.push_back(k + 1 == n ? b.last[i] : b.first[i] + width * k / (n - 1));
      branches.push_back(static_cast<int>(i));
    }
  }
}

}  // namespace stickslip::collision
