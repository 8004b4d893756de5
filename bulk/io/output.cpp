#include "bulk/io/output.hpp"

#include "common/plot.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace stickslip::bulk {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string metadata(const RunRecord& run, const RunInfo& info) {
  const Scene& s = run.scene;
  std::ostringstream o;
  o.precision(10);
  o << "# code_version: " << info.provenance.version << '\n'
    << "# command: " << info.provenance.command_line << '\n'
    << "# engine: " << run.engine.name << ", integrator: " << run.engine.integrator << '\n'
    << "# t_c: " << s.contact_time() << " (" << contact::to_string(s.tc_contact) << " contact, "
    << contact::to_string(s.law.end_rule) << " end rule)\n"
    << "# dt: " << run.engine.time_step_text << '\n'
    << "# N: " << s.particle_count() << '\n'
    << "# U_0: " << s.base_velocity() << " (2 pi A f)\n"
    << (s.base_velocity() > 0 ? "" : "# velocity unit U = sqrt(g d) = 1 in place of U_0 (the wall is still)\n")
    << "# normalisation: v/U_0, Omega = d omega/(2 U_0), T_i = 1/2 <(v_i - <v_i>)^2>, "
       "T_R,i = (I_hat/2) <(Omega_i - <Omega_i>)^2>, I_hat = 2/5; z from the vibrating base\n"
    << "# scene: " << to_json(s).dump() << '\n';
  return o.str();
}

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

}  // namespace

EngineDescription describe(const Engine& e) {
  return {std::string(e.name()), e.integrator(), e.time_step_text(), e.map_integrator(contact::ContactKind::pair),
          e.map_integrator(contact::ContactKind::wall),
          [&e](nlohmann::json& summary, double wall_seconds) { e.summarize(summary, wall_seconds); }};
}

namespace {
// The mean time between the samples of the sampling stages, weighted by their planned samples.
double sample_interval_taken(const Bed& bed) {
  const Scene& s = bed.scene();
  double samples = 0, time = 0;
  for (int k = 0; k < static_cast<int>(s.stages.size()); ++k) {
    if (!s.stages[k].sample) continue;
    const StageGrid g = bed.engine().grid(k);
    const double n = static_cast<double>(g.quanta / g.sample_every);
    samples += n;
    time += n * static_cast<double>(g.sample_every) * g.quantum;
  }
  return samples > 0 ? time / samples : s.sample_interval;
}
}  // namespace

RunRecord record_of(const Bed& bed) {
  return {bed.scene(),         bed.sampler(), bed.contact_log(), bed.clock().time, bed.clock().total_steps,
          describe(bed.engine()), sample_interval_taken(bed)};
}

