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

// Scales double precision resolves (docs/robustness.md "Scales"). The equilibrium rows
// mix lengths with friction moment arms, so the lines' coefficients are
// sums of terms of size μ·Sp/r, l/r and λ = l/(2rμ); the two-point band is
// 2λ high. Measured on eq. (7) (tests/cli/test_scales.cpp): verdicts are
// right up to λ ≈ 5e-15·Sp/r and down to 1/λ, μ·Sp/r, l/r ≈ 1e-14, then flip
// or the moment row degenerates. The bounds keep a factor >= 100 from there.
bool within(double v, double lo, double hi) { return v >= lo && v <= hi; }
void refuse(std::string_view what, double v, std::string_view bound) {
  refuse_scale("geometry", "the diagram", what, v, bound);
}
constexpr std::string_view kBoth = "allowed 1e-12 to 1e12", kUpTo = "allowed up to 1e12";

}  // namespace

void validate(const Parts& p) {
  require_positive(p.r1, "r1", "left peg radius");
  require_positive(p.r2, "r2", "right peg radius");
  require_positive(p.sh, "sh", "hole centre distance");
  require_finite(p.sp, "sp");
  if (!(p.sp >= p.r1 + p.r2))
    throw InputError(fmt::format(
        "geometry: sp (peg centre distance) must be >= r1 + r2 = {} or the pegs overlap (got {})",
        p.r1 + p.r2, p.sp));
  if (!within(p.r1 / p.r2, kScaleLo, kScaleHi)) refuse("r1/r2", p.r1 / p.r2, kBoth);
  if (!(p.sp / p.r() <= kScaleHi)) refuse("sp/r", p.sp / p.r(), kUpTo);
  if (!within(p.sh / p.r(), kScaleLo, kScaleHi)) refuse("sh/r", p.sh / p.r(), kBoth);
}

void validate(Friction f) {
  require_positive(f.mu, "mu", "friction coefficient");
  if (!within(f.mu, kScaleLo, kScaleHi)) refuse("mu", f.mu, kBoth);
}

void validate(const Geometry& g) {
  const double mu = g.friction.mu;
  validate(g.friction);
  require_positive(g.l, "l", "insertion depth");
  validate(static_cast<const Parts&>(g));
  if (!within(g.l / g.r(), kScaleLo, kScaleHi)) refuse("l/r", g.l / g.r(), kBoth);
  if (!(mu * g.sp / g.r() <= kScaleHi)) refuse("mu*sp/r", mu * g.sp / g.r(), kUpTo);
  if (!(g.lambda() <= kScaleHi)) refuse("lambda = l/(2 r mu)", g.lambda(), kUpTo);
  if (!(g.lambda() >= kScaleLo * g.sp / g.r()))
    refuse("lambda = l/(2 r mu)", g.lambda(),
           fmt::format("the band 2 lambda must be at least 1e-12 * sp/r = {:.3g}", kScaleLo * g.sp / g.r()));
}

void check_mode_condition(const Parts& g, Mode m) {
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
    throw InputError(fmt::format("mode {} needs {} (paper §{}; sp and sh within a relative 1e-9 count as equal); "
                                 "got sp = {} and sh = {} (pass ",
                                 mode_name(m), mode_condition(m), mode_section(m), g.sp, g.sh),
                     Field{"any_spacing"}, " to analyse it anyway)");  // the front end spells the switch
}

Geometry default_geometry(Mode m) {
  // docs/getting-started.md "Default geometry": ISO 2338 dowel pins, 30 mm pitch, 5 mm in.
  Geometry g;
  g.r1 = g.r2 = 5.0;
  g.sp = g.sh = 30.0;
  g.friction.mu = 0.2;
  g.l = 5.0;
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
