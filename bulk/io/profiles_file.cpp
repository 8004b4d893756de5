// profiles.csv of a run (run_files.hpp): per bin of z, the count, volume fraction, temperatures,
// their ratios, mean velocities and spins, and the block standard errors.
#include <fmt/format.h>

#include <string>

#include "bulk/io/run_files.hpp"
#include "common/csv.hpp"

namespace stickslip::bulk {

namespace {

// One bin: its means and, beside them, their standard errors over the sampling blocks (the count
// field of `err` is the number of blocks in which the bin is populated).
struct Bin {
  const ProfileRow& mean;
  const ProfileRow& err;
};

double mean_T(const ProfileRow& r) { return (r.T[0] + r.T[1] + r.T[2]) / 3.0; }
double mean_TR(const ProfileRow& r) { return (r.TR[0] + r.TR[1] + r.TR[2]) / 3.0; }
// T/T_R, undefined (an empty cell) where T_R = 0.
double ratio(double a, double b) { return b > 0 ? a / b : std::nan(""); }

// The columns of profiles.csv: %.6g for z and the mean velocities and spins, %.0f for counts, %.9g
// for the volume fraction, temperatures and ratios, %.4g for the errors (empty below two blocks).
const csv::Columns<Bin>& columns() {
  using csv::Buffer, csv::general;
  static const csv::Columns<Bin> c = [] {
    csv::Columns<Bin> c = {
        {"z", [](Buffer& o, const Bin& b) { general(o, b.mean.z, 6); }},
        {"count", [](Buffer& o, const Bin& b) { csv::fixed(o, b.mean.count, 0); }},
        {"volume_fraction", [](Buffer& o, const Bin& b) { general(o, b.mean.volume_fraction, 9); }},
    };
    static constexpr const char* kAxes[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k)
      c.push_back({fmt::format("T_{}", kAxes[k]), [k](Buffer& o, const Bin& b) { general(o, b.mean.T[k], 9); }});
    for (int k = 0; k < 3; ++k)
      c.push_back({fmt::format("T_R{}", kAxes[k]), [k](Buffer& o, const Bin& b) { general(o, b.mean.TR[k], 9); }});
    c.push_back({"T", [](Buffer& o, const Bin& b) { general(o, mean_T(b.mean), 9); }});
    c.push_back({"T_R", [](Buffer& o, const Bin& b) { general(o, mean_TR(b.mean), 9); }});
    for (int k = 0; k < 3; ++k)
      c.push_back({fmt::format("T_{0}_over_T_R{0}", kAxes[k]),
                   [k](Buffer& o, const Bin& b) { general(o, ratio(b.mean.T[k], b.mean.TR[k]), 9); }});
    c.push_back({"T_over_T_R", [](Buffer& o, const Bin& b) { general(o, ratio(mean_T(b.mean), mean_TR(b.mean)), 9); }});
    for (int k = 0; k < 3; ++k)
      c.push_back(
          {fmt::format("mean_v{}", kAxes[k]), [k](Buffer& o, const Bin& b) { general(o, b.mean.mean_v[k], 6); }});
    for (int k = 0; k < 3; ++k)
      c.push_back({fmt::format("mean_Omega_{}", kAxes[k]),
                   [k](Buffer& o, const Bin& b) { general(o, b.mean.mean_omega[k], 6); }});
    c.push_back({"blocks_populated", [](Buffer& o, const Bin& b) { csv::fixed(o, b.err.count, 0); }});
    // A standard error needs two blocks: an empty cell below that.
    auto error = [](double ProfileRow::*field) {
      return [field](Buffer& o, const Bin& b) {
        if (b.err.count >= 2) general(o, b.err.*field, 4);
      };
    };
    auto error_of = [](double(ProfileRow::*field)[3], int k) {
      return [field, k](Buffer& o, const Bin& b) {
        if (b.err.count >= 2) general(o, (b.err.*field)[k], 4);
      };
    };
    c.push_back({"volume_fraction_err", error(&ProfileRow::volume_fraction)});
    for (int k = 0; k < 3; ++k) c.push_back({fmt::format("T_{}_err", kAxes[k]), error_of(&ProfileRow::T, k)});
    for (int k = 0; k < 3; ++k) c.push_back({fmt::format("T_R{}_err", kAxes[k]), error_of(&ProfileRow::TR, k)});
    return c;
  }();
  return c;
}

}  // namespace

std::string profiles_csv(const std::string& header, const BedStatistics& st) {
  csv::Buffer p;
  fmt::format_to(std::back_inserter(p),
                 "{}# samples: {}, sampled_time: {:g}\n"
                 "# columns: z [d] from the vibrating base (bin centre), count = particle-samples in the bin;\n"
                 "# *_err = standard error over the sampling blocks in which the bin is populated "
                 "(blocks_populated; empty where fewer than two); ratios empty where the denominator is 0\n",
                 header, st.samples, st.sampled_time);
  p.append(csv::header(columns()));
  int last = 0;
  for (int k = 0; k < static_cast<int>(st.profile.size()); ++k)
    if (st.profile[k].count > 0) last = k;
  for (int k = 0; st.samples > 0 && k <= last; ++k)
    csv::append_row(p, columns(), Bin{st.profile[k], st.profile_stderr[k]});
  return fmt::to_string(p);
}

}  // namespace stickslip::bulk
