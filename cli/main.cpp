// dualpeg — the command. Subcommands register themselves (support/command.hpp).
// Exit status: 0 done, 2 bad input (message on stderr), 3 internal or solver
// failure.
#include <CLI/CLI.hpp>
#include <iostream>

#include "dualpeg/errors.hpp"
#include "support/command.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "dualpeg: jamming analysis of dual peg-in-hole insertion (paper 'Jamming Diagram of Dual "
      "Pegs')"};
  app.require_subcommand(1);
  for (auto add : dualpeg::cli::command_registry()) add(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line, like every other input error.
    std::cerr << "dualpeg: " << e.what() << " (see --help)\n";
    return 2;
  } catch (const dualpeg::InputError& e) {
    std::cerr << "dualpeg: " << e.what() << "\n";
    return 2;
  } catch (const dualpeg::SolverError& e) {
    std::cerr << "dualpeg: solver failure: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "dualpeg: internal error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
