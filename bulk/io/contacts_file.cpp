// contacts.csv of a run (run_files.hpp): one row per recorded contact (write_contact_row).
#include <cstdio>
#include <cstdlib>

#include "bulk/io/run_files.hpp"

namespace stickslip::bulk {

std::string contacts_csv(const std::string& header, const ContactLog& log) {
  char* buf = nullptr;
  std::size_t len = 0;
  std::FILE* f = open_memstream(&buf, &len);
  std::fprintf(f, "%s", header.c_str());
  std::fprintf(f, "# contacts ended in sampling stages: %ld, recorded here: %zu (max_contact_records)\n", log.ended,
               log.records.size());
  std::fprintf(f, "# pre = velocities and spins at the contact's first step, post = after its last step; wall "
                  "contacts relative to the wall; j = -1 bottom wall, -2 top wall\n");
  std::fprintf(f, "# n = contact normal at the first step (i to j, particle to wall); beta, e_n, Delta E, E_exch, "
                  "Theta as collision::measure_outcome (eqs. 1-3) in the frame (n, slip direction); energies in m U_0^2\n");
  std::fprintf(f, "%s\n", contact_csv_header());
  for (const auto& r : log.records) write_contact_row(f, r);
  std::fclose(f);
  std::string text(buf, len);
  std::free(buf);
  return text;
}

}  // namespace stickslip::bulk
