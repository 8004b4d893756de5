// Bounded least squares over GSL multifit_nlinear (least_squares.hpp).
#include "collision/calibration/least_squares.hpp"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_multifit_nlinear.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace stickslip::collision {

namespace {

// x = lo + (hi − lo)(1 + sin u)/2: every u is inside the box, the fit is unconstrained in u.
struct BoxMap {
  const std::vector<double>& lo;
  const std::vector<double>& hi;
  double to_x(std::size_t k, double u) const { return lo[k] + (hi[k] - lo[k]) * 0.5 * (1.0 + std::sin(u)); }
  double to_u(std::size_t k, double x) const {
    const double s = std::clamp(2.0 * (x - lo[k]) / (hi[k] - lo[k]) - 1.0, -1.0, 1.0);
    return std::asin(s);
  }
};

struct Callback {
  const LeastSquaresProblem& problem;
  BoxMap map;
  std::vector<double> x, r;
  long evaluations = 0;
};

int gsl_residual(const gsl_vector* u, void* data, gsl_vector* f) {
  auto& cb = *static_cast<Callback*>(data);
  for (std::size_t k = 0; k < cb.x.size(); ++k) cb.x[k] = cb.map.to_x(k, gsl_vector_get(u, k));
  cb.problem.residual(cb.x, cb.r);
  ++cb.evaluations;
  for (std::size_t i = 0; i < cb.r.size(); ++i) {
    if (!std::isfinite(cb.r[i])) return GSL_EDOM;
    gsl_vector_set(f, i, cb.r[i]);
  }
  return GSL_SUCCESS;
}

// Forward differences in u with an absolute step: u is O(1) everywhere on the box, and GSL's own
// step (relative to |u|) vanishes where u = 0, the middle of the box, leaving that column zero.
int gsl_jacobian(const gsl_vector* u, void* data, gsl_matrix* J) {
  auto& cb = *static_cast<Callback*>(data);
  const std::size_t n = cb.r.size(), m = cb.x.size();
  std::unique_ptr<gsl_vector, decltype(&gsl_vector_free)> f0(gsl_vector_alloc(n), gsl_vector_free),
      f1(gsl_vector_alloc(n), gsl_vector_free), v(gsl_vector_alloc(m), gsl_vector_free);
  gsl_vector_memcpy(v.get(), u);
  if (const int rc = gsl_residual(v.get(), data, f0.get()); rc != GSL_SUCCESS) return rc;
  constexpr double h = 1e-7;
  for (std::size_t k = 0; k < m; ++k) {
    gsl_vector_set(v.get(), k, gsl_vector_get(u, k) + h);
    if (const int rc = gsl_residual(v.get(), data, f1.get()); rc != GSL_SUCCESS) return rc;
    gsl_vector_set(v.get(), k, gsl_vector_get(u, k));
    for (std::size_t i = 0; i < n; ++i)
      gsl_matrix_set(J, i, k, (gsl_vector_get(f1.get(), i) - gsl_vector_get(f0.get(), i)) / h);
  }
  return GSL_SUCCESS;
}

// Jacobian of the residuals in x at x0: central differences of step h_k = 1e-6 (hi − lo), moved
// inward (one-sided) where x0 ± h would leave the box.
std::vector<std::vector<double>> jacobian(const LeastSquaresProblem& p, const std::vector<double>& x0, long& evals) {
  const std::size_t n = p.residuals, m = x0.size();
  std::vector<std::vector<double>> J(n, std::vector<double>(m));
  std::vector<double> rp(n), rm(n);
  for (std::size_t k = 0; k < m; ++k) {
    const double h = 1e-6 * (p.upper[k] - p.lower[k]);
    std::vector<double> xp = x0, xm = x0;
    xp[k] = std::min(x0[k] + h, p.upper[k]);
    xm[k] = std::max(x0[k] - h, p.lower[k]);
    p.residual(xp, rp);
    p.residual(xm, rm);
    evals += 2;
    for (std::size_t i = 0; i < n; ++i) J[i][k] = (rp[i] - rm[i]) / (xp[k] - xm[k]);
  }
  return J;
}

// (JᵀJ)⁻¹ by Cholesky; empty when JᵀJ is not positive definite (a parameter the data do not fix).
std::vector<std::vector<double>> inverse_normal_matrix(const std::vector<std::vector<double>>& J, std::size_t m) {
  std::unique_ptr<gsl_matrix, decltype(&gsl_matrix_free)> a(gsl_matrix_calloc(m, m), gsl_matrix_free);
  for (const auto& row : J)
    for (std::size_t i = 0; i < m; ++i)
      for (std::size_t k = 0; k < m; ++k) *gsl_matrix_ptr(a.get(), i, k) += row[i] * row[k];
  gsl_error_handler_t* old = gsl_set_error_handler_off();
  const int rc = gsl_linalg_cholesky_decomp1(a.get());
  if (rc == GSL_SUCCESS) gsl_linalg_cholesky_invert(a.get());
  gsl_set_error_handler(old);
  if (rc != GSL_SUCCESS) return {};
  std::vector<std::vector<double>> c(m, std::vector<double>(m));
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t k = 0; k < m; ++k) c[i][k] = gsl_matrix_get(a.get(), i, k);
  for (std::size_t i = 0; i < m; ++i)
    if (!(c[i][i] > 0) || !std::isfinite(c[i][i])) return {};
  return c;
}

}  // namespace

