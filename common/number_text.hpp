#pragma once
// A number as written and the double it was parsed to: a value that underflowed (1e-400 → 0, 1e-310 →
// a subnormal that keeps few of the digits written) or overflowed (1e400 → inf) is not the value the
// user wrote, and is refused by name rather than run (μ = 1e-400 used to run as μ = 0). Shared by
// every parser of user numbers: --set and --vary (bulk/scene/scene.cpp), scene files
// (common/json_number_check.hpp) and the command line's floating-point options (app/number_options.cpp).
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <string>

#include "common/parameter_error.hpp"

namespace stickslip {

// `text` read whole as one number (strtod: leading blanks allowed, nothing after it), or nullopt.
inline std::optional<double> whole_number(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) return std::nullopt;
  return v;
}

// Throws ParameterError(name, text, ...) when `value`, parsed from `text`, is not the number written.
inline void require_representable(const std::string& name, const std::string& text, double value) {
  // A zero is written when no digit 1-9 comes before the exponent ("0", "0.0e5", "-0").
  const auto digit = text.find_first_of("123456789"), exponent = text.find_first_of("eE");
  const bool zero_written = digit == std::string::npos || (exponent != std::string::npos && digit > exponent);
  if ((value == 0.0 && !zero_written) || (value != 0.0 && std::abs(value) < std::numeric_limits<double>::min()))
    throw ParameterError(name, text, "0 or a number of magnitude >= 2.2250738585072014e-308 (it underflows a double)");
  const bool infinity_written = text.find_first_of("iI") != std::string::npos;
  if (std::isinf(value) && !infinity_written)
    throw ParameterError(name, text, "a number of magnitude <= 1.7976931348623157e+308 (it overflows a double)");
}

}  // namespace stickslip
