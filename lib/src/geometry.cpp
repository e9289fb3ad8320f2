#include "dualpeg/geometry.hpp"

#include <cmath>
#include <fmt/format.h>

#include "dualpeg/errors.hpp"

namespace dualpeg {
namespace {

void require_finite(double v, std::string_view field) {
  if (!std::isfinite(v))
    throw InputError(fmt::format("geometry: {} must be a finite number (got {})", field, v));
}

void require_positive(double v, std::string_view field, std::string_view what) {
  require_finite(v, field);
  if (!(v > 0))
    throw InputError(fmt::format("geometry: {} ({}) must be > 0 (got {})", field, what, v));
}

}  // namespace

void validate(const Geometry& g) {
  require_positive(g.mu, "mu", "friction coefficient");
  require_positive(g.l, "l", "insertion depth");
  require_positive(g.r1, "r1", "left peg radius");
  require_positive(g.r2, "r2", "right peg radius");
  require_positive(g.sh, "sh", "hole centre distance");
  require_finite(g.sp, "sp");
  if (!(g.sp >= g.r1 + g.r2))
    throw InputError(fmt::format(
        "geometry: sp (peg centre distance) must be >= r1 + r2 = {} or the pegs overlap (got {})",
        g.r1 + g.r2, g.sp));
  if (!std::isfinite(g.lambda()) || !std::isfinite(g.sp / g.r()) || g.lambda() == 0)
    throw InputError(fmt::format(
        "geometry: the scales are too far apart to compute with (lambda = l/(2 r mu) = {}, "
        "sp/r = {})",
        g.lambda(), g.sp / g.r()));
}

void check_mode_condition(const Geometry& g, Mode m) {
  const double tol = 1e-9 * std::max(std::abs(g.sp), std::abs(g.sh));
  const bool equal = std::abs(g.sp - g.sh) <= tol;
  bool holds = true;
  switch (mode_info(m).spacing) {
    case Spacing::Any: break;
    case Spacing::PegsCloser: holds = g.sp < g.sh && !equal; break;
    case Spacing::PegsWider: holds = g.sp > g.sh && !equal; break;
    case Spacing::Equal: holds = equal; break;
  }
  if (!holds)
    throw InputError(fmt::format(
        "mode {} needs {} (paper §{}); got sp = {} and sh = {} (pass --any-spacing to "
        "analyse it anyway)",
        mode_name(m), mode_condition(m), mode_section(m), g.sp, g.sh));
}

Geometry default_geometry(Mode m) {
  // README "Default geometry": ISO 2338 dowel pins, 30 mm pitch, 5 mm in.
  Geometry g{.mu = 0.2, .l = 5.0, .r1 = 5.0, .r2 = 5.0, .sp = 30.0, .sh = 30.0};
  const ModeInfo& info = mode_info(m);
  switch (info.spacing) {
    case Spacing::PegsCloser: g.sh = g.sp + 0.02; break;
    case Spacing::Any:  // one-point: the hole pitch of the outer modes it starts
    case Spacing::PegsWider: g.sh = g.sp - 0.02; break;
    case Spacing::Equal: break;
  }
  if (info.pegs == PegSizes::Unequal) g.r2 = 4.0;  // §2.6: pegs of unequal size
  return g;
}

}  // namespace dualpeg
