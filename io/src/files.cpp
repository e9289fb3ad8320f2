#include "dualpeg/io/files.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include "dualpeg/errors.hpp"
#include "dualpeg/parse.hpp"

namespace dualpeg::io {

std::string too_large(const std::string& name, std::size_t max_bytes) {
  return fmt::format("cannot read {}: larger than {} bytes (the limit for this file)", name, max_bytes);
}

std::string read_file(const std::string& path, std::size_t max_bytes) {
  if (path.empty()) throw InputError("cannot read '': the path is empty");
  const std::string name = echo(path, 200);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(fmt::format("cannot read {}: {}", name, std::strerror(errno)));
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
    ::close(fd);
    throw InputError(fmt::format("cannot read {}: it is a directory", name));
  }
  std::string text;
  char buf[65536];
  while (true) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      throw InputError(fmt::format("cannot read {}: {}", name, std::strerror(e)));
    }
    if (n == 0) break;
    if (text.size() + static_cast<std::size_t>(n) > max_bytes) {
      ::close(fd);
      throw InputError(too_large(name, max_bytes));
    }
    text.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return text;
}

}  // namespace dualpeg::io
