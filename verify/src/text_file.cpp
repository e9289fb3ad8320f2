#include "text_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <memory>

#include "dualpeg/errors.hpp"

namespace dualpeg::verify {

std::string read_text_file(const std::string& path, const char* what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(fmt::format("{}: cannot open the {}: it is a directory", path, what));
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw InputError(fmt::format("{}: cannot open the {}: {}", path, what, std::strerror(errno)));
  std::string text;
  char buf[65536];
  for (;;) {
    const std::size_t n = std::fread(buf, 1, sizeof buf, f.get());
    if (n == 0) break;
    if (text.size() + n > kMaxTextFile)
      throw InputError(fmt::format("{}: larger than 4 MiB; not a {}", path, what));
    text.append(buf, n);
  }
  if (std::ferror(f.get()))
    throw InputError(fmt::format("{}: cannot read the {}: {}", path, what, std::strerror(errno)));
  return text;
}

}  // namespace dualpeg::verify