double chi_squared(const LeastSquaresProblem& problem, const std::vector<double>& x) {
  std::vector<double> r(problem.residuals);
  problem.residual(x, r);
  double s = 0.0;
  for (double v : r) s += v * v;
  return s;
}

LeastSquaresFit fit_least_squares(const LeastSquaresProblem& problem, const std::vector<double>& start,
                                  int max_iterations) {
  const std::size_t m = start.size(), n = problem.residuals;
  if (m == 0 || n < m || problem.lower.size() != m || problem.upper.size() != m)
    throw std::invalid_argument("fit_least_squares: inconsistent problem size");
  Callback cb{problem, BoxMap{problem.lower, problem.upper}, std::vector<double>(m), std::vector<double>(n)};
  gsl_multifit_nlinear_fdf fdf{};
  fdf.f = gsl_residual;
  fdf.df = gsl_jacobian;
  fdf.n = n;
  fdf.p = m;
  fdf.params = &cb;
  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  std::unique_ptr<gsl_multifit_nlinear_workspace, decltype(&gsl_multifit_nlinear_free)> w(
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, n, m), gsl_multifit_nlinear_free);
  std::unique_ptr<gsl_vector, decltype(&gsl_vector_free)> u0(gsl_vector_alloc(m), gsl_vector_free);
  for (std::size_t k = 0; k < m; ++k) {
    // Strictly inside: at sin u = ±1 the map's derivative vanishes and the fit could not move.
    const double width = problem.upper[k] - problem.lower[k];
    const double x = std::clamp(start[k], problem.lower[k] + 1e-3 * width, problem.upper[k] - 1e-3 * width);
    gsl_vector_set(u0.get(), k, cb.map.to_u(k, x));
  }
  gsl_error_handler_t* old = gsl_set_error_handler_off();
  int info = 0;
  int status = gsl_multifit_nlinear_init(u0.get(), &fdf, w.get());
  if (status == GSL_SUCCESS)
    status = gsl_multifit_nlinear_driver(max_iterations, 1e-10, 1e-10, 1e-12, nullptr, nullptr, &info, w.get());
  gsl_set_error_handler(old);

  LeastSquaresFit fit;
  const gsl_vector* u = gsl_multifit_nlinear_position(w.get());
  fit.x.resize(m);
  for (std::size_t k = 0; k < m; ++k) fit.x[k] = cb.map.to_x(k, gsl_vector_get(u, k));
  fit.iterations = static_cast<int>(gsl_multifit_nlinear_niter(w.get()));
  fit.converged = status == GSL_SUCCESS;
  fit.residuals.resize(n);
  problem.residual(fit.x, fit.residuals);
  ++cb.evaluations;
  for (double r : fit.residuals) fit.chi2 += r * r;
  fit.at_bound.resize(m);
  for (std::size_t k = 0; k < m; ++k) {
    const double tol = 1e-6 * (problem.upper[k] - problem.lower[k]);
    fit.at_bound[k] = fit.x[k] - problem.lower[k] < tol || problem.upper[k] - fit.x[k] < tol;
  }
  fit.covariance = inverse_normal_matrix(jacobian(problem, fit.x, cb.evaluations), m);
  fit.evaluations = cb.evaluations;
  return fit;
}

}  // namespace stickslip::collision
