#pragma once
// Output files are written whole or not at all: to a temporary beside the target, then renamed.
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>

namespace stickslip::app {

inline void write_atomically(const std::filesystem::path& target, const std::function<void(std::ostream&)>& fill) {
  const std::filesystem::path tmp = target.string() + ".partial";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    fill(out);
    out.flush();
    if (!out) {
      out.close();
      std::filesystem::remove(tmp);
      throw std::runtime_error("write failed: " + tmp.string());
    }
  }
  std::filesystem::rename(tmp, target);
}

}  // namespace stickslip::app
