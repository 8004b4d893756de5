#include <unistd.h>

#include <cstdio>
#include <iostream>

#include "app/commands.hpp"
#include "app/output_file.hpp"
#include "stickslip/version.hpp"

namespace stickslip::app {

int run_table(const Provenance& inv, const collision::TableGrid& grid, const std::string& out_path,
              const std::string& boundaries_path) {
  collision::validate(grid);
  if (out_path.empty()) throw contact::ParameterError("out", "(missing)", "a CSV file path");
  // Progress on stderr: a live counter on a terminal, a line per 10% otherwise.
  const bool tty = isatty(fileno(stderr));
  long last_decile = -1;
  const auto progress = [&](long done, long total) {
    const long decile = 10 * done / total;
    if (tty) {
      std::fprintf(stderr, "\rstickslip table: %ld/%ld series", done, total);
      if (done == total) std::fprintf(stderr, "\n");
    } else if (decile != last_decile) {
      std::fprintf(stderr, "stickslip table: %ld/%ld series\n", done, total);
    }
    last_decile = decile;
  };
  const auto table = collision::compute_table(grid, progress);
  write_atomically(out_path, [&](std::ostream& o) { collision::write_table_csv(o, table, inv); });
  if (!boundaries_path.empty())
    write_atomically(boundaries_path, [&](std::ostream& o) { collision::write_series_csv(o, table, inv); });
  std::fprintf(stderr, "stickslip table: %zu rows, %ld impacts in %.2f s -> %s\n", table.rows.size(), table.impacts,
               table.wall_seconds, out_path.c_str());
  return 0;
}

}  // namespace stickslip::app
