#pragma once
// Profile accumulation and the bed statistics (bulk/README.md "Outputs"): vertical profiles of
// T_i and T_R,i in the paper's normalisation (v/U_0, Ω = dω/(2U_0)), the solid volume fraction,
// bed-height averages KE_T, KE_R, K = KE_T/KE_R with block-averaged standard errors, and T_o
// from the exponential tail of the volume fraction (slope −g z/T_o) against eqs. (6)–(8).
#include <vector>

#include "bulk/sampling/contact_record.hpp"
#include "bulk/scene/scene.hpp"

namespace stickslip::bulk {

// Per bin and block: count, Σv_i, Σv_i², ΣΩ_i, ΣΩ_i² (i = x, y, z), normalised velocities.
inline constexpr int kBinFields = 13;

// Profile bins of the scene: from the wall's lowest position to the lid, bin_width each, one more.
int profile_bins(const Scene& s);

// Adds `count` samples of one particle in one bin to the bin's fields `a` and the totals: v_x, v_y
// and w = Ω constant over them (v in U_0), Σv_z and Σv_z² over them. The one definition of the
// fields' layout: Sampler::add adds one sample (count 1, which multiplies exactly), the event
// engine a run of samples between two collisions of the particle.
inline void add_samples_to_bin(double* a, double& tot_n, double& tot_t, double& tot_r, double count, double vx,
                               double vy, double sum_vz, double sum_vz2, const Vec3& w) {
  a[0] += count;
  a[1] += count * vx;
  a[2] += count * vy;
  a[3] += sum_vz;
  a[4] += count * (vx * vx);
  a[5] += count * (vy * vy);
  a[6] += sum_vz2;
  a[7] += count * w.x;
  a[8] += count * w.y;
  a[9] += count * w.z;
  a[10] += count * (w.x * w.x);
  a[11] += count * (w.y * w.y);
  a[12] += count * (w.z * w.z);
  tot_n += count;
  tot_t += count * (vx * vx + vy * vy) + sum_vz2;  // Σ|v|²
  tot_r += count * (contact::kInertiaFactor * norm2(w));
}

// The units of a sample (bulk/README.md "Outputs"): v/U_0 and Ω = dω/(2U_0), U_0 the scene's
// velocity unit. The one place they are computed: the Sampler and the event engine's held-back
// runs of samples both take them from here.
struct SampleUnits {
  double inv_u0 = 0.0;      // 1/U_0
  double spin_scale = 0.0;  // d/(2U_0)
  bool operator==(const SampleUnits&) const = default;
};
SampleUnits sample_units(const Scene& s);

// The profile sums of a run, per sampling block: planned samples / blocks samples to a block (the
// remainder to the last). A sample is either one configuration (add) or built by its caller
// (begin_sample … end_sample), whose particles may arrive as runs of several samples of one
// particle in one bin, and later than the sample itself (the event engine holds such runs back
// until the particle changes bin or collides, or the block ends: Engine::add_pending).
class Sampler {
 public:
  void init(const Scene& s, long planned_samples);
  // One configuration: z measured from the wall at z_wall; v, ω in simulation units (the sample
  // units of the scene of init).
  void add(const std::vector<Vec3>& position, const std::vector<Vec3>& velocity, const std::vector<Vec3>& omega,
           double z_wall);

  // A sample built by the caller: begin_sample returns the block it belongs to, end_sample counts
  // it. Its particles (and those of earlier samples of the same block held back by the caller) are
  // added to that block with add_run or add_sums, before or after end_sample.
  int begin_sample();
  void end_sample();
  // `count` samples of one particle in bin `bin` of block `block` (add_samples_to_bin).
  void add_run(int block, int bin, double count, double vx, double vy, double sum_vz, double sum_vz2, const Vec3& w) {
    double* tot = &state_.totals[static_cast<std::size_t>(block) * 3];
    add_samples_to_bin(at_mutable(block, bin), tot[0], tot[1], tot[2], count, vx, vy, sum_vz, sum_vz2, w);
  }
  // Sums gathered elsewhere in this layout: bin_sums [bin][field] (bins() × kBinFields) and
  // totals[3], added to block `block`.
  void add_sums(int block, const std::vector<double>& bin_sums, const double totals[3]);

  int bins() const { return bins_; }
  int blocks() const { return blocks_; }
  double bin_width() const { return bin_width_; }
  const SampleUnits& units() const { return units_; }
  long samples() const { return state_.samples; }
  const std::vector<long>& block_samples() const { return state_.block_samples; }
  const std::vector<double>& sums() const { return state_.acc; }       // [block][bin][field]
  const std::vector<double>& totals() const { return state_.totals; }  // [block][3]
  const double* at(int block, int bin) const {
    return &state_.acc[(static_cast<std::size_t>(block) * bins_ + bin) * kBinFields];
  }

  // What a checkpoint holds (the rest follows from the scene of init).
  struct State {
    long samples = 0;
    long samples_per_block = 1;
    std::vector<double> acc;  // [block][bin][field]
    std::vector<long> block_samples;
    std::vector<double> totals;  // [block][3]: particle-samples, Σ|v|², Σ Î|Ω|² (number-weighted K)
  };
  const State& state() const { return state_; }
  // Into a sampler init'ed with the run's scene; false (and nothing changed) if `s` does not fit
  // its blocks and bins.
  bool restore(State s);

 private:
  double* at_mutable(int block, int bin) {
    return &state_.acc[(static_cast<std::size_t>(block) * bins_ + bin) * kBinFields];
  }

