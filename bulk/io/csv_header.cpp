// The '#' header of every CSV of a run (run_files.hpp), and the statistics the files report.
#include <nlohmann/json.hpp>
#include <sstream>

#include "bulk/io/run_files.hpp"

namespace stickslip::bulk {

std::string csv_header(const RunRecord& run, const RunInfo& info) {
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

RunStatistics statistics_of(const RunRecord& run) {
  RunStatistics st;
  st.sample_interval = run.sample_interval > 0 ? run.sample_interval : run.scene.sample_interval;
  st.median_beta = run.log.median_pair_beta();
  st.bed = analyse(run.sampler, run.scene, st.sample_interval, st.median_beta);
  st.contacts = contact_statistics(run.log.records, run.log.ended);
  return st;
}

}  // namespace stickslip::bulk
