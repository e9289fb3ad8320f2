// The options `insert` and `design` share (insertion_options.hpp).
#include "insertion_options.hpp"

#include <fmt/format.h>
#include <numbers>
#include <sstream>

#include "dualpeg/errors.hpp"

namespace dualpeg::cli {

std::vector<double> parse_named_list(const std::string& text, const std::string& flag,
                                     const std::vector<std::string>& names, std::size_t required) {
  std::vector<std::string> parts;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) parts.push_back(item);
  if (parts.size() < required || parts.size() > names.size())
    throw InputError(fmt::format("{} expects {} (got '{}')", flag, fmt::join(names, ","), text));
  std::vector<double> out;
  for (std::size_t i = 0; i < parts.size(); ++i)
    out.push_back(parse_number(parts[i], fmt::format("{} {}", flag, names[i])));
  return out;
}

void add_chamfered_parts_options(CLI::App& cmd, GeometryOptions& geometry, std::string& chamfer) {
  add_geometry_options(cmd, geometry);
  cmd.add_option("--chamfer", chamfer,
                 "chamfer width at each hole mouth and angle from the axis in degrees (default 45)")
      ->type_name("W[,ANGLE]");
}

ChamferedParts resolve_chamfered_parts(const GeometryOptions& o, const std::string& chamfer,
                                       const std::string& command) {
  // The depth is the run's: --l is not asked for (the geometry needs a value).
  GeometryOptions geometry = o;
  if (!geometry.l && (geometry.mu || geometry.d || geometry.r1 || geometry.sp || geometry.sh))
    geometry.l = 1.0;
  const PartsSpec parts = resolve_parts(geometry, Mode::TwoPointInner);
  if (!parts.holes)
    throw InputError(fmt::format(
        "{} needs the holes: give --D (or --R1 and --R2) or D, R1, R2 in --geometry", command));
  ChamferedParts out{parts.g, *parts.holes, {}};
  const auto ch = parse_named_list(chamfer, "--chamfer", {"W", "ANGLE"}, 1);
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