void write_outputs(const std::string& dir, const RunRecord& run, const RunInfo& info) {
  fs::create_directories(dir);
  const Scene& s = run.scene;
  const double median_beta = run.log.median_pair_beta();
  const BedStatistics st =
      analyse(run.sampler, s, run.sample_interval > 0 ? run.sample_interval : s.sample_interval, median_beta);
  const ContactStatistics cs = contact_statistics(run.log.records, run.log.ended);
  const std::string meta = metadata(run, info);

  // profiles.csv
  std::ostringstream p;
  p << meta << "# samples: " << st.samples << ", sampled_time: " << st.sampled_time << '\n'
    << "# columns: z [d] from the vibrating base (bin centre), count = particle-samples in the bin;\n"
    << "# *_err = standard error over the sampling blocks in which the bin is populated (blocks_populated; "
       "empty where fewer than two); ratios empty where the denominator is 0\n"
    << "z,count,volume_fraction,T_x,T_y,T_z,T_Rx,T_Ry,T_Rz,T,T_R,T_x_over_T_Rx,T_y_over_T_Ry,T_z_over_T_Rz,T_over_T_R,"
       "mean_vx,mean_vy,mean_vz,mean_Omega_x,mean_Omega_y,mean_Omega_z,blocks_populated,volume_fraction_err,"
       "T_x_err,T_y_err,T_z_err,T_Rx_err,T_Ry_err,T_Rz_err\n";
  int last = 0;
  for (int k = 0; k < static_cast<int>(st.profile.size()); ++k)
    if (st.profile[k].count > 0) last = k;
  char line[1024];
  for (int k = 0; st.samples > 0 && k <= last; ++k) {
    const auto& r = st.profile[k];
    const double T = (r.T[0] + r.T[1] + r.T[2]) / 3.0, TR = (r.TR[0] + r.TR[1] + r.TR[2]) / 3.0;
    auto ratio = [](double a, double b) { return b > 0 ? a / b : std::nan(""); };
    std::snprintf(line, sizeof line,
                  "%.6g,%.0f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n",
                  r.z, r.count, r.volume_fraction, r.T[0], r.T[1], r.T[2], r.TR[0], r.TR[1], r.TR[2], T, TR,
                  ratio(r.T[0], r.TR[0]), ratio(r.T[1], r.TR[1]), ratio(r.T[2], r.TR[2]), ratio(T, TR), r.mean_v[0],
                  r.mean_v[1], r.mean_v[2], r.mean_omega[0], r.mean_omega[1], r.mean_omega[2]);
    std::string row;
    {  // an undefined value (a ratio with T_R = 0) is an empty cell, never nan or inf
      std::string cells(line);
      cells.pop_back();  // the newline
      std::size_t start = 0;
      for (std::size_t comma = 0; comma != std::string::npos; start = comma + 1) {
        comma = cells.find(',', start);
        const std::string cell = cells.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        if (start) row += ',';
        if (cell.find("nan") == std::string::npos && cell.find("inf") == std::string::npos) row += cell;
      }
    }
    const ProfileRow& e = st.profile_stderr[k];
    std::snprintf(line, sizeof line, ",%.0f", e.count);
    row += line;
    for (double v : {e.volume_fraction, e.T[0], e.T[1], e.T[2], e.TR[0], e.TR[1], e.TR[2]}) {
      if (e.count >= 2)
        std::snprintf(line, sizeof line, ",%.4g", v);
      else
        std::snprintf(line, sizeof line, ",");
      row += line;
    }
    p << row << '\n';
  }

  // contacts.csv
  std::string contacts_text;
  {
    char* buf = nullptr;
    std::size_t len = 0;
    std::FILE* f = open_memstream(&buf, &len);
    std::fprintf(f, "%s", meta.c_str());
    std::fprintf(f, "# contacts ended in sampling stages: %ld, recorded here: %zu (max_contact_records)\n",
                 run.log.ended, run.log.records.size());
    std::fprintf(f, "# pre = velocities and spins at the contact's first step, post = after its last step; wall "
                    "contacts relative to the wall; j = -1 bottom wall, -2 top wall\n");
    std::fprintf(f, "# n = contact normal at the first step (i to j, particle to wall); beta, e_n, Delta E, E_exch, "
                    "Theta as collision::measure_outcome (eqs. 1-3) in the frame (n, slip direction); energies in m U_0^2\n");
    std::fprintf(f, "%s\n", contact_csv_header());
    for (const auto& r : run.log.records) write_contact_row(f, r);
    std::fclose(f);
    contacts_text.assign(buf, len);
    std::free(buf);
  }

  // summary.json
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
  j["sample_interval_taken"] = run.sample_interval > 0 ? run.sample_interval : s.sample_interval;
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
    dts.push_back({{"stage", stg.name}, {"dt", s.dt(stg)}, {"steps_per_tc", stg.steps_per_tc}, {"duration", stg.duration},
                   {"sample", stg.sample}});
  j["dt"] = dts;
  j["scene"] = to_json(s);
  j["code_version"] = info.provenance.version;
  j["command"] = info.provenance.command_line;
  j["notes"] = {
      "K = KE_T/KE_R, height averages (1/h) int_0^h over bins with particles, h = bed_height; errors are "
      "standard errors over `blocks` equal blocks of the sampled time",
      "T_o_fit is dimensional (units g d) from ln(volume fraction) = c - g z/T_o over T_o_fit_range; "
      "T_o_eq6..8 are the paper's eqs. (6)-(8) with the median binary pair beta",
      "contact quartiles are over recorded binary pair contacts; energies in m U_0^2",
      "regimes two ways: gross_sliding/sticking/stick_slip_fraction from the stick/slip log of each contact; "
      "beta_*_fraction the paper's classes by beta (sliding beta <= 0, positive = the paper's stick-slip 0 < beta <= 1, "
      "split at beta_sticking_threshold into stick_slip and sticking)",
      "Theta three ways: theta_Q2_ratio_tangential = Q2(E_exch)/Q2(delta_E_tangential), the paper's Fig. 5 "
      "(delta_E_tangential = I/(1+I) (1 - beta^2)/4 |r x G|^2); theta_Q2_ratio_total = Q2(E_exch)/Q2(-delta_E) with "
      "the total loss; theta_q2 = median of the per-contact E_exch/|delta_E|"};
  if (st.samples == 0)
    j["notes"].push_back("no samples: the sampling stages are shorter than sample_interval (or none samples); "
                         "every profile statistic is null");
  if (st.samples > 0 && !std::isfinite(st.K))
    j["notes"].push_back("K is null: KE_R is 0 (no spin variance above the round-off of its sums, e.g. mu = 0 or a lone "
                         "particle), so the ratio KE_T/KE_R is undefined");
  if (st.samples > 0 && st.blocks_used < 2)
    j["notes"].push_back("fewer than two sampling blocks hold samples: every *_stderr is null (undefined)");
  if (!std::isfinite(median_beta))
    j["notes"].push_back("no contacts: no binary pair contact was recorded (max_contact_records = " +
                         std::to_string(s.max_contact_records) + "), so median_pair_beta, T_o_eq7 and T_o_eq8 are null");
  if (!(s.base_velocity() > 0))
    j["notes"].push_back("U_0 = 0 (still wall): velocities are in units of sqrt(g d) = 1 instead of U_0");

  // beta_table.csv: β of the impact solver whose collisions the engine's contacts reproduce
  // (Engine::map_integrator: velocity Verlet at the sampling stage's dt for the soft DEM, averaged
  // over 16 touch phases; the collision map's solver for the event engine), pair and wall, for the
  // plot of the bed's β against it (and BedValidation.BinaryPairBetaMatchesTheImpactSolver).
  std::ostringstream bt;
  {
    const collision::IntegratorSettings pair_is = run.engine.pair_map;
    const collision::IntegratorSettings wall_is = run.engine.wall_map;
    const bool verlet = pair_is.integrator == collision::Integrator::verlet;
    const int phases = verlet ? 16 : 1;
    bt << meta << "# impact solver: " << collision::to_string(pair_is.integrator);
    if (verlet)
      bt << ", dt = t_c/" << pair_is.steps_per_tc << " (pair), t_c/" << wall_is.steps_per_tc
         << " (wall), beta averaged over 16 touch phases (phase = (k + 0.5)/16)";
    bt << "\nangle_deg,beta_pair,beta_pair_spread,beta_wall,beta_wall_spread\n";
    for (double angle = 1.0; angle < 90.0; angle += 2.0) {
      bt << angle;
      for (auto kind : {contact::ContactKind::pair, contact::ContactKind::wall}) {
        collision::ImpactSetup setup;
        setup.law = s.law;
        setup.contact = kind;
        setup.angle_deg = angle;
        collision::IntegratorSettings is = kind == contact::ContactKind::pair ? pair_is : wall_is;
        double sum = 0, lo = 1e9, hi = -1e9;
        for (int k = 0; k < phases; ++k) {
          is.phase = (k + 0.5) / phases;
          const double b = collision::solve_impact(setup, is).beta;
          sum += b;
          lo = std::min(lo, b);
          hi = std::max(hi, b);
        }
        bt << ',' << sum / phases << ',' << hi - lo;
      }
      bt << '\n';
    }
  }

  // Each file atomically; the directory as a whole is put in place by RunDirectory::finish.
  write_file_atomic(fs::path(dir) / "beta_table.csv", bt.str());
  write_file_atomic(fs::path(dir) / "profiles.csv", p.str());
  write_file_atomic(fs::path(dir) / "contacts.csv", contacts_text);
  write_file_atomic(fs::path(dir) / "summary.json", j.dump(2) + "\n");
}