  int bins_ = 0;
  int blocks_ = 0;
  double bin_width_ = 0.0;
  SampleUnits units_;
  State state_;
  int open_block_ = -1;  // the block of the sample between begin_sample and end_sample
};

struct ProfileRow {
  double z = 0.0;            // bin centre, from the vibrating base [d]
  double count = 0.0;        // particle-samples in the bin
  double T[3] = {0, 0, 0};   // T_i = ½⟨(v_i − ⟨v_i⟩)²⟩, v in U_0
  double TR[3] = {0, 0, 0};  // T_R,i = (Î/2)⟨(Ω_i − ⟨Ω_i⟩)²⟩, Ω = dω/(2U_0)
  double mean_v[3] = {0, 0, 0};
  double mean_omega[3] = {0, 0, 0};
  double volume_fraction = 0.0;
};

struct BedStatistics {
  std::vector<ProfileRow> profile;
  // Standard error of each field of `profile` over the blocks in which the bin is populated
  // (count = number of such blocks; 0 where fewer than two).
  std::vector<ProfileRow> profile_stderr;
  long samples = 0;
  int blocks_used = 0;
  double sampled_time = 0.0;
  double bed_height = 0.0;                                     // h of the height averages
  double KE_T = 0, KE_T_stderr = 0;                            // (1/h)∫(T_x + T_y + T_z) dz
  double KE_R = 0, KE_R_stderr = 0;                            // (1/h)∫(T_R,x + T_R,y + T_R,z) dz
  double K = 0, K_stderr = 0;                                  // KE_T/KE_R
  double K_number_weighted = 0, K_number_weighted_stderr = 0;  // Σ½|v|²/Σ(Î/2)|Ω|² over particles
  // T_o (dimensional, g d units; = ⟨v_z²⟩ of the barometric tail) from ln φ = c − g z/T_o.
  // T_o_fit_stderr: over the sampling blocks (holds the time correlation of the samples);
  // T_o_fit_counting_stderr: from the weighted fit's covariance, as if every sample were
  // independent (a lower bound in a bed; the error of independent draws).
  double T_o_fit = 0, T_o_fit_stderr = 0, T_o_fit_counting_stderr = 0, fit_z_min = 0, fit_z_max = 0;
  double T_o_eq6 = 0;        // √2 U_0²/(π Nd²(1 − e_n²))
  double T_o_eq7 = 0;        // √2 U_0²/(π Nd²[(1 − e_n²) + (1 − β²)]), β = median binary pair β
  double T_o_eq8 = 0;        // with Î/(1+Î)(1 − β²) + (T_R,o/T_o)(1 − β²)/(1+Î)
  double T_Ro_over_T_o = 0;  // count-weighted mean of T_R/T over the fit range
};

// The paper's classes of a collision by its β (Tiwari, Bose & Kumaran, arXiv:2509.00474): sliding
// if β ≤ 0 (−1 ≤ β ≤ 0 in the paper; a measured β below −1 counts as sliding), stick-slip if
// 0 < β ≤ 1, within which β ≈ +1 is "sticking": here β ≥ kBetaStickingThreshold. The threshold is
// ours (the paper gives none); summary.json carries the sticking fraction at the thresholds of
// kBetaStickingThresholds too, to show its effect.
inline constexpr double kBetaStickingThreshold = 0.9;
inline constexpr double kBetaStickingThresholds[4] = {0.8, 0.9, 0.95, 0.99};

struct ContactStatistics {
  long contacts = 0;  // all contacts that ended in sampling stages
  long recorded = 0;  // those with a record (≤ max_contact_records)
  long binary = 0;
  double q[4][3] = {};          // quartiles (Q1, Q2, Q3) of ΔE, E_exch, Θ, β over binary pair contacts
  double q_tangential[3] = {};  // quartiles of the paper's Fig. 5a ΔE (ContactRecord::delta_E_tangential)
  // Mechanical regime from the stick/slip log of the contact (binary pair contacts).
  double gross_sliding_fraction = 0, sticking_fraction = 0, stick_slip_fraction = 0;
  // The paper's classes by β (binary pair contacts): β ≤ 0; β > 0 (the paper's stick-slip, sticking
  // included), split into 0 < β < kBetaStickingThreshold and β ≥ kBetaStickingThreshold.
  double beta_sliding_fraction = 0, beta_positive_fraction = 0, beta_stick_slip_fraction = 0,
         beta_sticking_fraction = 0;
  double beta_sticking_fraction_at[4] = {};  // β ≥ kBetaStickingThresholds[k]
  // Θ three ways: Q2(E_exch)/Q2(paper's tangential ΔE) (the paper's Fig. 5c), Q2(E_exch)/Q2(|ΔE|)
  // with the total loss, and q[2][1], the median of the per-contact E_exch/|ΔE|. NaN without contacts.
  double theta_Q2_ratio_tangential = 0, theta_Q2_ratio_total = 0;
  long pair_binary = 0;
};

// The f-quantile of x (0 <= f <= 1) by linear interpolation between order statistics at f(n − 1)
// (gsl_stats_quantile_from_sorted_data); x is sorted in place; NaN when empty. The one definition
// of a median and quartiles in bulk/ (median β of the contact log, contact quartiles).
double quantile(std::vector<double>& x, double f);

BedStatistics analyse(const Sampler& s, const Scene& scene, double sample_interval, double median_beta);
ContactStatistics contact_statistics(const std::vector<ContactRecord>& records, long contacts);

}  // namespace stickslip::bulk
