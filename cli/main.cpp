// dualpeg — the command. Subcommands register themselves (support/command.hpp).
// Exit status: 0 done, 2 bad input or an output that cannot be written
// (message on stderr), 3 internal or solver failure, or an answer outside the
// model (errors.hpp: ModelLimitError).
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <iostream>
#include <string_view>

#include "dualpeg/errors.hpp"
#include "dualpeg/parse.hpp"
#include "support/command.hpp"
#include "support/output.hpp"
#include "support/spelling.hpp"

namespace {

// Every option that takes a value refuses an empty one (`--json ''` would
// otherwise read as "not given" and be silently ignored).
void refuse_empty_values(CLI::App& app) {
  for (CLI::Option* opt : app.get_options()) {
    if (opt->get_type_size() == 0) continue;  // a flag
    opt->check(CLI::Validator(
        [](std::string& value) {
          return value.empty() ? std::string("the value is empty (give a file, a number or a word)")
                               : std::string();
        },
        "", "non-empty"));
  }
  for (CLI::App* sub : app.get_subcommands({})) refuse_empty_values(*sub);
}

// The first argument names a subcommand unless it is an option.
std::string unknown_subcommand(CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return "";
  std::string names;
  for (const CLI::App* sub : app.get_subcommands({})) {
    if (sub->get_name() == argv[1]) return "";
    names += (names.empty() ? "" : ", ") + sub->get_name();
  }
  return fmt::format("unknown subcommand '{}': expected one of {} (see --help)",
                     dualpeg::echo(argv[1]), names);
}

// A message on one line: a library's own detail after a line break (GiNaC's
// parser appends the C++ function it failed in) is dropped, and a control
// character that a file's text or a path brought into it is shown escaped.
std::string first_line(std::string_view what) {
  const std::string_view line = what.substr(0, what.find('\n'));
  return dualpeg::echo(line, line.size());
}

int run(int argc, char** argv) {
  CLI::App app{
      "dualpeg: jamming analysis of dual peg-in-hole insertion (paper 'Jamming Diagram of Dual "
      "Pegs')"};
  app.set_version_flag("--version", std::string("dualpeg ") + DUALPEG_VERSION);
  app.require_subcommand(1);
  for (auto add : dualpeg::cli::command_registry()) add(app);
  // --help ends with the manual page built from it (docs/man/, installed by cmake --install).
  app.footer("Manual: man dualpeg");
  for (CLI::App* sub : app.get_subcommands({})) {
    const std::string manual = "Manual: man dualpeg-" + sub->get_name();
    sub->footer(manual);
    for (CLI::App* nested : sub->get_subcommands({})) nested->footer(manual);  // tolerance merge
  }
  refuse_empty_values(app);
  if (const auto why = unknown_subcommand(app, argc, argv); !why.empty()) {
    std::cerr << "dualpeg: " << why << "\n";
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --version
  } catch (const CLI::ParseError& e) {
    // One line, like every other input error; user text in it is cut.
    std::cerr << "dualpeg: " << dualpeg::echo(e.what(), 300) << " (see --help)\n";
    return 2;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  dualpeg::cli::install_signal_guard();
  int status = 0;
  try {
    status = run(argc, argv);
    dualpeg::cli::finish_standard_output();
  } catch (const dualpeg::InputError& e) {
    std::cerr << "dualpeg: " << first_line(spelled(e, dualpeg::cli::kFlagSpelling)) << "\n";
    status = 2;
  } catch (const dualpeg::ModelLimitError& e) {
    std::cerr << "dualpeg: " << first_line(e.what()) << "\n";
    status = 3;
  } catch (const dualpeg::SolverError& e) {
    std::cerr << "dualpeg: solver failure: " << first_line(e.what()) << "\n";
    status = 3;
  } catch (const std::exception& e) {
    std::cerr << "dualpeg: internal error: " << first_line(e.what()) << "\n";
    status = 3;
  }
  if (status != 2) {
    // What the command printed must have reached standard output.
    try {
      dualpeg::cli::finish_standard_output();
    } catch (const dualpeg::InputError& e) {
      std::cerr << "dualpeg: " << e.what() << "\n";
      status = 2;
    }
  }
  return status;
}
