// stickslip: LSD contact mechanics of granular spheres. Dispatches to the subcommands, each of which
// registers its own options (app/*_command.cpp, app/bed_options.cpp).
#include <CLI/CLI.hpp>
#include <iostream>

#include "app/commands.hpp"
#include "app/number_options.hpp"
#include "common/parameter_error.hpp"
#include "stickslip/version.hpp"

int main(int argc, char** argv) {
  using namespace stickslip;
  CLI::App cli{
      "stickslip — linear spring–dashpot contact mechanics of granular spheres.\n"
      "Without a subcommand: the default job (a small e_n, beta table for the paper's kappa)."};
  cli.set_version_flag("--version", std::string(kVersion));
  cli.require_subcommand(0, 1);  // `stickslip impact table …` is an error, not an impact
  const std::vector<app::Subcommand> commands{app::add_impact(cli),   app::add_table(cli),   app::add_precision(cli),
                                              app::add_bed(cli),      app::add_analyze(cli), app::add_sweep(cli),
                                              app::add_calibrate(cli)};
  for (const auto& c : commands) app::refuse_unrepresentable_numbers(*c.cli);
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = cli.exit(e);        // prints help, the version or the error
    return rc == 0 ? 0 : 2;            // every usage error exits 2, like a refused parameter
  } catch (const ParameterError& e) {  // a number that underflows or overflows (app/number_options.hpp)
    std::cerr << "stickslip: error: " << e.what() << '\n';
    return 2;
  }
  const Provenance inv = provenance_of(argc, argv);
  try {
    for (const auto& c : commands)
      if (c.cli->parsed()) return c.run(inv);
    return app::run_default(inv);
  } catch (const ParameterError& e) {
    std::cerr << "stickslip: error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "stickslip: error: " << e.what() << '\n';
    return 1;
  }
}