bool write_plots(const std::string& dir) {
  return run_plot_script(std::string(STICKSLIP_PLOT_SCRIPT_DIR) + "/plot_profiles.py", {dir}, "stickslip bed");
}

void write_checkpoint(const std::string& dir, const Bed& bed) {
  fs::create_directories(dir);
  write_file_atomic(fs::path(dir) / "checkpoint.bin", bed.serialize());
}

RunDirectory::RunDirectory(const std::string& dir, bool same_run, bool force) : dir_(dir) {
  const fs::path target(dir);
  if (target.filename().empty() || target.filename() == "." || target.filename() == "..")
    throw contact::ParameterError("--out", dir, "a directory name (not empty, '.' or '..', no trailing '/')");
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (!fs::is_directory(parent))
    throw contact::ParameterError("--out", dir, "a path whose parent " + parent.string() + " is a writable directory");
  if (fs::exists(fs::symlink_status(target)) && !fs::is_directory(target))
    throw contact::ParameterError("--out", dir, "a directory (" + dir + " exists and is not a directory)");
  fs::path lock_path = target;
  lock_path += ".lock";
  if (::access(parent.c_str(), W_OK) != 0)
    throw contact::ParameterError("--out", dir, "a path in a writable directory (" + parent.string() + " is not writable)");
  if (!lock_.try_lock(lock_path))
    throw contact::ParameterError("--out", dir,
                                  "a directory no other run is writing (" + lock_path.string() + " is locked by a running stickslip bed)");
  files::remove_stray_temporaries(target);
  if (fs::exists(target) && !same_run && !force)
    throw contact::ParameterError("--out", dir,
                                  "a new directory: " + dir + " exists (another run's outputs); pass --force to replace it");
  // The staging directory is created beside DIR: fail now, not after the run, if that cannot be done.
  const fs::path probe = files::make_staging_directory(target);
  fs::remove(probe, ec);
}

