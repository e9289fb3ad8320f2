// dualpeg CLI — subcommand registration and the exit-status contract.
//
// Each cli/cmd_*.cpp defines one subcommand and registers it at static-init
// time:
//   static void add_diagram(CLI::App& app);
//   DUALPEG_COMMAND(add_diagram);
// The add function creates the subcommand (app.add_subcommand), its options and
// its callback. Callbacks throw InputError (exit 2) or SolverError (exit 3);
// main() prints "dualpeg: <message>" on stderr. Nothing is written to an output
// until the whole result is computed (see output.hpp).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <vector>

namespace dualpeg::cli {

using AddCommand = void (*)(CLI::App&);
std::vector<AddCommand>& command_registry();

struct CommandRegistration {
  explicit CommandRegistration(AddCommand add) { command_registry().push_back(add); }
};

}  // namespace dualpeg::cli

#define DUALPEG_COMMAND(fn) \
  static const ::dualpeg::cli::CommandRegistration dualpeg_registration_##fn{fn}
