// Running a matplotlib plot script: the first python3 that can import matplotlib (the one on PATH,
// then Debian's /usr/bin/python3, which python3-matplotlib installs into).
#pragma once
#include <cstdlib>
#include <iostream>
#include <string>

namespace stickslip {

// Runs `python3 SCRIPT ARGS` (ARGS already quoted); false, with a warning naming `who`, if no
// python3 with matplotlib is found or the script fails.
inline bool run_plot_script(const std::string& script, const std::string& args, const char* who) {
  for (const char* python : {"python3", "/usr/bin/python3"}) {
    const std::string probe = std::string(python) + " -c 'import matplotlib' >/dev/null 2>&1";
    if (std::system(probe.c_str()) != 0) continue;
    const std::string cmd = std::string(python) + " '" + script + "' " + args;
    if (std::system(cmd.c_str()) == 0) return true;
    std::cerr << who << ": warning: the plot script failed (" << cmd << "); no PNG plot\n";
    return false;
  }
  std::cerr << who << ": warning: python3 with matplotlib not found; no PNG plot (install python3-matplotlib)\n";
  return false;
}

}  // namespace stickslip
