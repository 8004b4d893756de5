// profiles.csv of a run (run_files.hpp): per bin of z, the count, volume fraction, temperatures,
// their ratios, mean velocities and spins, and the block standard errors.
#include <cmath>
#include <cstdio>
#include <sstream>

#include "bulk/io/run_files.hpp"

namespace stickslip::bulk {

namespace {

// An undefined value (a ratio with T_R = 0) is an empty cell, never nan or inf.
std::string without_undefined_cells(std::string cells) {
  std::string row;
  std::size_t start = 0;
  for (std::size_t comma = 0; comma != std::string::npos; start = comma + 1) {
    comma = cells.find(',', start);
    const std::string cell = cells.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (start) row += ',';
    if (cell.find("nan") == std::string::npos && cell.find("inf") == std::string::npos) row += cell;
  }
  return row;
}

// The bin's means: z, count, volume fraction, T_i, T_R,i, T, T_R, the ratios, mean v and Ω.
std::string mean_cells(const ProfileRow& r) {
  const double T = (r.T[0] + r.T[1] + r.T[2]) / 3.0, TR = (r.TR[0] + r.TR[1] + r.TR[2]) / 3.0;
  auto ratio = [](double a, double b) { return b > 0 ? a / b : std::nan(""); };
  char line[1024];
  std::snprintf(line, sizeof line,
                "%.6g,%.0f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g",
                r.z, r.count, r.volume_fraction, r.T[0], r.T[1], r.T[2], r.TR[0], r.TR[1], r.TR[2], T, TR,
                ratio(r.T[0], r.TR[0]), ratio(r.T[1], r.TR[1]), ratio(r.T[2], r.TR[2]), ratio(T, TR), r.mean_v[0],
                r.mean_v[1], r.mean_v[2], r.mean_omega[0], r.mean_omega[1], r.mean_omega[2]);
  return without_undefined_cells(line);
}

// blocks_populated, then the standard errors (empty where fewer than two blocks hold the bin).
std::string error_cells(const ProfileRow& e) {
  char cell[64];
  std::snprintf(cell, sizeof cell, ",%.0f", e.count);
  std::string row = cell;
  for (double v : {e.volume_fraction, e.T[0], e.T[1], e.T[2], e.TR[0], e.TR[1], e.TR[2]}) {
    if (e.count >= 2)
      std::snprintf(cell, sizeof cell, ",%.4g", v);
    else
      std::snprintf(cell, sizeof cell, ",");
    row += cell;
  }
  return row;
}

}  // namespace

std::string profiles_csv(const std::string& header, const BedStatistics& st) {
  std::ostringstream p;
  p << header << "# samples: " << st.samples << ", sampled_time: " << st.sampled_time << '\n'
    << "# columns: z [d] from the vibrating base (bin centre), count = particle-samples in the bin;\n"
    << "# *_err = standard error over the sampling blocks in which the bin is populated (blocks_populated; "
       "empty where fewer than two); ratios empty where the denominator is 0\n"
    << "z,count,volume_fraction,T_x,T_y,T_z,T_Rx,T_Ry,T_Rz,T,T_R,T_x_over_T_Rx,T_y_over_T_Ry,T_z_over_T_Rz,T_over_T_R,"
       "mean_vx,mean_vy,mean_vz,mean_Omega_x,mean_Omega_y,mean_Omega_z,blocks_populated,volume_fraction_err,"
       "T_x_err,T_y_err,T_z_err,T_Rx_err,T_Ry_err,T_Rz_err\n";
  int last = 0;
  for (int k = 0; k < static_cast<int>(st.profile.size()); ++k)
    if (st.profile[k].count > 0) last = k;
  for (int k = 0; st.samples > 0 && k <= last; ++k)
    p << mean_cells(st.profile[k]) << error_cells(st.profile_stderr[k]) << '\n';
  return p.str();
}

}  // namespace stickslip::bulk
