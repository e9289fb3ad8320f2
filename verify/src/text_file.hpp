// One reader for the checker's input files (derivation steps, manifests,
// contact sets): the whole file, or InputError naming it. Reads at most
// kMaxTextFile bytes, so a device or a huge file (/dev/zero) is refused after
// 4 MiB instead of filling memory (issue 9, item 5).
#pragma once

#include <string>

namespace dualpeg::verify {

inline constexpr std::size_t kMaxTextFile = std::size_t{4} << 20;

// `what` names the kind of file in the messages ("derivation file", ...).
std::string read_text_file(const std::string& path, const char* what);

}  // namespace dualpeg::verify
