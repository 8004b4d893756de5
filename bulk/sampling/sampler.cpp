#include "bulk/sampling/sampler.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <utility>

#include <gsl/gsl_fit.h>
#include <gsl/gsl_statistics_double.h>

namespace stickslip::bulk {

int profile_bins(const Scene& s) {
  return static_cast<int>(std::ceil((s.top_wall_height - s.wall_min()) / s.bin_width)) + 1;
}

SampleUnits sample_units(const Scene& s) {
  const double u0 = s.velocity_unit();
  return {1.0 / u0, 0.5 * s.law.diameter / u0};  // Ω = dω/(2U_0)
}

void Sampler::init(const Scene& s, long planned_samples) {
  bin_width_ = s.bin_width;
  bins_ = profile_bins(s);
  blocks_ = s.blocks;
  units_ = sample_units(s);
  open_block_ = -1;
  state_.samples_per_block = std::max(1L, planned_samples / blocks_);
  state_.samples = 0;
  state_.acc.assign(static_cast<std::size_t>(blocks_) * bins_ * kBinFields, 0.0);
  state_.block_samples.assign(blocks_, 0);
  state_.totals.assign(static_cast<std::size_t>(blocks_) * 3, 0.0);
}

bool Sampler::restore(State s) {
  if (s.acc.size() != static_cast<std::size_t>(blocks_) * bins_ * kBinFields ||
      s.block_samples.size() != static_cast<std::size_t>(blocks_) ||
      s.totals.size() != static_cast<std::size_t>(blocks_) * 3 || s.samples < 0 || s.samples_per_block < 1)
    return false;
  state_ = std::move(s);
  open_block_ = -1;
  return true;
}

int Sampler::begin_sample() {
  if (open_block_ >= 0) throw std::logic_error("Sampler::begin_sample: the previous sample was not ended");
  open_block_ = static_cast<int>(std::min<long>(state_.samples / state_.samples_per_block, blocks_ - 1));
  return open_block_;
}

void Sampler::end_sample() {
  if (open_block_ < 0) throw std::logic_error("Sampler::end_sample without begin_sample");
  ++state_.block_samples[open_block_];
  ++state_.samples;
  open_block_ = -1;
}

void Sampler::add_sums(int block, const std::vector<double>& bin_sums, const double totals[3]) {
  if (bin_sums.size() != static_cast<std::size_t>(bins_) * kBinFields || block < 0 || block >= blocks_)
    throw std::invalid_argument("Sampler::add_sums: the sums do not fit the sampler's bins and blocks");
  double* a = at_mutable(block, 0);
  double* tot = &state_.totals[static_cast<std::size_t>(block) * 3];
  for (std::size_t k = 0; k < bin_sums.size(); ++k) a[k] += bin_sums[k];
  for (int k = 0; k < 3; ++k) tot[k] += totals[k];
}

void Sampler::add(const std::vector<Vec3>& position, const std::vector<Vec3>& velocity, const std::vector<Vec3>& omega,
                  double z_wall) {
  const int block = begin_sample();
  const double inv_u0 = units_.inv_u0, spin_scale = units_.spin_scale;
  double* tot = &state_.totals[static_cast<std::size_t>(block) * 3];
  double* const block_acc = at_mutable(block, 0);
  // The totals in registers (the same sums in the same order as accumulating into tot).
  double tot_n = tot[0], tot_t = tot[1], tot_r = tot[2];
  const std::size_t n = position.size();
  for (std::size_t p = 0; p < n; ++p) {
    const double z = position[p].z - z_wall;
    // Truncation, not floor: they differ only for −1 < z/w < 0, which the clamp takes to bin 0 either way.
    const int bin = std::clamp(static_cast<int>(z / bin_width_), 0, bins_ - 1);
    const Vec3 v = inv_u0 * velocity[p];
    const Vec3 w = spin_scale * omega[p];
    add_samples_to_bin(block_acc + static_cast<std::size_t>(bin) * kBinFields, tot_n, tot_t, tot_r, 1.0, v.x, v.y, v.z,
                       v.z * v.z, w);
  }
  tot[0] = tot_n;
  tot[1] = tot_t;
  tot[2] = tot_r;
  end_sample();
}

namespace {

ProfileRow row_from(const double* a, double z, double samples, const Scene& scene) {
  ProfileRow r;
  r.z = z;
  r.count = a[0];
  const double d = scene.law.diameter;
  r.volume_fraction = samples > 0 ? a[0] / samples * (std::numbers::pi / 6.0 * d * d * d) /
                                        (scene.base_length * scene.base_length * scene.bin_width)
                                  : 0.0;
  if (a[0] <= 0) return r;
  // ⟨x²⟩ − ⟨x⟩² of sums over `count` samples: their round-off is up to ~count ε ⟨x²⟩, and a difference
  // below it is no variance but round-off (a lone particle's constant spin gave K = 2.4e13), so 0.
  const double resolution = a[0] * std::numeric_limits<double>::epsilon();
  auto variance = [&](double sum, double sum2) {
    const double mean = sum / a[0], mean2 = sum2 / a[0], v = mean2 - mean * mean;
    return v > resolution * mean2 ? v : 0.0;
  };
  for (int c = 0; c < 3; ++c) {
    r.mean_v[c] = a[1 + c] / a[0];
    r.T[c] = 0.5 * variance(a[1 + c], a[4 + c]);
    r.mean_omega[c] = a[7 + c] / a[0];
    r.TR[c] = 0.5 * contact::kInertiaFactor * variance(a[7 + c], a[10 + c]);
  }
  return r;
}

std::vector<ProfileRow> profile_of(const Sampler& s, const Scene& scene, int block /* −1: all */) {
  std::vector<ProfileRow> rows(s.bins());
  std::vector<double> sum(kBinFields);
  double samples = 0;
  for (int b = 0; b < s.blocks(); ++b)
    if (block < 0 || b == block) samples += static_cast<double>(s.block_samples()[b]);
  for (int k = 0; k < s.bins(); ++k) {
    std::fill(sum.begin(), sum.end(), 0.0);
    for (int b = 0; b < s.blocks(); ++b) {
      if (block >= 0 && b != block) continue;
      const double* a = s.at(b, k);
      for (int f = 0; f < kBinFields; ++f) sum[f] += a[f];
    }
    rows[k] = row_from(sum.data(), (k + 0.5) * s.bin_width() /* bin centre above the wall */, samples, scene);
  }
  return rows;
}

struct HeightAverage {
  double ke_t = 0, ke_r = 0;
};

// (1/h)∫_0^h over the populated bins with centre heights z ≥ R above the base: a bin entirely below R
// holds only centres that overlap the base (a soft wall contact in progress: ~1e-5 of the samples of
// the default bed), which as a bin of full weight raised K by up to 8% against hard spheres.
HeightAverage height_average(const std::vector<ProfileRow>& rows, double h, double radius, double bin_width) {
  HeightAverage out;
  int n = 0;
  for (const auto& r : rows) {
    if (r.z >= h) break;
    if (r.count <= 1 || r.z + 0.5 * bin_width <= radius) continue;
    out.ke_t += r.T[0] + r.T[1] + r.T[2];
    out.ke_r += r.TR[0] + r.TR[1] + r.TR[2];
    ++n;
  }
  if (n) {
    out.ke_t /= n;
    out.ke_r /= n;
  }
  return out;
}

// Weighted least squares of ln φ on z over [lo, hi] (gsl_fit_wlinear), weight = the bin's count:
// for counts of independent samples var(ln n) ≈ 1/n, so the weights are inverse variances and
// the fit's covariance gives the slope's counting-statistics variance. NaN if fewer than 3 bins.
struct LogSlope {
  double slope = std::numeric_limits<double>::quiet_NaN();
  double variance = std::numeric_limits<double>::quiet_NaN();
};
LogSlope log_slope(const std::vector<ProfileRow>& rows, int lo, int hi) {
  std::vector<double> z, w, y;
  for (int k = lo; k <= hi; ++k) {
    const auto& r = rows[k];
    if (r.count <= 0 || r.volume_fraction <= 0) continue;
    z.push_back(r.z);
    w.push_back(r.count);
    y.push_back(std::log(r.volume_fraction));
  }
  LogSlope out;
  if (z.size() < 3) return out;
  double c0, c1, cov00, cov01, cov11, chisq;
  if (gsl_fit_wlinear(z.data(), 1, w.data(), 1, y.data(), 1, z.size(), &c0, &c1, &cov00, &cov01, &cov11, &chisq) != 0)
    return out;
  out.slope = c1;
  out.variance = cov11;
  return out;
}

// Mean and standard error of the mean, s/√n with the n − 1 sample standard deviation
// (gsl_stats_mean, gsl_stats_sd); the error is undefined (NaN: null in summary.json) below two values.
void mean_stderr(const std::vector<double>& x, double& mean, double& stderr_out) {
  mean = 0;
  stderr_out = std::numeric_limits<double>::quiet_NaN();
  if (x.empty()) return;
  mean = gsl_stats_mean(x.data(), 1, x.size());
  if (x.size() < 2) return;
  stderr_out = gsl_stats_sd_m(x.data(), 1, x.size(), mean) / std::sqrt(static_cast<double>(x.size()));
}

// Per bin and field, the standard error of the block values: over the blocks where the bin is
// populated, except the volume fraction, which is 0 in the others.
std::vector<ProfileRow> profile_errors(const std::vector<std::vector<ProfileRow>>& blocks,
                                       const std::vector<ProfileRow>& all) {
  std::vector<ProfileRow> err(all.size());
  constexpr int kFields = 13;
  auto fields = [](ProfileRow& r) {
    return std::array<double*, kFields>{
        &r.volume_fraction, &r.T[0],      &r.T[1],      &r.T[2],          &r.TR[0],         &r.TR[1],        &r.TR[2],
        &r.mean_v[0],       &r.mean_v[1], &r.mean_v[2], &r.mean_omega[0], &r.mean_omega[1], &r.mean_omega[2]};
  };
  for (std::size_t bin = 0; bin < all.size(); ++bin) {
    err[bin].z = all[bin].z;
    std::vector<ProfileRow> populated;
    for (const auto& rows : blocks)
      if (bin < rows.size() && rows[bin].count > 0) populated.push_back(rows[bin]);
    err[bin].count = static_cast<double>(populated.size());
    if (populated.size() < 2) continue;
    auto out = fields(err[bin]);
    for (int f = 1; f < kFields; ++f) {  // temperatures and means: defined where the bin is populated
      std::vector<double> x;
      x.reserve(populated.size());
      for (auto& r : populated) x.push_back(*fields(r)[f]);
      double mean = 0;
      mean_stderr(x, mean, *out[f]);
    }
    std::vector<double> phi;  // the volume fraction is 0 in a block where the bin is empty
    phi.reserve(blocks.size());
    for (const auto& rows : blocks) phi.push_back(bin < rows.size() ? rows[bin].volume_fraction : 0.0);
    double mean = 0;
    mean_stderr(phi, mean, err[bin].volume_fraction);
  }
  return err;
}

}  // namespace

BedStatistics analyse(const Sampler& s, const Scene& scene, double sample_interval, double median_beta) {
  BedStatistics st;
  st.samples = s.samples();
  st.sampled_time = static_cast<double>(s.samples()) * sample_interval;
  st.profile = profile_of(s, scene, -1);
  st.profile_stderr.assign(st.profile.size(), ProfileRow{});
  for (std::size_t k = 0; k < st.profile.size(); ++k) st.profile_stderr[k].z = st.profile[k].z;
  if (s.samples() == 0) {  // nothing measured: every statistic undefined (null in summary.json)
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (double* v :
         {&st.bed_height, &st.KE_T, &st.KE_T_stderr, &st.KE_R, &st.KE_R_stderr, &st.K, &st.K_stderr,
          &st.K_number_weighted, &st.K_number_weighted_stderr, &st.T_o_fit, &st.T_o_fit_stderr,
          &st.T_o_fit_counting_stderr, &st.fit_z_min, &st.fit_z_max, &st.T_o_eq7, &st.T_o_eq8, &st.T_Ro_over_T_o})
      *v = nan;
    const double u0 = scene.base_velocity(), e = scene.law.e_n;
    st.T_o_eq6 = std::sqrt(2.0) * u0 * u0 / (std::numbers::pi * scene.number_density * (1.0 - e * e));
    return st;
  }
  // Bed height h: given, or the height below which 99% of the particle-samples lie.
  double total = 0;
  for (const auto& r : st.profile) total += r.count;
  st.bed_height = scene.bed_height;
  if (st.bed_height <= 0) {
    double cum = 0;
    for (const auto& r : st.profile) {
      cum += r.count;
      if (cum >= 0.99 * total) {
        st.bed_height = r.z + 0.5 * s.bin_width();
        break;
      }
    }
  }
  const auto all = height_average(st.profile, st.bed_height, 0.5 * scene.law.diameter, s.bin_width());
  st.KE_T = all.ke_t;
  st.KE_R = all.ke_r;
  st.K = all.ke_r > 0 ? all.ke_t / all.ke_r : std::nan("");
  double tot_t = 0, tot_r = 0;  // totals per block: (particle-samples, KE_T, KE_R)
  for (std::size_t b = 0; b < static_cast<std::size_t>(s.blocks()); ++b) {
    tot_t += s.totals()[b * 3 + 1];
    tot_r += s.totals()[b * 3 + 2];
  }
  st.K_number_weighted = tot_r > 0 ? tot_t / tot_r : std::nan("");

  // T_o fit range on the whole-run profile.
  int peak = 0;
  for (int k = 0; k < s.bins(); ++k)
    if (st.profile[k].volume_fraction > st.profile[peak].volume_fraction) peak = k;
  const double phi_max = st.profile[peak].volume_fraction;
  int lo = peak;
  while (lo < s.bins() - 1 && st.profile[lo].volume_fraction >= scene.fit_min_fraction * phi_max) ++lo;
  int hi = lo;
  while (hi + 1 < s.bins() && st.profile[hi + 1].count >= static_cast<double>(scene.fit_min_count)) ++hi;
  st.fit_z_min = st.profile[lo].z;
  st.fit_z_max = st.profile[hi].z;
  const double g = scene.gravity;
  const LogSlope fit = log_slope(st.profile, lo, hi);
  st.T_o_fit = fit.slope < 0 ? -g / fit.slope : std::nan("");
  // T_o = −g/slope: σ_T = g σ_slope/slope².
  st.T_o_fit_counting_stderr = fit.slope < 0 ? g * std::sqrt(fit.variance) / (fit.slope * fit.slope) : std::nan("");
  {
    double wsum = 0, ratio = 0;
    for (int k = lo; k <= hi; ++k) {
      const auto& r = st.profile[k];
      const double t = r.T[0] + r.T[1] + r.T[2];
      if (r.count <= 0 || t <= 0) continue;
      ratio += r.count * (r.TR[0] + r.TR[1] + r.TR[2]) / t;
      wsum += r.count;
    }
    st.T_Ro_over_T_o = wsum > 0 ? ratio / wsum : 0.0;
  }

  // Per-block values for the standard errors.
  std::vector<double> ket, ker, k, kn, to;
  std::vector<std::vector<ProfileRow>> block_rows;
  for (int b = 0; b < s.blocks(); ++b) {
    if (s.block_samples()[b] == 0) continue;
    const auto rows = profile_of(s, scene, b);
    block_rows.push_back(rows);
    const auto h = height_average(rows, st.bed_height, 0.5 * scene.law.diameter, s.bin_width());
    ket.push_back(h.ke_t);
    ker.push_back(h.ke_r);
    if (h.ke_r > 0) k.push_back(h.ke_t / h.ke_r);
    if (s.totals()[b * 3 + 2] > 0) kn.push_back(s.totals()[b * 3 + 1] / s.totals()[b * 3 + 2]);
    const double sl = log_slope(rows, lo, hi).slope;
    if (sl < 0) to.push_back(-g / sl);
  }
  st.blocks_used = static_cast<int>(ket.size());
  st.profile_stderr = profile_errors(block_rows, st.profile);
  double m;
  mean_stderr(ket, m, st.KE_T_stderr);
  mean_stderr(ker, m, st.KE_R_stderr);
  mean_stderr(k, m, st.K_stderr);
  mean_stderr(kn, m, st.K_number_weighted_stderr);
  mean_stderr(to, m, st.T_o_fit_stderr);
  // An undefined value has an undefined error (not the blocks' spread of a value the whole run lacks).
  if (!std::isfinite(st.K)) st.K_stderr = std::numeric_limits<double>::quiet_NaN();
  if (!std::isfinite(st.K_number_weighted)) st.K_number_weighted_stderr = std::numeric_limits<double>::quiet_NaN();
  if (!std::isfinite(st.T_o_fit)) st.T_o_fit_stderr = std::numeric_limits<double>::quiet_NaN();

  const double u0 = scene.base_velocity(), e = scene.law.e_n, nd2 = scene.number_density;
  const double ih = contact::kInertiaFactor, b2 = 1.0 - median_beta * median_beta;
  const double pref = std::sqrt(2.0) * u0 * u0 / (std::numbers::pi * nd2);
  st.T_o_eq6 = pref / (1.0 - e * e);
  st.T_o_eq7 = pref / ((1.0 - e * e) + b2);
  st.T_o_eq8 = pref / ((1.0 - e * e) + ih / (1.0 + ih) * b2 + st.T_Ro_over_T_o * b2 / (1.0 + ih));
  return st;
}

namespace {
// Quartiles (gsl_stats_quantile_from_sorted_data: linear interpolation at f(n − 1)); x is sorted.
void quartiles(std::vector<double>& x, double out[3]) {
  for (int q = 1; q <= 3; ++q) out[q - 1] = quantile(x, 0.25 * q);
}
}  // namespace

double quantile(std::vector<double>& x, double f) {
  if (x.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(x.begin(), x.end());
  return gsl_stats_quantile_from_sorted_data(x.data(), 1, x.size(), f);
}

ContactStatistics contact_statistics(const std::vector<ContactRecord>& records, long contacts) {
  ContactStatistics cs;
  cs.contacts = contacts;
  cs.recorded = static_cast<long>(records.size());
  std::vector<double> de, ex, th, be, dt;
  long gross = 0, stick = 0, slip = 0;
  long beta_nonpositive = 0, beta_sticking = 0, beta_at[4] = {};
  for (const auto& r : records) {
    if (!r.binary) continue;
    ++cs.binary;
    if (r.j < 0) continue;
    ++cs.pair_binary;
    de.push_back(r.delta_E);
    ex.push_back(r.exchange);
    th.push_back(r.theta);
    be.push_back(r.beta);
    dt.push_back(r.delta_E_tangential);
    if (r.beta <= 0.0) ++beta_nonpositive;
    if (r.beta >= kBetaStickingThreshold) ++beta_sticking;
    for (int k = 0; k < 4; ++k)
      if (r.beta >= kBetaStickingThresholds[k]) ++beta_at[k];
    switch (r.regime) {
      case collision::Regime::gross_sliding:
        ++gross;
        break;
      case collision::Regime::sticking:
        ++stick;
        break;
      case collision::Regime::stick_slip:
        ++slip;
        break;
    }
  }
  quartiles(de, cs.q[0]);
  quartiles(ex, cs.q[1]);
  quartiles(th, cs.q[2]);
  quartiles(be, cs.q[3]);
  quartiles(dt, cs.q_tangential);
  // ΔE ≤ 0 is post − pre: the median loss is −Q2(ΔE).
  cs.theta_Q2_ratio_tangential = cs.q[1][1] / cs.q_tangential[1];
  cs.theta_Q2_ratio_total = cs.q[1][1] / -cs.q[0][1];
  const double n = static_cast<double>(cs.pair_binary);
  if (n > 0) {
    cs.gross_sliding_fraction = gross / n;
    cs.sticking_fraction = stick / n;
    cs.stick_slip_fraction = slip / n;
    cs.beta_sliding_fraction = beta_nonpositive / n;
    cs.beta_positive_fraction = 1.0 - cs.beta_sliding_fraction;
    cs.beta_sticking_fraction = beta_sticking / n;
    cs.beta_stick_slip_fraction = cs.beta_positive_fraction - cs.beta_sticking_fraction;
    for (int k = 0; k < 4; ++k) cs.beta_sticking_fraction_at[k] = beta_at[k] / n;
  }
  return cs;
}

}  // namespace stickslip::bulk
