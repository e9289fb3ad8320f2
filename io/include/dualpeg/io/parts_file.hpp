// dualpeg io — the parts file (issue 23): any number of pegs in a row and
// their holes, left to right, with the friction between them. TOML:
//   mu = 0.2
//   [[peg]]            # x of the axis in the pegs' frame P (tips' plane z = 0), radius
//   x = -12.0
//   r = 3.0
//   [[hole]]           # one a peg, same order: x of the axis in the hole frame H, radius
//   x = -12.0
//   R = 3.02
//   chamfer = 0.2      # optional: the mouth's chamfer width (0: sharp)
//   chamfer_angle = 45 # optional, degrees from the hole axis (45)
// name, description and source are free strings. Frames and pose are row.hpp's.
//
// Refusals name the entry as row.hpp's validate does, 1-based, "peg2.r",
// "hole3.chamfer_angle" ("peg" and "hole" for the counts), after "FILE:LINE: "
// (the line of the key, or of the entry's [[peg]] when the key is missing):
// unknown keys (at the top and in an entry), non-numbers, missing x, r, R or
// mu, an entry that is not a table, and every rule of validate(Row) and
// validate(Friction). The InputError's field is that name, so a front end can
// spell it its own way.
#pragma once

#include <string>
#include <string_view>

#include "dualpeg/row.hpp"

namespace dualpeg::io {

struct PartsFile {
  Row row;
  Friction friction;
};

// Reads a parts file (capped, files.hpp); throws InputError as above.
PartsFile read_parts_file(const std::string& path);
// Parses parts TOML text; source_name stands for the file in messages.
PartsFile parse_parts_toml(std::string_view text, const std::string& source_name);

}  // namespace dualpeg::io
