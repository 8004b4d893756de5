#pragma once
// The command line's floating-point options read as written: CLI11 converts 1e-400 to 0 and 1e400
// to inf without a word; every FLOAT option of a subcommand gets a check of its text that refuses
// those by name (common/number_text.hpp, the rule --set and scene files follow).
namespace CLI {
class App;
}

namespace stickslip::app {

// Adds the check to every floating-point option of `cmd` (lists too, element by element). A refused
// text throws ParameterError out of CLI::App::parse.
void refuse_unrepresentable_numbers(CLI::App& cmd);

}  // namespace stickslip::app
