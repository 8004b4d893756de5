#pragma once
// Measured restitution of a material against the impact angle: what `stickslip calibrate` fits.
//
// A CSV file: `#` comment lines (the data's source), then a header with `angle` (impact angle γ from
// the normal in degrees, tan γ = |v_s|/v_n of the contact point) and one or more measured columns,
// each optionally with `<name>_err` (one standard deviation):
//   beta — this project's rotational restitution β = −v_s'·k̂/|v_s| (docs/model.md);
//   e_t  — tangential restitution of the centre velocity of a sphere that arrives without spin,
//          e_t = v_t'/v_t = (1 − Î β)/(1 + Î) (docs/model.md, "Tangential restitution of the centre");
//   e_n  — normal restitution −v_n'/v_n.
// Either every measured column carries its errors or none does (then they are estimated from the
// residuals of the fit).
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

namespace stickslip::collision {

enum class Observable { beta, e_t, e_n };
std::string_view to_string(Observable o);

struct MeasuredColumn {
  Observable what = Observable::beta;
  std::vector<double> value;
  std::vector<double> error;  // one standard deviation per row; empty: not given
};

struct RestitutionData {
  std::vector<double> angle_deg;
  std::vector<MeasuredColumn> columns;  // in the order of the file's header
  std::vector<std::string> comments;    // the `#` lines, without the leading `#`, in order
  bool has_errors() const { return !columns.empty() && !columns.front().error.empty(); }
  std::size_t rows() const { return angle_deg.size(); }
  std::size_t measurements() const { return rows() * columns.size(); }
};

// e_t of a sphere arriving without spin from β, and back (pair and wall alike; docs/model.md).
double tangential_restitution_from_beta(double beta);
double beta_from_tangential_restitution(double e_t);

// Throws ParameterError naming the first bad entry: no rows, fewer than 2 rows, angles outside
// (0°, 90°), β outside [−1, 1], e_t or e_n outside [0, 1], non-finite values, errors ≤ 0, errors on
// some columns only, columns of unequal length.
void validate(const RestitutionData& d);

// Reads and validates a CSV as described above; `name` is the parameter named in refusals (the
// command-line option, e.g. "--data"). Throws ParameterError for a missing `angle` column, an
// unknown or repeated column, a `<name>_err` without its column, a row of the wrong length, a cell
// that is not a number, and everything validate() refuses.
RestitutionData read_restitution_csv(std::istream& in, const std::string& name);
RestitutionData read_restitution_csv_file(const std::string& path, const std::string& name);

}  // namespace stickslip::collision
