// The options `insert` and `design` share (insertion_options.hpp).
#include "insertion_options.hpp"

#include <fmt/format.h>
#include <numbers>

#include "dualpeg/errors.hpp"

namespace dualpeg::cli {

void add_chamfered_parts_options(CLI::App& cmd, GeometryOptions& geometry, std::string& chamfer) {
  add_geometry_options(cmd, geometry);
  cmd.add_option("--chamfer", chamfer,
                 "chamfer width at each hole mouth and angle from the axis in degrees (default 45)")
      ->type_name("W[,ANGLE]");
}

ChamferedParts resolve_chamfered_parts(const GeometryOptions& o, const std::string& chamfer,
                                       const std::string& command, double depth_max) {
  // The depth is the run's (its steps): the end depth stands in for l.
  if (!(depth_max > 0)) throw InputError(fmt::format("--depth-max must be > 0 (got {})", depth_max));
  const PartsSpec parts = resolve_parts(o, Mode::TwoPointInner, depth_max);
  if (!parts.holes)
    throw InputError(fmt::format(
        "{} needs the holes: give --D (or --R1 and --R2) or D, R1, R2 in --geometry", command));
  ChamferedParts out{parts.g, *parts.holes, {}};
  const auto ch = parse_numbers(chamfer, "--chamfer", {"W", "ANGLE"}, 1);
  out.chamfer.width = ch[0];
  if (ch.size() > 1) {
    if (!(ch[1] > 0 && ch[1] < 90))
      throw InputError(fmt::format("--chamfer ANGLE must be between 0 and 90 degrees (got {})", ch[1]));
    out.chamfer.angle = ch[1] * std::numbers::pi / 180;
  }
  validate(out.g, out.holes, out.chamfer);
  return out;
}

}  // namespace dualpeg::cli
