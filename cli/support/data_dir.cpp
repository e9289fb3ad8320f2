#include "support/data_dir.hpp"

#include <cstdlib>
#include <system_error>

namespace dualpeg::cli {

std::filesystem::path data_dir() {
  if (const char* env = std::getenv("DUALPEG_DATA_DIR"); env != nullptr && *env != '\0')
    return env;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path bin = ec ? std::filesystem::current_path() : exe.parent_path();
  return (bin / DUALPEG_DATA_FROM_BIN).lexically_normal();
}

}  // namespace dualpeg::cli
