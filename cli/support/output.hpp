// dualpeg CLI — writing results without partial files.
//
// write_output(path, text): "-" writes to stdout; any other path is written to
// a temporary file in the same directory and renamed over the target, so a
// reader never sees half a file. Compute everything first, then write.
#pragma once

#include <string>

namespace dualpeg::cli {

void write_output(const std::string& path, const std::string& text);
// Reads a whole file; throws InputError naming the file when it cannot.
std::string read_file(const std::string& path);

}  // namespace dualpeg::cli
