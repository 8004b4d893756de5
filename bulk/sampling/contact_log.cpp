#include "bulk/sampling/contact_log.hpp"

#include "bulk/sampling/sampler.hpp"

#include <algorithm>
#include <limits>

namespace stickslip::bulk {

double ContactLog::median_pair_beta() const {
  std::vector<double> b;
  for (const auto& r : records)
    if (r.binary && r.j >= 0) b.push_back(r.beta);
  return quantile(b, 0.5);  // NaN when empty
}

}  // namespace stickslip::bulk
