// dualpeg io — the geometry file format (TOML, flat, lengths in one unit):
//   mu = 0.2
//   l  = 5.0
//   d  = 10.0        # or r1 = 5.0 and r2 = 4.0
//   sp = 30.0
//   sh = 30.02
//   D  = 10.05       # optional holes: D (both) or R1 = 5.03 and R2 = 5.02
// name, description and source are free strings. Unknown keys, non-numbers
// and a d given together with r1/r2 are errors that name the file and line.
// The command line's --geometry FILE (cli/support/options.hpp) reads it.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "dualpeg/geometry.hpp"
#include "dualpeg/parts.hpp"

namespace dualpeg::io {

// Reads a geometry file; throws InputError "FILE:LINE: ..." on bad content.
// With depth given (a command that takes the depth from its own option) the
// file's l is not needed and depth stands in for it.
Geometry read_geometry_file(const std::string& path, std::optional<Holes>* holes = nullptr,
                            std::optional<double> depth = std::nullopt);
// Parses geometry TOML text (used by read_geometry_file and the fuzzer). The
// hole keys D (both holes' diameter) or R1 and R2 are read into *holes; when
// holes is null they are refused (the command does not use holes).
Geometry parse_geometry_toml(std::string_view text, const std::string& source_name,
                             std::optional<Holes>* holes = nullptr,
                             std::optional<double> depth = std::nullopt);

}  // namespace dualpeg::io
