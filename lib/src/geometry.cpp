#include "dualpeg/geometry.hpp"

#include <cmath>
#include <fmt/format.h>

#include "dualpeg/errors.hpp"
#include "dualpeg/parse.hpp"
#include "scales.hpp"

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
  // Scales double precision resolves (docs/robustness.md "Scales"). The equilibrium rows
  // mix lengths with friction moment arms, so the lines' coefficients are
  // sums of terms of size μ·Sp/r, l/r and λ = l/(2rμ); the two-point band is
  // 2λ high. Measured on eq. (7) (tests/cli/test_scales.cpp): verdicts are
  // right up to λ ≈ 5e-15·Sp/r and down to 1/λ, μ·Sp/r, l/r ≈ 1e-14, then flip
  // or the moment row degenerates. The bounds keep a factor >= 100 from there.
  const auto within = [](double v, double lo, double hi) { return v >= lo && v <= hi; };
  const auto refuse = [](std::string_view what, double v, std::string_view bound) {
    refuse_scale("geometry", "the diagram", what, v, bound);
  };
  constexpr double kLo = kScaleLo, kHi = kScaleHi;
  if (!within(g.mu, kLo, kHi)) refuse("mu", g.mu, "allowed 1e-12 to 1e12");
  if (!within(g.r1 / g.r2, kLo, kHi)) refuse("r1/r2", g.r1 / g.r2, "allowed 1e-12 to 1e12");
  if (!within(g.l / g.r(), kLo, kHi)) refuse("l/r", g.l / g.r(), "allowed 1e-12 to 1e12");
  if (!(g.sp / g.r() <= kHi)) refuse("sp/r", g.sp / g.r(), "allowed up to 1e12");
  if (!within(g.sh / g.r(), kLo, kHi)) refuse("sh/r", g.sh / g.r(), "allowed 1e-12 to 1e12");
  if (!(g.mu * g.sp / g.r() <= kHi)) refuse("mu*sp/r", g.mu * g.sp / g.r(), "allowed up to 1e12");
  if (!(g.lambda() <= kHi)) refuse("lambda = l/(2 r mu)", g.lambda(), "allowed up to 1e12");
  if (!(g.lambda() >= kLo * g.sp / g.r()))
    refuse("lambda = l/(2 r mu)", g.lambda(),
           fmt::format("the band 2 lambda must be at least 1e-12 * sp/r = {:.3g}", kLo * g.sp / g.r()));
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
        "mode {} needs {} (paper §{}; sp and sh within a relative 1e-9 count as equal); got "
        "sp = {} and sh = {} (pass --any-spacing to analyse it anyway)",
        mode_name(m), mode_condition(m), mode_section(m), g.sp, g.sh));
}

Geometry default_geometry(Mode m) {
  // docs/getting-started.md "Default geometry": ISO 2338 dowel pins, 30 mm pitch, 5 mm in.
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
