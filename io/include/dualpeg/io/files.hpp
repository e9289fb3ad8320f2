// dualpeg io — reading an input file (a geometry, a study, a contact set, a
// partial result): whole, and capped, so that /dev/zero or a huge file is a
// clear refusal instead of running out of memory. The command line and the
// Python module read every input file through it.
#pragma once

#include <cstddef>
#include <string>

namespace dualpeg::io {

// The largest file read_file accepts (geometry TOML, derivation files): 4 MiB.
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{4} << 20;

// Reads a whole file of at most max_bytes; throws InputError naming the file
// when it is missing, a directory, unreadable or larger than the cap.
std::string read_file(const std::string& path, std::size_t max_bytes = kMaxInputFileBytes);

// The refusal of an input of more than max_bytes, named as `name` (already
// echoed): the same words for a file (read_file) and for a text handed over
// in memory (a shard's study text from Python).
std::string too_large(const std::string& name, std::size_t max_bytes);

}  // namespace dualpeg::io
