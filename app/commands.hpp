#pragma once
// The stickslip subcommands, each a plain function of its options (CLI parsing lives in main.cpp).
#include <string>

#include "collision/impact.hpp"
#include "collision/table.hpp"

namespace stickslip::app {

// The command line as typed, recorded in every output.
struct Invocation {
  std::string command_line;
};

// `stickslip impact`: one impact, JSON on stdout.
int run_impact(const Invocation& inv, const collision::ImpactSetup& setup, const collision::IntegratorSettings& settings);

// `stickslip table`: a sweep written as CSV (and the regime boundaries as a second CSV).
int run_table(const Invocation& inv, const collision::TableGrid& grid, const std::string& out_path,
              const std::string& boundaries_path);

// `stickslip precision`: error against run time on hard cases; DIR/precision.csv and .png.
int run_precision(const Invocation& inv, const std::string& out_dir, bool plot);

// `stickslip` with no subcommand: the built-in default job, a small e_n, β table for the paper's κ.
int run_default(const Invocation& inv);

}  // namespace stickslip::app
