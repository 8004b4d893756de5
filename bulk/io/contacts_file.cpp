// contacts.csv of a run (run_files.hpp): one row per recorded contact (append_contact_row).
#include <fmt/format.h>

#include <string>

#include "bulk/io/run_files.hpp"

namespace stickslip::bulk {

namespace {
constexpr std::size_t kContactRowBytes = 512;  // a reserve per row, not a limit
}  // namespace

std::string contacts_csv(const std::string& header, const ContactLog& log) {
  std::string text = header;
  // Built in one string reserved for the rows (~480 bytes each on the default scene): growing it, or
  // an open_memstream, copied the ~24 MB of an event run's rows several times over.
  text.reserve(header.size() + 1024 + log.records.size() * kContactRowBytes);
  text += fmt::format("# contacts ended in sampling stages: {}, recorded here: {} (max_contact_records)\n", log.ended,
                      log.records.size());
  text +=
      "# pre = velocities and spins at the contact's first step, post = after its last step; wall "
      "contacts relative to the wall; j = -1 bottom wall, -2 top wall\n";
  text +=
      "# n = contact normal at the first step (i to j, particle to wall); beta, e_n, Delta E, E_exch, "
      "Theta as collision::measure_outcome (eqs. 1-3) in the frame (n, slip direction); energies in m U_0^2\n";
  text += contact_csv_header();
  text += '\n';
  for (const auto& r : log.records) append_contact_row(text, r);
  return text;
}

}  // namespace stickslip::bulk
