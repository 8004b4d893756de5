// summary.json of a run (run_files.hpp): every statistic of the run, its settings and provenance.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "bulk/io/run_files.hpp"

namespace stickslip::bulk {

namespace {

using nlohmann::json;

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

}  // namespace

std::string summary_json(const RunRecord& run, const RunInfo& info, const RunStatistics& stats) {
  const Scene& s = run.scene;
  const BedStatistics& st = stats.bed;
  const ContactStatistics& cs = stats.contacts;
  const double median_beta = stats.median_beta;
  const double u0 = s.base_velocity();
  json j;
  j["K"] = num(st.K);
  j["K_stderr"] = num(st.K_stderr);
  j["KE_T"] = num(st.KE_T);
  j["KE_T_stderr"] = num(st.KE_T_stderr);
  j["KE_R"] = num(st.KE_R);
  j["KE_R_stderr"] = num(st.KE_R_stderr);
  j["K_number_weighted"] = num(st.K_number_weighted);
  j["K_number_weighted_stderr"] = num(st.K_number_weighted_stderr);
  j["bed_height"] = num(st.bed_height);
  j["T_o_fit"] = num(st.T_o_fit);
  j["T_o_fit_stderr"] = num(st.T_o_fit_stderr);
  j["T_o_fit_counting_stderr"] = num(st.T_o_fit_counting_stderr);
  j["T_o_fit_range"] = {num(st.fit_z_min), num(st.fit_z_max)};
  j["T_o_eq6"] = num(st.T_o_eq6);
  j["T_o_eq7"] = num(st.T_o_eq7);
  j["T_o_eq8"] = num(st.T_o_eq8);
  j["U0_sq_over_T_o_fit"] = num(st.T_o_fit > 0 ? u0 * u0 / st.T_o_fit : std::nan(""));
  j["Nd2_one_minus_en2"] = s.number_density * (1 - s.law.e_n * s.law.e_n);
  j["T_Ro_over_T_o"] = num(st.T_Ro_over_T_o);
  j["median_pair_beta"] = num(median_beta);
  const char* names[4] = {"delta_E", "E_exch", "theta", "beta"};
  for (int q = 0; q < 4; ++q)
    for (int k = 0; k < 3; ++k) j[std::string(names[q]) + "_q" + std::to_string(k + 1)] = num(cs.q[q][k]);
  j["gross_sliding_fraction"] = cs.gross_sliding_fraction;
  j["sticking_fraction"] = cs.sticking_fraction;
  j["stick_slip_fraction"] = cs.stick_slip_fraction;
  for (int k = 0; k < 3; ++k) j["delta_E_tangential_q" + std::to_string(k + 1)] = num(cs.q_tangential[k]);
  j["beta_sliding_fraction"] = cs.beta_sliding_fraction;
  j["beta_positive_fraction"] = cs.beta_positive_fraction;
  j["beta_stick_slip_fraction"] = cs.beta_stick_slip_fraction;
  j["beta_sticking_fraction"] = cs.beta_sticking_fraction;
  j["beta_sticking_threshold"] = kBetaStickingThreshold;
  {
    json at = json::object();
    for (int k = 0; k < 4; ++k) {
      char key[16];
      std::snprintf(key, sizeof key, "%g", kBetaStickingThresholds[k]);
      at[key] = cs.beta_sticking_fraction_at[k];
    }
    j["beta_sticking_fraction_by_threshold"] = at;
  }
  j["theta_Q2_ratio_tangential"] = num(cs.theta_Q2_ratio_tangential);
  j["theta_Q2_ratio_total"] = num(cs.theta_Q2_ratio_total);
  j["contacts"] = cs.contacts;
  j["contacts_recorded"] = cs.recorded;
  j["binary_contacts_recorded"] = cs.binary;
  j["binary_pair_contacts_recorded"] = cs.pair_binary;
  j["samples"] = st.samples;
  j["sampled_time"] = st.sampled_time;
  j["sample_interval_taken"] = stats.sample_interval;
  j["blocks"] = st.blocks_used;
  j["N"] = s.particle_count();
  j["U_0"] = u0;
  j["t_c"] = s.contact_time();
  j["simulated_time"] = run.time;
  j["steps"] = run.steps;
  j["wall_seconds"] = info.wall_seconds;
  if (run.engine.summarize) run.engine.summarize(j, info.wall_seconds);
  j["restarted"] = info.restarted;
  j["engine"] = run.engine.name;
  j["integrator"] = run.engine.integrator;
  json dts = json::array();
  for (const auto& stg : s.stages)
    dts.push_back({{"stage", stg.name},
                   {"dt", s.dt(stg)},
                   {"steps_per_tc", stg.steps_per_tc},
                   {"duration", stg.duration},
                   {"sample", stg.sample}});
  j["dt"] = dts;
  j["scene"] = to_json(s);
  j["code_version"] = info.provenance.version;
  j["command"] = info.provenance.command_line;
  // Each note is one sentence written in two literals (clang-tidy takes that for a missing comma).
  // NOLINTBEGIN(bugprone-suspicious-missing-comma)
  j["notes"] = {
      "K = KE_T/KE_R, height averages (1/h) int_0^h over bins with particles, h = bed_height; errors are "
      "standard errors over `blocks` equal blocks of the sampled time",
      "T_o_fit is dimensional (units g d) from ln(volume fraction) = c - g z/T_o over T_o_fit_range; "
      "T_o_eq6..8 are the paper's eqs. (6)-(8) with the median binary pair beta",
      "contact quartiles are over recorded binary pair contacts; energies in m U_0^2",
      "regimes two ways: gross_sliding/sticking/stick_slip_fraction from the stick/slip log of each contact; "
      "beta_*_fraction the paper's classes by beta (sliding beta <= 0, positive = the paper's stick-slip 0 < beta <= "
      "1, "
      "split at beta_sticking_threshold into stick_slip and sticking)",
      "Theta three ways: theta_Q2_ratio_tangential = Q2(E_exch)/Q2(delta_E_tangential), the paper's Fig. 5 "
      "(delta_E_tangential = I/(1+I) (1 - beta^2)/4 |r x G|^2); theta_Q2_ratio_total = Q2(E_exch)/Q2(-delta_E) with "
      "the total loss; theta_q2 = median of the per-contact E_exch/|delta_E|"};
  // NOLINTEND(bugprone-suspicious-missing-comma)
  if (st.samples == 0)
    j["notes"].push_back(
        "no samples: the sampling stages are shorter than sample_interval (or none samples); "
        "every profile statistic is null");
  if (st.samples > 0 && !std::isfinite(st.K))
    j["notes"].push_back(
        "K is null: KE_R is 0 (no spin variance above the round-off of its sums, e.g. mu = 0 or a lone "
        "particle), so the ratio KE_T/KE_R is undefined");
  if (st.samples > 0 && st.blocks_used < 2)
    j["notes"].push_back("fewer than two sampling blocks hold samples: every *_stderr is null (undefined)");
  if (!std::isfinite(median_beta))
    j["notes"].push_back("no contacts: no binary pair contact was recorded (max_contact_records = " +
                         std::to_string(s.max_contact_records) +
                         "), so median_pair_beta, T_o_eq7 and T_o_eq8 are null");
  if (!(s.base_velocity() > 0))
    j["notes"].push_back("U_0 = 0 (still wall): velocities are in units of sqrt(g d) = 1 instead of U_0");

  return j.dump(2) + "\n";
}

}  // namespace stickslip::bulk
