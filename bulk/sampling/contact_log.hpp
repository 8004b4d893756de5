#pragma once
// The engine-neutral log of a run's collisions: every contact that ended in a sampling stage is
// counted, the first `capacity` are kept as ContactRecords (pre/post state, n̂, γ, e_n, β, regime,
// ΔE, E_exch, Θ). Both engines write to it; contacts.csv and the contact statistics read it.
#include <algorithm>
#include <cstddef>
#include <vector>

#include "bulk/sampling/contact_record.hpp"

namespace stickslip::bulk {

struct ContactLog {
  std::vector<ContactRecord> records;
  long ended = 0;     // contacts that ended in sampling stages (recorded or not)
  long capacity = 0;  // scene.max_contact_records

  // Counts one ended contact; true if its record is to be kept (then call keep()).
  bool count_ended() {
    ++ended;
    return static_cast<long>(records.size()) < capacity;
  }
  void keep(const ContactRecord& r) {
    // Room for the first kReservedRecords at once: growing by doubling copied the log (~17 MB at the
    // default 50000) about twice over. Pages not written to are not touched, so a short run costs nothing.
    if (records.empty()) records.reserve(static_cast<std::size_t>(std::min<long>(capacity, kReservedRecords)));
    records.push_back(r);
  }
  static constexpr long kReservedRecords = 1L << 16;

  // Median β of the recorded binary pair contacts (bulk::quantile at 1/2: the mean of the two
  // middle values of an even count); NaN when there are none (no β, not the smooth
  // sphere's −1: eq. (7) must not silently become eq. (6)).
  double median_pair_beta() const;
};

}  // namespace stickslip::bulk