RunDirectory::~RunDirectory() {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(dir_, ec))) lock_.release_and_remove();
}

void RunDirectory::checkpoint(const Bed& bed) const {
  const fs::path staged = files::make_staging_directory(dir_);
  try {
    write_checkpoint(staged.string(), bed);
    files::commit_directory(staged, dir_);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(staged, ec);
    throw;
  }
}

void RunDirectory::finish(const RunRecord& run, const RunInfo& info, bool plots, const Bed* checkpoint_of) const {
  const fs::path staged = files::make_staging_directory(dir_);
  try {
    if (checkpoint_of) write_checkpoint(staged.string(), *checkpoint_of);
    write_outputs(staged.string(), run, info);
    if (plots && !write_plots(staged.string())) {
      std::error_code ec;
      for (const auto& e : fs::directory_iterator(staged))
        if (e.path().extension() == ".png") fs::remove(e.path(), ec);
    }
    files::commit_directory(staged, dir_);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(staged, ec);
    throw;
  }
}

Bed read_checkpoint(const std::string& dir) {
  const fs::path p = fs::path(dir) / "checkpoint.bin";
  if (!fs::is_regular_file(p)) throw std::runtime_error("no checkpoint at " + p.string());
  return Bed::deserialize(read_file(p));
}

}  // namespace stickslip::bulk
