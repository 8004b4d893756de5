#pragma once
// One series of a β table — a fixed (κ, μ, e_n, end rule, contact) — as functions of the impact
// angle γ ∈ [0°, 90°]: e_n(γ), β(γ) and the regime. The single interpolation code path of
// BetaLookup (a CSV of many series) and CollisionMap (the two series of one scene).
//
// Interpolation: GSL Steffen (monotone between nodes, no overshoot) with a GSL accelerator, linear
// with two nodes, separately on each piece between regime boundaries that are nodes: β(γ) is smooth
// within a regime and has a kink at each boundary, which no derivative estimate then reaches across.
// Ends:
//   γ → 90°: the node β = −1 is appended (exact limit for any finite μ: the impulses vanish with
//     v_n while v_s does not; the approach is Walton's line −1 + (7/2)μ(1+e_n) cot γ, linear in
//     90° − γ), with the last node's e_n and regime. The last node must be gross sliding or (nearly) smooth;
//   below the first node (tables starting at γ > 0): linear extrapolation from the first two nodes;
//   γ is clamped to [0°, 90°].
// Regime: regimes[i] holds on [boundaries[i−1], boundaries[i]) (a γ at a boundary has the upper regime).
//
// Evaluation moves the accelerator: one instance must not be evaluated from two threads at once.
// Copies are independent (one per thread).
#include <cmath>
#include <memory>
#include <vector>

#include "collision/solver/impact.hpp"

namespace stickslip::collision {

// Whether a last node of this regime and β can be joined linearly to the γ = 90° limit β = −1: on
// Walton's line (gross sliding, linear in 90° − γ), or already within 1e-6 of −1 (a smooth or nearly
// smooth contact, e.g. μ = 0, or a tangential spring so soft that κ ≲ 1e-6).
inline bool bridges_to_grazing(Regime regime, double beta) {
  return regime == Regime::gross_sliding || std::abs(beta + 1.0) <= 1e-6;
}

class AngleSeries {
 public:
  struct Point {
    double e_n = 0.0, beta = 0.0;
    Regime regime = Regime::gross_sliding;
  };

  // Nodes in strictly increasing γ ⊂ [0°, 90°]; boundaries increasing, regimes.size() ==
  // boundaries.size() + 1. Throws std::invalid_argument on inconsistent input.
  AngleSeries(std::vector<double> angle_deg, std::vector<double> e_n, std::vector<double> beta,
              std::vector<double> boundaries_deg, std::vector<Regime> regimes);
  // Regime intervals from per-node regimes: where two neighbouring nodes differ, the boundary is the
  // upper node (compute_table puts every bisected boundary in as a node that carries the upper regime,
  // so this is exact for refined tables; otherwise the boundary is late by at most one node spacing).
  static AngleSeries from_node_regimes(std::vector<double> angle_deg, std::vector<double> e_n, std::vector<double> beta,
                                       const std::vector<Regime>& node_regimes);

  AngleSeries(const AngleSeries&);
  AngleSeries& operator=(const AngleSeries&);
  AngleSeries(AngleSeries&&) noexcept;
  AngleSeries& operator=(AngleSeries&&) noexcept;
  ~AngleSeries();

  Point at(double angle_deg) const;  // e_n, β and regime with one accelerated bracket search
  double beta(double angle_deg) const;
  double e_n(double angle_deg) const;
  Regime regime(double angle_deg) const;

  // The interpolation nodes, ending with the γ = 90° node (appended unless given), and the regime intervals.
  const std::vector<double>& node_angles_deg() const;
  const std::vector<double>& node_e_n() const;
  const std::vector<double>& node_beta() const;
  const std::vector<double>& boundaries_deg() const { return boundaries_; }
  const std::vector<Regime>& regimes() const { return regimes_; }

 private:
  struct Interpolant;
  std::unique_ptr<Interpolant> interp_;
  std::vector<double> boundaries_;
  std::vector<Regime> regimes_;
};

}  // namespace stickslip::collision
