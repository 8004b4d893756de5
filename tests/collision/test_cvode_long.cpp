// Long (ctest label `long`, excluded from CI): cvode-bdf at tight tolerance against the reference over
// the whole shipped grid, overlap rule. Run: ctest --preset long   (or build/release/tests/test_cvode_long)
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "collision/solver/impact.hpp"

namespace {
using namespace stickslip;
using namespace stickslip::collision;
using contact::ContactKind;

struct Worst {
  double value = 0.0;
  std::string where;
};

void keep_worse(Worst& w, double value, const ImpactSetup& s) {
  if (value <= w.value) return;
  w.value = value;
  w.where = "kappa " + std::to_string(s.law.kappa) + " mu " + std::to_string(s.law.mu) + " e_n " +
            std::to_string(s.law.e_n) + " angle " + std::to_string(s.angle_deg) + " " +
            std::string(contact::to_string(s.contact));
}

TEST(CvodeLong, ShippedGridAgreesWithReference) {
  const std::vector<double> kappas = {2.0 / 7, 0.67, 0.75, 0.95};
  const std::vector<double> mus = {0, 0.01, 0.05, 0.1, 0.2, 0.3, 0.5, 1, 2, 5, 10};
  const std::vector<double> restitutions = {0.85, 0.9, 0.95, 1.0};
  std::vector<double> angles;
  for (int i = 1; i <= 179; ++i) angles.push_back(0.5 * i);  // 0.5° … 89.5°
  const ContactKind kinds[] = {ContactKind::pair, ContactKind::wall};
  const long n_cases = static_cast<long>(kappas.size() * mus.size() * restitutions.size() * angles.size() * 2);

  IntegratorSettings tight;
  tight.integrator = Integrator::cvode_bdf;
  tight.rtol = 1e-12;

  Worst beta, e_n;
  long over = 0, failed = 0;
  double seconds = 0.0;
  long rhs = 0;
  const double start = omp_get_wtime();
#pragma omp parallel
  {
    Worst my_beta, my_e;
    long my_over = 0, my_failed = 0, my_rhs = 0;
    double my_seconds = 0.0;
#pragma omp for schedule(dynamic, 16) nowait
    for (long i = 0; i < n_cases; ++i) {
      long rest = i;
      ImpactSetup s;
      s.angle_deg = angles[rest % angles.size()];
      rest /= static_cast<long>(angles.size());
      s.contact = kinds[rest % 2];
      rest /= 2;
      s.law.e_n = restitutions[rest % restitutions.size()];
      rest /= static_cast<long>(restitutions.size());
      s.law.mu = mus[rest % mus.size()];
      rest /= static_cast<long>(mus.size());
      s.law.kappa = kappas[rest];
      try {
        const ImpactResult ref = solve_impact(s, IntegratorSettings{});
        const ImpactResult r = solve_impact(s, tight);
        my_seconds += r.wall_seconds;
        my_rhs += r.rhs_evaluations;
        const double d_beta = std::abs(r.beta - ref.beta), d_e = std::abs(r.e_n - ref.e_n);
        keep_worse(my_beta, d_beta, s);
        keep_worse(my_e, d_e, s);
        if (d_beta > 1e-8 || d_e > 1e-8) {
          ++my_over;
#pragma omp critical(report)
          std::printf(
              "  over 1e-8: kappa %.6g mu %g e_n %g angle %g %s: beta %.12f (reference %.12f), e_n %.12f "
              "(reference %.12f)\n",
              s.law.kappa, s.law.mu, s.law.e_n, s.angle_deg, std::string(contact::to_string(s.contact)).c_str(), r.beta,
              ref.beta, r.e_n, ref.e_n);
        }
      } catch (const std::exception&) {
        ++my_failed;
      }
    }
#pragma omp critical
    {
      if (my_beta.value > beta.value) beta = my_beta;
      if (my_e.value > e_n.value) e_n = my_e;
      over += my_over;
      failed += my_failed;
      seconds += my_seconds;
      rhs += my_rhs;
    }
  }
  std::printf("cvode-bdf rtol 1e-12 vs reference, %ld cases (overlap rule), %d threads, %.1f s wall:\n", n_cases,
              omp_get_max_threads(), omp_get_wtime() - start);
  std::printf("  max |dbeta| = %.3e at %s\n  max |de_n|  = %.3e at %s\n", beta.value, beta.where.c_str(), e_n.value,
              e_n.where.c_str());
  std::printf("  cases over 1e-8: %ld; cvode cost %.0f us/impact, %.0f rhs evaluations/impact\n", over,
              1e6 * seconds / n_cases, static_cast<double>(rhs) / n_cases);
  EXPECT_EQ(failed, 0);
  EXPECT_EQ(over, 0);
  EXPECT_LE(beta.value, 1e-8) << beta.where;
  EXPECT_LE(e_n.value, 1e-8) << e_n.where;
}

}  // namespace
