#pragma once
// Bounded nonlinear least squares: GSL multifit_nlinear (trust region, Levenberg–Marquardt) on the
// box lower ≤ x ≤ upper, mapped to an unbounded variable by x = lower + (upper − lower)(1 + sin u)/2,
// and the covariance (JᵀJ)⁻¹ from the Jacobian of the residuals in the original variables at the
// optimum (central differences, one-sided at a bound). The residuals are taken as already weighted
// (r_i = (model_i − data_i)/σ_i), so χ² = Σ r_i².
#include <cstddef>
#include <functional>
#include <vector>

namespace stickslip::collision {

struct LeastSquaresProblem {
  std::size_t residuals = 0;
  std::vector<double> lower, upper;  // finite, lower < upper
  // Fills r (size `residuals`) at x.
  std::function<void(const std::vector<double>& x, std::vector<double>& r)> residual;
};

struct LeastSquaresFit {
  std::vector<double> x;
  std::vector<double> residuals;
  double chi2 = 0.0;
  int iterations = 0;
  bool converged = false;                       // GSL's xtol/gtol/ftol test met (not the iteration cap)
  std::vector<bool> at_bound;                   // x_k within 1e-6 of the box's width from a bound
  std::vector<std::vector<double>> covariance;  // (JᵀJ)⁻¹, unscaled; empty when JᵀJ is singular
  long evaluations = 0;                         // residual-vector evaluations, the fit and its Jacobian
};

// Local fit from `start` (clamped into the box's interior).
LeastSquaresFit fit_least_squares(const LeastSquaresProblem& problem, const std::vector<double>& start,
                                  int max_iterations = 200);

// Σ r_i² at x (one evaluation).
double chi_squared(const LeastSquaresProblem& problem, const std::vector<double>& x);

}  // namespace stickslip::collision
