// Floating-point options refused when their text underflows or overflows a double (number_options.hpp).
#include "app/number_options.hpp"

#include <CLI/CLI.hpp>

#include "common/number_text.hpp"

namespace stickslip::app {

void refuse_unrepresentable_numbers(CLI::App& cmd) {
  for (CLI::Option* option : cmd.get_options()) {
    if (option->get_type_name() != "FLOAT") continue;
    const std::string name = option->get_name();
    option->check(CLI::Validator(
        [name](std::string& text) {
          // Not a number at all: CLI11's own conversion refuses it.
          if (const auto v = whole_number(text)) require_representable(name, text, *v);
          return std::string();
        },
        "", "representable"));
  }
}

}  // namespace stickslip::app
