// dualpeg CLI — a progress bar on stderr for long loops, only when stderr is a
// terminal (a pipe or a log file gets nothing).
//
//   const auto progress = progress_bar();        // empty when not a terminal
//   if (progress) progress(done, total);          // now and then; a newline at the end
#pragma once

#include <cstdint>
#include <fmt/format.h>
#include <functional>
#include <iostream>
#include <string>
#include <unistd.h>

namespace dualpeg::cli {

inline std::function<void(std::uint64_t done, std::uint64_t total)> progress_bar() {
  if (!::isatty(STDERR_FILENO)) return {};
  return [](std::uint64_t done, std::uint64_t total) {
    const int width = 40;
    const double f = total ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
    const int filled = static_cast<int>(f * width);
    std::cerr << fmt::format("\r[{}{}] {:5.1f}% {}/{}", std::string(static_cast<std::size_t>(filled), '#'),
                             std::string(static_cast<std::size_t>(width - filled), '.'), 100 * f, done,
                             total)
              << (done >= total ? "\n" : "") << std::flush;
  };
}

}  // namespace dualpeg::cli
