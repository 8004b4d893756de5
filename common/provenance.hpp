#pragma once
// Where an output came from: the command line as typed and the code version. Every output file of
// every subcommand records it.
#include <string>

#include "stickslip/version.hpp"

namespace stickslip {

struct Provenance {
  std::string command_line;  // argv joined, arguments with blanks or quotes single-quoted
  std::string version = kVersion;
};

inline Provenance provenance_of(int argc, const char* const* argv) {
  Provenance p;
  for (int i = 0; i < argc; ++i) {
    if (i) p.command_line += ' ';
    const std::string a = argv[i];
    if (a.empty() || a.find_first_of(" \t\n\"'$\\;&|<>*?()`") != std::string::npos) {
      // POSIX single quotes; an embedded ' becomes '\'' so the line can be pasted back into a shell.
      p.command_line += '\'';
      for (char c : a) p.command_line += c == '\'' ? std::string("'\\''") : std::string(1, c);
      p.command_line += '\'';
    } else {
      p.command_line += a;
    }
  }
  return p;
}

}  // namespace stickslip
