// Reading and checking measured restitution data (restitution_data.hpp).
#include "collision/calibration/restitution_data.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <istream>
#include <optional>
#include <sstream>

#include "common/csv.hpp"
#include "common/parameter_error.hpp"
#include "contact/lsd_parameters.hpp"

namespace stickslip::collision {

namespace {

constexpr Observable kObservables[] = {Observable::beta, Observable::e_t, Observable::e_n};

std::optional<Observable> observable_from_string(std::string_view s) {
  for (Observable o : kObservables)
    if (s == to_string(o)) return o;
  return std::nullopt;
}

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return std::string(s.substr(b, e - b + 1));
}

std::vector<std::string> split_cells(const std::string& line) {
  std::vector<std::string> cells = csv::split(line);
  for (std::string& c : cells) c = trim(c);
  return cells;
}

// Where a refused cell sits: "NAME row R column C" (rows counted from 1 after the header).
std::string where(const std::string& name, std::size_t row, const std::string& column) {
  return name + " row " + std::to_string(row + 1) + " " + column;
}

double parse_cell(const std::string& cell, const std::string& where_) {
  double v = 0.0;
  const auto r = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  if (cell.empty() || r.ec != std::errc() || r.ptr != cell.data() + cell.size())
    throw ParameterError(where_, cell.empty() ? std::string("\"\"") : cell, "a number");
  return v;
}

void require_in(const std::string& name, double v, double lo, double hi, bool open, const char* range) {
  const bool ok = std::isfinite(v) && (open ? (v > lo && v < hi) : (v >= lo && v <= hi));
  if (!ok) throw ParameterError(name, v, range);
}

// The header: where `angle` is, and for each measured column where its values and errors are.
struct Layout {
  std::size_t angle = 0;
  std::vector<std::pair<Observable, std::size_t>> values;
  std::vector<std::pair<Observable, std::size_t>> errors;
};

Layout read_header(const std::vector<std::string>& header, const std::string& name) {
  Layout l;
  std::optional<std::size_t> angle;
  std::vector<std::string> seen;
  for (std::size_t c = 0; c < header.size(); ++c) {
    const std::string& h = header[c];
    if (std::find(seen.begin(), seen.end(), h) != seen.end())
      throw ParameterError(name + " column", h, "each column once");
    seen.push_back(h);
    if (h == "angle") {
      angle = c;
      continue;
    }
    const bool is_error = h.size() > 4 && h.compare(h.size() - 4, 4, "_err") == 0;
    const auto o = observable_from_string(is_error ? h.substr(0, h.size() - 4) : h);
    if (!o) throw ParameterError(name + " column", h, "one of angle, beta, beta_err, e_t, e_t_err, e_n, e_n_err");
    (is_error ? l.errors : l.values).emplace_back(*o, c);
  }
  if (!angle) throw ParameterError(name + " column", "angle", "present (the impact angle in degrees)");
  l.angle = *angle;
  if (l.values.empty()) throw ParameterError(name + " columns", "angle only", "at least one of beta, e_t, e_n");
  for (const auto& [o, c] : l.errors) {
    const bool has_value =
        std::any_of(l.values.begin(), l.values.end(), [o = o](const auto& v) { return v.first == o; });
    if (!has_value)
      throw ParameterError(name + " column", header[c], "its column " + std::string(to_string(o)) + " too");
  }
  return l;
}

}  // namespace

std::string_view to_string(Observable o) {
  switch (o) {
    case Observable::beta:
      return "beta";
    case Observable::e_t:
      return "e_t";
    case Observable::e_n:
      return "e_n";
  }
  return "?";
}

// Tangential impulse J on the sphere: Δv_t = J/m_eff-part and Δv_s = J/m_t with m_t = m_eff Î/(1+Î)
// (docs/model.md), so Δv_t = Î/(1+Î) Δv_s = −Î/(1+Î) (1+β) v_t without spin: e_t = (1 − Îβ)/(1 + Î).
double tangential_restitution_from_beta(double beta) {
  constexpr double q = contact::kInertiaFactor;
  return (1.0 - q * beta) / (1.0 + q);
}

