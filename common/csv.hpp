#pragma once
// CSV as the project writes and reads it.
//
// Writing: a file's columns are one list of (name, formatter), so that its header and its rows
// cannot drift apart. A number that is not finite (an undefined value: NaN, ±inf) is an empty cell,
// never "nan" or "inf" in the text.
// Reading: `Reader` splits rows at commas (no quoting: the project's CSV cells hold none), keeps the
// '#' comment lines (the provenance header) and finds columns by their header name.
#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <functional>
#include <istream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace stickslip::csv {

using Buffer = fmt::memory_buffer;

template <class Row>
struct Column {
  std::string name;
  std::function<void(Buffer&, const Row&)> put;
};
template <class Row>
using Columns = std::vector<Column<Row>>;

namespace detail {
// `x` by std::to_chars with printf's conversion (%.{digits}g, f or e: the standard defines it so),
// ~1.5x faster than {fmt}'s format_to for the 2.3 million numbers of a default contacts.csv.
inline void put_number(Buffer& out, double x, std::chars_format format, int digits) {
  if (!std::isfinite(x)) return;  // an undefined value: an empty cell
  char text[400];                 // %.{digits}f of the largest double: 309 digits, the point, up to 17 decimals
  const auto r = std::to_chars(text, text + sizeof text, x, format, digits);
  if (r.ec != std::errc()) throw std::length_error("csv: a number too long for its cell");
  out.append(text, r.ptr);
}
}  // namespace detail

// printf's %.{digits}g, or an empty cell.
inline void general(Buffer& out, double x, int digits) {
  detail::put_number(out, x, std::chars_format::general, digits);
}
// printf's %.{digits}f, or an empty cell.
inline void fixed(Buffer& out, double x, int digits) { detail::put_number(out, x, std::chars_format::fixed, digits); }
// printf's %.{digits}e, or an empty cell.
inline void scientific(Buffer& out, double x, int digits) {
  detail::put_number(out, x, std::chars_format::scientific, digits);
}
inline void integer(Buffer& out, long x) { fmt::format_to(std::back_inserter(out), "{}", x); }
inline void text(Buffer& out, std::string_view s) { out.append(s); }

// "name1,name2,...\n"
template <class Row>
std::string header(const Columns<Row>& columns) {
  std::string h;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (c) h += ',';
    h += columns[c].name;
  }
  return h + '\n';
}

// Appends one row (with its newline) to `out`.
template <class Row>
void append_row(Buffer& out, const Columns<Row>& columns, const Row& row) {
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (c) out.push_back(',');
    columns[c].put(out, row);
  }
  out.push_back('\n');
}

// The cells of one line between commas ("a,,b" has an empty middle cell; "a," an empty last one).
inline std::vector<std::string> split(std::string_view line) {
  std::vector<std::string> cells;
  for (std::size_t start = 0;;) {
    const std::size_t comma = line.find(',', start);
    cells.emplace_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) return cells;
    start = comma + 1;
  }
}

// A CSV file read row by row: '#' lines (anywhere) are kept as comments, empty lines skipped, the
// first other line is the header. Errors name the file and line: "PATH:LINE: short row".
class Reader {
 public:
  Reader(std::istream& in, std::string path) : in_(in), path_(std::move(path)) {
    if (!read_line()) throw std::runtime_error(path_ + ": no header line");
    header_ = cells_;
    cells_.clear();
  }

  // Reads the next row; false at the end of the file.
  bool next() { return read_line(); }

  const std::string& path() const { return path_; }
  long line() const { return line_; }
  const std::string& comments() const { return comments_; }  // each with its '\n'
  const std::vector<std::string>& header() const { return header_; }
  const std::vector<std::string>& cells() const { return cells_; }

  // The index of a header name; throws "PATH: no column NAME".
  std::size_t column(std::string_view name) const {
    for (std::size_t i = 0; i < header_.size(); ++i)
      if (header_[i] == name) return i;
    throw std::runtime_error(path_ + ": no column " + std::string(name));
  }
  bool has_column(std::string_view name) const {
    for (const auto& h : header_)
      if (h == name) return true;
    return false;
  }
  // The current row's cell; throws "PATH:LINE: short row".
  const std::string& cell(std::size_t i) const {
    if (i >= cells_.size()) throw std::runtime_error(path_ + ":" + std::to_string(line_) + ": short row");
    return cells_[i];
  }
  const std::string& operator[](std::string_view name) const { return cell(column(name)); }

 private:
  bool read_line() {
    std::string line;
    while (std::getline(in_, line)) {
      ++line_;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.empty()) continue;
      if (line[0] == '#') {
        comments_ += line + '\n';
        continue;
      }
      cells_ = split(line);
      return true;
    }
    return false;
  }

  std::istream& in_;
  std::string path_;
  long line_ = 0;
  std::string comments_;
  std::vector<std::string> header_, cells_;
};

}  // namespace stickslip::csv
