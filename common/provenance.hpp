#pragma once
// Where an output came from: the command line as typed and the code version. Every output file of
// every subcommand records it.
#include <fmt/format.h>
#include <algorithm>
#include <cstdio>
#include <string>

#include "stickslip/version.hpp"

namespace stickslip {

struct Provenance {
  std::string
      command_line;  // argv joined, arguments with blanks or quotes single-quoted, with control characters $'...'
  std::string version = kVersion;
};

namespace detail {
inline bool is_control(char c) { return (c >= 0 && c < 0x20) || c == 0x7f; }

// bash's ANSI-C quoting $'...': a control character as an escape (\n, \t, \xHH).
inline std::string ansi_c_quoted(const std::string& a) {
  std::string q = "$'";
  for (char c : a) {
    if (c == '\\' || c == '\'') {
      q += '\\';
      q += c;
    } else if (c == '\n') {
      q += "\\n";
    } else if (c == '\t') {
      q += "\\t";
    } else if (is_control(c)) {
      q += fmt::format("\\x{:02x}", static_cast<unsigned>(static_cast<unsigned char>(c)));
    } else {
      q += c;
    }
  }
  return q + '\'';
}
}  // namespace detail

inline Provenance provenance_of(int argc, const char* const* argv) {
  Provenance p;
  for (int i = 0; i < argc; ++i) {
    if (i) p.command_line += ' ';
    const std::string a = argv[i];
    if (std::any_of(a.begin(), a.end(), detail::is_control)) {
      // A newline (in --out, say) would split the one-line `# command:` header of every output.
      p.command_line += detail::ansi_c_quoted(a);
    } else if (a.empty() || a.find_first_of(" \t\n\"'$\\;&|<>*?()`") != std::string::npos) {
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
