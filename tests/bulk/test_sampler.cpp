// The sampler on synthetic data of known statistics: a barometric tail φ ∝ exp(−g z/T_o) with
// independent heights from an exponential distribution of mean T_o/g and Gaussian velocities.
#include <gtest/gtest.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <memory>
#include <vector>

#include "bulk/sampling/sampler.hpp"

namespace stickslip::bulk {
namespace {

struct Draw {
  double T_o_fit, counting_stderr, T_z_bin0, count_bin0;
};

// `samples` configurations of `n` independent particles above a wall at z_w = 0.3.
Draw synthetic_bed(unsigned long seed, double T_o, double sigma_v, int n, int samples) {
  Scene s = default_scene();
  s.top_wall_height = 200.0;
  s.bin_width = 0.5;
  s.blocks = 4;
  Sampler sampler;
  sampler.init(s, samples);
  std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> rng(gsl_rng_alloc(gsl_rng_mt19937), &gsl_rng_free);
  gsl_rng_set(rng.get(), seed);
  const double z_wall = 0.3, g = s.gravity;
  std::vector<Vec3> x(n), v(n), w(n);
  for (int k = 0; k < samples; ++k) {
    for (int i = 0; i < n; ++i) {
      x[i] = {0.0, 0.0, z_wall + gsl_ran_exponential(rng.get(), T_o / g)};
      v[i] = {gsl_ran_gaussian(rng.get(), sigma_v), gsl_ran_gaussian(rng.get(), sigma_v),
              gsl_ran_gaussian(rng.get(), sigma_v)};
      w[i] = {gsl_ran_gaussian(rng.get(), 1.0), 0.0, 0.0};
    }
    sampler.add(x, v, w, z_wall);
  }
  const BedStatistics st = analyse(sampler, s, s.sample_interval, 0.5);
  return {st.T_o_fit, st.T_o_fit_counting_stderr, st.profile[0].T[2], st.profile[0].count};
}

// ln φ = c − g z/T_o: the weighted fit recovers T_o within its stated (counting) error, and that
// error is honest: over 30 seeds the scatter of T_o_fit matches it (χ²/dof near 1).
TEST(Sampler, FitOfASyntheticBarometricTailRecoversT_oWithinItsStatedError) {
  const double T_o = 4.0, sigma_v = 1.3;
  const int seeds = 30;
  double chi2 = 0, mean_err = 0;
  for (int k = 0; k < seeds; ++k) {
    const Draw d = synthetic_bed(1000 + k, T_o, sigma_v, 400, 100);
    ASSERT_GT(d.counting_stderr, 0.0);
    EXPECT_LT(std::abs(d.T_o_fit - T_o), 4.0 * d.counting_stderr) << "seed " << k;
    chi2 += std::pow((d.T_o_fit - T_o) / d.counting_stderr, 2);
    mean_err += d.counting_stderr / seeds;
    // T_z = ½⟨v_z²⟩/U_0² in the lowest bin, within 4 of its standard errors T √(2/count).
    const double u0 = default_scene().base_velocity(), T_z = 0.5 * sigma_v * sigma_v / (u0 * u0);
    EXPECT_NEAR(d.T_z_bin0, T_z, 4.0 * T_z * std::sqrt(2.0 / d.count_bin0));
  }
  EXPECT_LT(mean_err, 0.05 * T_o);  // the test has power
  // χ² with 30 degrees of freedom: 99.8% within [12, 59].
  EXPECT_GT(chi2, 12.0);
  EXPECT_LT(chi2, 59.0);
}

// The one median and quartile definition: linear interpolation at f(n − 1).
TEST(Sampler, QuantilesInterpolateBetweenOrderStatistics) {
  std::vector<double> x{4.0, 1.0, 3.0, 2.0};
  EXPECT_DOUBLE_EQ(quantile(x, 0.5), 2.5);  // even count: the mean of the two middle values
  EXPECT_DOUBLE_EQ(quantile(x, 0.25), 1.75);
  std::vector<double> none;
  EXPECT_TRUE(std::isnan(quantile(none, 0.5)));
}

// A sample built by parts (begin_sample, one run of count 1 per particle, end_sample) is the
// sample add takes of the same configuration, bit for bit, in the block add puts it in; a sums
// array added with add_sums adds field by field; a checkpoint state that does not fit the scene's
// blocks and bins is refused, and a sample is not ended twice.
TEST(Sampler, ASampleBuiltByPartsEqualsAddAndStateThatDoesNotFitIsRefused) {
  Scene s = default_scene();
  s.blocks = 3;
  const long planned = 7;  // 2 per block, the last block takes the rest
  Sampler whole, parts;
  whole.init(s, planned);
  parts.init(s, planned);
  std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> rng(gsl_rng_alloc(gsl_rng_mt19937), &gsl_rng_free);
  gsl_rng_set(rng.get(), 3);
  const int n = 50;
  const double z_wall = 0.2;
  std::vector<Vec3> x(n), v(n), w(n);
  std::vector<int> blocks;
  for (long k = 0; k < planned; ++k) {
    for (int i = 0; i < n; ++i) {
      x[i] = {0.0, 0.0, z_wall + 10.0 * gsl_rng_uniform(rng.get())};
      v[i] = {gsl_ran_gaussian(rng.get(), 1.0), gsl_ran_gaussian(rng.get(), 1.0), gsl_ran_gaussian(rng.get(), 1.0)};
      w[i] = {gsl_ran_gaussian(rng.get(), 1.0), gsl_ran_gaussian(rng.get(), 1.0), 0.0};
    }
    whole.add(x, v, w, z_wall);
    const int block = parts.begin_sample();
    blocks.push_back(block);
    const SampleUnits u = parts.units();
    for (int i = 0; i < n; ++i) {
      const int bin = std::clamp(static_cast<int>((x[i].z - z_wall) / parts.bin_width()), 0, parts.bins() - 1);
      const Vec3 vu = u.inv_u0 * v[i];
      parts.add_run(block, bin, 1.0, vu.x, vu.y, vu.z, vu.z * vu.z, u.spin_scale * w[i]);
    }
    parts.end_sample();
  }
  EXPECT_EQ(blocks, (std::vector<int>{0, 0, 1, 1, 2, 2, 2}));
  EXPECT_EQ(parts.samples(), planned);
  EXPECT_EQ(parts.block_samples(), whole.block_samples());
  EXPECT_EQ(parts.sums(), whole.sums());
  EXPECT_EQ(parts.totals(), whole.totals());
  EXPECT_THROW(parts.end_sample(), std::logic_error);

  std::vector<double> one(static_cast<std::size_t>(parts.bins()) * kBinFields, 0.0);
  one[kBinFields + 1] = 0.25;  // bin 1, Σv_x
  const double totals[3] = {1.0, 2.0, 3.0};
  const double before = parts.at(1, 1)[1], total_before = parts.totals()[3 + 2];
  parts.add_sums(1, one, totals);
  EXPECT_EQ(parts.at(1, 1)[1], before + 0.25);
  EXPECT_EQ(parts.totals()[3 + 2], total_before + 3.0);
  EXPECT_THROW(parts.add_sums(1, std::vector<double>(kBinFields), totals), std::invalid_argument);

  Sampler::State wrong = whole.state();
  wrong.totals.pop_back();
  Sampler restored;
  restored.init(s, planned);
  EXPECT_FALSE(restored.restore(wrong));
  EXPECT_EQ(restored.samples(), 0);
  EXPECT_TRUE(restored.restore(whole.state()));
  EXPECT_EQ(restored.sums(), whole.sums());
  EXPECT_EQ(restored.samples(), planned);
}

}  // namespace
}  // namespace stickslip::bulk

