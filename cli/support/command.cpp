#include "support/command.hpp"

namespace dualpeg::cli {

std::vector<AddCommand>& command_registry() {
  static std::vector<AddCommand> registry;
  return registry;
}

}  // namespace dualpeg::cli
