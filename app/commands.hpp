#pragma once
// The stickslip subcommands, each a plain function of its options (CLI parsing lives in main.cpp).
#include <string>

#include "collision/impact.hpp"

namespace stickslip::app {

// The command line as typed, recorded in every output.
struct Invocation {
  std::string command_line;
};

// `stickslip impact`: one impact, JSON on stdout.
int run_impact(const Invocation& inv, const collision::ImpactSetup& setup, const collision::IntegratorSettings& settings);

// `stickslip` with no subcommand: the built-in default job, a small e_n, β table for the paper's κ.
int run_default(const Invocation& inv);

}  // namespace stickslip::app
