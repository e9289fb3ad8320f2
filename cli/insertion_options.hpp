// dualpeg CLI — what `insert` and `design` read alike: the parts with holes
// and a chamfer (comma lists of named numbers: options.hpp, parse_numbers).
#pragma once

#include <string>
#include <vector>

#include "dualpeg/chamfer.hpp"
#include "support/options.hpp"

namespace dualpeg::cli {

// Pegs, holes (required: --D | --R1 --R2 or the file's) and the chamfer
// "W[,ANGLE]" (ANGLE in degrees, 0 < ANGLE < 90), validated together.
struct ChamferedParts {
  Geometry g;
  Holes holes;
  Chamfer chamfer;
};
// The geometry options and --chamfer W[,ANGLE] on a subcommand.
void add_chamfered_parts_options(CLI::App& cmd, GeometryOptions& geometry, std::string& chamfer);
// depth_max (> 0), the run's end depth, stands in for the geometry's l.
ChamferedParts resolve_chamfered_parts(const GeometryOptions& o, const std::string& chamfer,
                                       const std::string& command, double depth_max);

}  // namespace dualpeg::cli
