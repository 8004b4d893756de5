#pragma once
// One contact kind's collision outcome as a DEM with a fixed step produces it: e_n, β and the regime
// as functions of the impact angle γ AND of the first-touch phase P ∈ [0, 1) — the fraction of a step
// at which the surfaces touch (IntegratorSettings::phase of the verlet solver).
//
// Why the phase: at dt = t_c/N a contact lasts n or n + 1 steps depending on P, and the outcome
// jumps with the count (κ = 3/4, μ = 10, N ≈ 7: β = −0.78 for most P, −0.08 where the contact gets
// one step fewer). The mean over phases is a value no contact of the DEM has, so a bed driven by it
// does not have the DEM's distribution of outcomes. Here each collision gets the outcome at its own
// phase instead.
//
// Structure: with the normal frozen, the normal motion — hence the step count — depends on P only,
// not on γ (tested). P ∈ [0, 1) splits into branches of constant step count, their edges bisected to
// 1e-12. In each branch, phase nodes are spaced uniformly from its first to its last phase (both ends
// included, so no value is interpolated across a jump), and at each node the verlet solver's series
// in γ is an AngleSeries (Steffen within regimes). Between two nodes of a branch e_n and β are linear
// in P (e_n is exactly linear there; β is continuous and piecewise smooth within a branch).
// A series with one node is phase-independent (the reference solver, or a table read from a file).
//
// Evaluation moves the nodes' accelerators: one instance must not be evaluated from two threads at once.
#include <vector>

#include "collision/tables/angle_series.hpp"
#include "collision/solver/impact.hpp"

namespace stickslip::collision {

class PhaseSeries {
 public:
  // Phase-independent: every P gives `series`.
  explicit PhaseSeries(AngleSeries series);
  // Nodes in strictly increasing phase ⊂ [0, 1), each with its branch index (non-decreasing from 0,
  // consecutive); all series share one set of regime intervals.
  // Throws std::invalid_argument on inconsistent input.
  PhaseSeries(std::vector<double> node_phases, std::vector<int> node_branches, std::vector<AngleSeries> series);

  // e_n, β at (γ, P), linear in P between the bracketing nodes of P's branch; the regime of the
  // shared intervals. P is clamped into its branch's node range (P outside [0, 1) is taken modulo 1).
  AngleSeries::Point at(double angle_deg, double phase) const;

  bool phase_resolved() const { return series_.size() > 1; }
  const std::vector<double>& node_phases() const { return phases_; }
  const std::vector<int>& node_branches() const { return branches_; }
  const std::vector<AngleSeries>& node_series() const { return series_; }
  int branch_count() const { return branches_.empty() ? 1 : branches_.back() + 1; }

 private:
  std::vector<double> phases_;
  std::vector<int> branches_;
  std::vector<AngleSeries> series_;
  std::vector<std::size_t> branch_first_;  // index of each branch's first node, and one past the end
};

// The edges of the step-count branches of a verlet impact of `setup`'s law and contact kind at
// `verlet` (its phase ignored): increasing phases 0 = e_0 < e_1 < … < 1 where the number of steps in
// contact changes, each bisected to `tolerance`. first[i] is the first phase of branch i (e_i) and
// last[i] the last phase found inside it (within `tolerance` of e_{i+1}, or 1 − 2⁻⁴⁰ for the last branch).
struct PhaseBranches {
  std::vector<double> first, last;
  std::vector<long> steps;  // integrator steps of each branch
};
PhaseBranches verlet_phase_branches(const ImpactSetup& setup, const IntegratorSettings& verlet, int samples = 256,
                                    double tolerance = 1e-12);

// Node phases for the branches: nodes_per_step over [0, 1) in all, at least two per branch (its first
// and last phase), uniform within each branch.
void place_phase_nodes(const PhaseBranches& b, int nodes_per_step, std::vector<double>& phases,
                       std::vector<int>& branches);

}  // namespace stickslip::collision