double beta_from_tangential_restitution(double e_t) {
  constexpr double q = contact::kInertiaFactor;
  return (1.0 - (1.0 + q) * e_t) / q;
}

void validate(const RestitutionData& d) {
  if (d.rows() == 0) throw ParameterError("data rows", 0.0, "at least 2 (none given)");
  if (d.rows() < 2) throw ParameterError("data rows", static_cast<double>(d.rows()), ">= 2");
  if (d.columns.empty()) throw ParameterError("data columns", "angle only", "at least one of beta, e_t, e_n");
  for (std::size_t i = 0; i < d.rows(); ++i)
    require_in("angle (row " + std::to_string(i + 1) + ")", d.angle_deg[i], 0.0, 90.0, true, "(0, 90) degrees");
  const bool errors = d.has_errors();
  for (const auto& c : d.columns) {
    const std::string col(to_string(c.what));
    if (c.value.size() != d.rows()) throw ParameterError(col, "a column of another length", "one value per row");
    if (c.error.empty() == errors)
      throw ParameterError(col + "_err", errors ? "missing" : "given",
                           "errors on every measured column or on none (they are then estimated from the residuals)");
    if (errors && c.error.size() != d.rows())
      throw ParameterError(col + "_err", "a column of another length", "one per row");
    const bool is_beta = c.what == Observable::beta;
    for (std::size_t i = 0; i < d.rows(); ++i) {
      const std::string at = " (row " + std::to_string(i + 1) + ")";
      require_in(col + at, c.value[i], is_beta ? -1.0 : 0.0, 1.0, false, is_beta ? "[-1, 1]" : "[0, 1]");
      if (errors && !(std::isfinite(c.error[i]) && c.error[i] > 0))
        throw ParameterError(fmt::format("{}_err{}", col, at), c.error[i], "finite, > 0 (one standard deviation)");
    }
  }
}

RestitutionData read_restitution_csv(std::istream& in, const std::string& name) {
  RestitutionData d;
  std::optional<Layout> layout;
  std::vector<std::string> header;
  std::string line;
  std::size_t row = 0;
  while (std::getline(in, line)) {
    const std::string t = trim(line);
    if (t.empty()) continue;
    if (t[0] == '#') {
      d.comments.push_back(trim(std::string_view(t).substr(1)));
      continue;
    }
    const auto cells = split_cells(t);
    if (!layout) {
      header = cells;
      layout = read_header(header, name);
      for (const auto& [o, c] : layout->values) d.columns.push_back({o, {}, {}});
      continue;
    }
    if (cells.size() != header.size())
      throw ParameterError(name + " row " + std::to_string(row + 1), std::to_string(cells.size()) + " cells",
                           std::to_string(header.size()) + " cells, as the header");
    d.angle_deg.push_back(parse_cell(cells[layout->angle], where(name, row, "angle")));
    for (std::size_t k = 0; k < layout->values.size(); ++k)
      d.columns[k].value.push_back(
          parse_cell(cells[layout->values[k].second], where(name, row, header[layout->values[k].second])));
    for (const auto& [o, c] : layout->errors)
      for (auto& col : d.columns)
        if (col.what == o) col.error.push_back(parse_cell(cells[c], where(name, row, header[c])));
    ++row;
  }
  if (!layout) throw ParameterError(name, "empty", "a header line (angle, ...) and at least 2 rows");
  validate(d);
  return d;
}

RestitutionData read_restitution_csv_file(const std::string& path, const std::string& name) {
  std::ifstream in(path);
  if (!in) throw ParameterError(name, path, "a readable file");
  return read_restitution_csv(in, name);
}

}  // namespace stickslip::collision