namespace stickslip::bulk {
namespace {

// The height averages KE_T, KE_R run over centre heights z ≥ R above the base: a sphere centre
// below R overlaps the base, which only a soft contact in progress does. Such samples (1e-5 of them
// in the default soft bed) must not enter K as a bin of full weight: here a bed of uniform
// T/T_R = 1 plus a handful of overlapping samples with T/T_R = 100 keeps K = 1.
TEST(Sampler, HeightAverageIgnoresCentresOverlappingTheBase) {
  Scene s = default_scene();
  s.top_wall_height = 200.0;
  s.bin_width = 0.5;
  s.bed_height = 10.0;
  s.blocks = 2;
  const int samples = 200, n = 400;
  Sampler sampler;
  sampler.init(s, samples);
  std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> rng(gsl_rng_alloc(gsl_rng_mt19937), &gsl_rng_free);
  gsl_rng_set(rng.get(), 7);
  // Equal T and T_R in the paper's units: ½⟨v_i²⟩ = (Î/2)⟨Ω_i²⟩ with Ω = dω/(2U_0).
  const double u0 = s.velocity_unit(), sigma_v = 0.1 * u0, sigma_w = sigma_v * 2.0 / std::sqrt(contact::kInertiaFactor);
  std::vector<Vec3> x(n), v(n), w(n);
  for (int k = 0; k < samples; ++k) {
    for (int i = 0; i < n; ++i) {
      const bool overlapping = i == 0 && k % 20 == 0;  // 10 samples with centres below R
      x[i] = {0.0, 0.0, overlapping ? 0.4999 : 0.5 + 9.4 * gsl_rng_uniform(rng.get())};
      const double hot = overlapping ? 10.0 : 1.0, cold = overlapping ? 0.1 : 1.0;
      v[i] = {hot * gsl_ran_gaussian(rng.get(), sigma_v), hot * gsl_ran_gaussian(rng.get(), sigma_v),
              hot * gsl_ran_gaussian(rng.get(), sigma_v)};
      w[i] = {cold * gsl_ran_gaussian(rng.get(), sigma_w), cold * gsl_ran_gaussian(rng.get(), sigma_w),
              cold * gsl_ran_gaussian(rng.get(), sigma_w)};
    }
    sampler.add(x, v, w, 0.0);
  }
  const BedStatistics st = analyse(sampler, s, s.sample_interval, 0.5);
  ASSERT_GT(st.profile[0].count, 0.0);  // the overlapping samples are in the profile ...
  EXPECT_NEAR(st.K, 1.0, 0.05);         // ... but not in the height average
}

// The paper's classes by β and Θ three ways, on records whose values are known: only binary pair
// contacts count; β ≤ 0 sliding, β > 0 the paper's stick-slip, β ≥ 0.9 of those sticking.
TEST(ContactStatistics, PaperClassesByBetaAndThetaThreeWays) {
  std::vector<ContactRecord> records;
  const double betas[10] = {-1.02, -1.0, -0.5, 0.0, 0.2, 0.5, 0.85, 0.9, 0.96, 1.0};
  for (int k = 0; k < 10; ++k) {
    ContactRecord r;
    r.i = k;
    r.j = k + 1;
    r.beta = betas[k];
    r.delta_E = -2.0 * (k + 1);            // total loss 2, 4, ..., 20: median 11
    r.delta_E_tangential = 0.5 * (k + 1);  // 0.5 ... 5: median 2.75
    r.exchange = 0.1 * (k + 1);            // median 0.55
    r.theta = r.exchange / -r.delta_E;     // 0.05 for every contact
    records.push_back(r);
  }
  ContactRecord wall = records[0], multi = records[9];
  wall.j = kBottomWall;
  wall.beta = 1.0;
  multi.binary = false;
  multi.beta = -1.0;
  records.push_back(wall);
  records.push_back(multi);
  const ContactStatistics cs = contact_statistics(records, 12);
  EXPECT_EQ(cs.pair_binary, 10);
  EXPECT_DOUBLE_EQ(cs.beta_sliding_fraction, 0.4);
  EXPECT_DOUBLE_EQ(cs.beta_positive_fraction, 0.6);
  EXPECT_DOUBLE_EQ(cs.beta_sticking_fraction, 0.3);
  EXPECT_DOUBLE_EQ(cs.beta_stick_slip_fraction, 0.3);
  EXPECT_DOUBLE_EQ(cs.beta_sticking_fraction_at[0], 0.4);  // β ≥ 0.8
  EXPECT_DOUBLE_EQ(cs.beta_sticking_fraction_at[3], 0.1);  // β ≥ 0.99
  EXPECT_DOUBLE_EQ(cs.q_tangential[1], 2.75);
  EXPECT_DOUBLE_EQ(cs.theta_Q2_ratio_tangential, 0.55 / 2.75);
  EXPECT_DOUBLE_EQ(cs.theta_Q2_ratio_total, 0.55 / 11.0);
  EXPECT_DOUBLE_EQ(cs.q[2][1], 0.05);
  const ContactStatistics none = contact_statistics({}, 0);
  EXPECT_TRUE(std::isnan(none.theta_Q2_ratio_tangential));
  EXPECT_TRUE(std::isnan(none.theta_Q2_ratio_total));
}

}  // namespace
}  // namespace stickslip::bulk
