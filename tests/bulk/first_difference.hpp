#pragma once
// Byte-level comparison for the bitwise restart and determinism tests of the bed.
#include <algorithm>
#include <string>

namespace stickslip::bulk {

// Index of the first differing byte (or −1): keeps failure messages short.
inline long first_difference(const std::string& a, const std::string& b) {
  const std::size_t n = std::min(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i)
    if (a[i] != b[i]) return static_cast<long>(i);
  return a.size() == b.size() ? -1 : static_cast<long>(n);
}

}  // namespace stickslip::bulk
