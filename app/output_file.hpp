#pragma once
// Output files are written whole or not at all: the one atomic writer of the code base
// (common/atomic_file.hpp: unique temporary, fsync, rename, fsync of the directory).
#include <filesystem>
#include <functional>
#include <ostream>

#include "common/atomic_file.hpp"

namespace stickslip::app {

inline void write_atomically(const std::filesystem::path& target, const std::function<void(std::ostream&)>& fill) {
  files::write_file_atomic(target, fill);
}

}  // namespace stickslip::app
