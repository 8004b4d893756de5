#include "bulk/contact_log.hpp"

#include <algorithm>
#include <limits>

namespace stickslip::bulk {

double ContactLog::median_pair_beta() const {
  std::vector<double> b;
  for (const auto& r : records)
    if (r.binary && r.j >= 0) b.push_back(r.beta);
  if (b.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(b.begin(), b.begin() + b.size() / 2, b.end());
  return b[b.size() / 2];
}

}  // namespace stickslip::bulk
