// dualpeg CLI — what `insert` and `design` read alike: the parts with holes
// and a chamfer, and comma lists of named numbers ("KX,KTHETA,LC").
#pragma once

#include <string>
#include <vector>

#include "dualpeg/chamfer.hpp"
#include "support/options.hpp"

namespace dualpeg::cli {

// "A,B,C" into numbers by the one number grammar, each named for the message
// ("--compliance KTHETA must be a number"); between `required` and
// names.size() items.
std::vector<double> parse_named_list(const std::string& text, const std::string& flag,
                                     const std::vector<std::string>& names, std::size_t required);

// Pegs, holes (required: --D | --R1 --R2 or the file's) and the chamfer
// "W[,ANGLE]" (ANGLE in degrees, 0 < ANGLE < 90), validated together.
struct ChamferedParts {
  Geometry g;
  Holes holes;
  Chamfer chamfer;
};
// The geometry options and --chamfer W[,ANGLE] on a subcommand.
void add_chamfered_parts_options(CLI::App& cmd, GeometryOptions& geometry, std::string& chamfer);
ChamferedParts resolve_chamfered_parts(const GeometryOptions& o, const std::string& chamfer,
                                       const std::string& command);

}  // namespace dualpeg::cli
