// Any number of pegs in a row (row.hpp): parts.hpp's gaps and states.hpp's fit
// and largest tilt with the sites numbered instead of named. The formulas are
// those of parts.cpp and states.cpp (the stepped largest tilt takes 1/cos θ
// once a step and skips the pairs that cannot close), so that two pegs give
// the same numbers to round-off (tests/states/test_row.cpp). safe_step and
// the jets are states.cpp's, copied while the two-peg code stays as it is:
// the switch-over of the two-peg code onto this one (issue 23's next step)
// leaves one copy. The direct largest tilt (largest_tilt_direct: Newton's
// method and a Bernstein certificate) answers first; the steps are its
// fallback and the tests' reference.
#include "dualpeg/row.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "dualpeg/cancel.hpp"
#include "dualpeg/errors.hpp"
#include "dualpeg/parse.hpp"
#include "scales.hpp"

namespace dualpeg {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// The largest tilt's search stops here, as states.cpp's (80°).
constexpr double kSearchLimit = 1.4;

[[noreturn]] void refuse(std::string field, std::string rest) {
  throw InputError(Field{std::move(field)}, std::move(rest));
}
// "peg2.r", "hole3.x": the entry's field, numbered from 1 as the sites are.
std::string entry(std::string_view kind, std::size_t i, std::string_view key) {
  return fmt::format("{}{}.{}", kind, i + 1, key);
}
// The field's name is built only to refuse (validate is on largest_tilt's path).
void require_finite(double v, std::string_view kind, std::size_t i, std::string_view key) {
  if (!std::isfinite(v)) refuse(entry(kind, i, key), fmt::format(" must be a finite number (got {})", v));
}
// As states.cpp's: finite, > 0 and in scale with the pegs (r: their mean radius).
void require_depth(double l, const Row& row) {
  if (!std::isfinite(l)) refuse("depth", fmt::format(" must be a finite number (got {})", l));
  if (!(l > 0)) refuse("depth", fmt::format(" must be > 0 (got {})", l));
  double r = 0;
  for (const RowPeg& p : row.pegs) r += p.r / static_cast<double>(row.pegs.size());
  if (const double ratio = l / r; !(ratio >= kScaleLo && ratio <= kScaleHi))
    refuse("depth", fmt::format(" = {:.3g} is out of scale with the pegs: depth/r = {:.3g} (allowed 1e-12 to 1e12; "
                                "double precision cannot resolve the tilt beyond)",
                                l, ratio));
}
void require_tilt(double theta) {
  if (!std::isfinite(theta)) refuse("tilt", fmt::format(" must be a finite number (got {})", theta));
  if (!(std::abs(theta) < std::numbers::pi / 2))
    refuse("tilt", fmt::format(": |theta| must be < pi/2 (got {})", theta));
}

int site_count(const Row& row) { return 4 * row.size(); }

// The ends of the fit interval with the sites that set them (states.cpp's Ends).
struct Ends {
  double lo = -kInf, hi = kInf;
  int lo_site = 0, hi_site = 2;
};
Ends ends(const std::array<OffsetBound, kMaxRowSites>& b, int sites) {
  Ends e;
  for (int i = 0; i < sites; ++i) {
    const OffsetBound& bi = b[static_cast<std::size_t>(i)];
    if (bi.lower && bi.x0_bound > e.lo) e.lo = bi.x0_bound, e.lo_site = i;
    if (!bi.lower && bi.x0_bound < e.hi) e.hi = bi.x0_bound, e.hi_site = i;
  }
  return e;
}
RowSiteSet touching_at(const std::array<OffsetBound, kMaxRowSites>& b, int sites, double x0,
                       double tol) {
  RowSiteSet set;
  for (int i = 0; i < sites; ++i) {
    const OffsetBound& bi = b[static_cast<std::size_t>(i)];
    if (bi.gap_per_x0 * (x0 - bi.x0_bound) <= tol) set.bits |= std::uint64_t{1} << i;
  }
  return set;
}

// states.cpp's Jet and bound_jets for one site: the bound x0_k(θ) at θ =
// sign·α on a step [α, α_end] (the derivation is in states.cpp).
struct Jet {
  double value = 0, slope = 0, curvature = 0, third = 0;
};
struct StepTrig {
  double c, s, ce, se, st;  // cos α, sin α, cos α_end, sin α_end, sin θ
  double ic, ic2, ic3, ice4;  // 1/c, 1/c², 1/c³, 1/c_end⁴: two divisions a step
  StepTrig(double a, double a_end, double sign)
      : c(std::cos(a)), s(std::sin(a)), ce(std::cos(a_end)), se(std::sin(a_end)), st(sign * s),
        ic(1 / c), ic2(ic * ic), ic3(ic2 * ic), ice4(1 / (ce * ce * ce * ce)) {}
};
Jet bound_jet(double xs, double xw, Level level, double l, double sign, const StepTrig& k) {
  const double ax = std::abs(xs);
  if (level == Level::Tip) return {xw - k.c * xs, k.s * xs, k.c * xs, k.se * ax};
  const double n_end = 2 * l * k.se + ax * (1 + k.se * k.se);
  return {xw + (k.st * l - xs) * k.ic, (sign * l - k.s * xs) * k.ic2,
          (2 * sign * l * k.s - xs * (1 + k.s * k.s)) * k.ic3,
          (2 * (l + k.se * ax) + 3 * k.se * n_end) * k.ice4};
}

// states.cpp's safe_step: the largest h ≤ span over which f + f′·t − m·t²/2 ≥ 0.
double safe_step(double f, double slope, double m, double span) {
  if (f + span * (slope - m * span / 2) >= 0) return span;
  if (m <= 0) return std::min(span, f / -slope);
  const double root = std::sqrt(slope * slope + 2 * m * f);
  const double h = slope >= 0 ? (slope + root) / m : 2 * f / (root - slope);
  return std::min(span, h);
}


// A left flank's site bounds x0 from below (index(): bit 1 is the flank).
bool is_lower(int k) { return (k & 2) == 0; }

// An angle with its cosine and sine. turned(d) is the angle a + d, by the
// sum formulas with cos d and sin d to d⁵ for |d| ≤ 1e-3 (the rest is below
// d⁶/720 ≈ 1.4e-21, under a hundredth of an ulp), by the library beyond.
struct Angle {
  double a, c, s;
  static Angle of(double a) { return {a, std::cos(a), std::sin(a)}; }
  Angle turned(double d) const {
    if (!(std::abs(d) <= 1e-3)) return of(a + d);
    const double d2 = d * d, cd = 1 - d2 / 2 * (1 - d2 / 12), sd = d * (1 - d2 / 6 * (1 - d2 / 20));
    return {a + d, c * cd - s * sd, s * cd + c * sd};
  }
};

// The bounds of the 4N sites at θ = sign·α (offset_bounds' x0_bound, the
// same operations), in index order: peg i's left tip, left mouth, right
// tip, right mouth at 4i … 4i + 3.
void bounds_at(const Row& row, double l, double sign, const Angle& t, std::array<double, kMaxRowSites>& b) {
  const double lift = sign * t.s * l;
  for (std::size_t i = 0; i < row.pegs.size(); ++i) {
    const RowPeg& p = row.pegs[i];
    const RowHole& h = row.holes[i];
    const double xl = p.x - p.r, xr = p.x + p.r, wl = h.x - h.R, wr = h.x + h.R;
    b[4 * i] = wl - t.c * xl;
    b[4 * i + 1] = wl + (lift - xl) / t.c;
    b[4 * i + 2] = wr - t.c * xr;
    b[4 * i + 3] = wr + (lift - xr) / t.c;
  }
}

// The result at |θ| = a, where either search stopped (at the cap without a
// contact): the fit's ends there, how the tilt ended, the touching set (as
// fit(): ends and touching_at over offset_bounds).
RowLargestTilt largest_tilt_at(const Row& row, double l, Tilt tilt, const Angle& t, double cap) {
  const double sign = tilt == Tilt::Plus ? 1.0 : -1.0;
  const int sites = site_count(row);
  std::array<double, kMaxRowSites> b;
  bounds_at(row, l, sign, t, b);
  double lo = -kInf, hi = kInf;
  int lo_site = 0, hi_site = 2;
  for (int k = 0; k < sites; ++k) {
    const double bk = b[static_cast<std::size_t>(k)];
    if (is_lower(k)) {
      if (bk > lo) lo = bk, lo_site = k;
    } else if (bk < hi) {
      hi = bk, hi_site = k;
    }
  }
  RowLargestTilt out;
  out.tilt = tilt;
  out.theta = sign * t.a;
  const double tol = touch_tolerance(row);
  out.limit = t.a < cap || hi - lo <= tol ? TiltLimit::Contact
              : cap < kSearchLimit        ? TiltLimit::LeavesHole
                                          : TiltLimit::SearchLimit;
  out.x0 = 0.5 * (lo + hi);
  // The gap a·(x0 − bound), a = −σ on a tip, −σ·cos θ on a mouth (offset_bounds).
  for (int k = 0; k < sites; ++k) {
    const double slope = (k & 1) ? t.c : 1.0, gap = slope * (out.x0 - b[static_cast<std::size_t>(k)]);
    if ((is_lower(k) ? gap : -gap) <= tol) out.active.bits |= std::uint64_t{1} << k;
  }
  out.lower = row_site_at(lo_site);
  out.upper = row_site_at(hi_site);
  return out;
}

// The fit's width W(α) = min upper − max lower at θ = sign·α and its slope
// dW/dα, the slope of the two bounds that set it (d/dα of a tip's
// xw − xs·cos α is xs·sin α, of a mouth's xw + (sign·l·sin α − xs)/cos α it
// is (sign·l − xs·sin α)/cos² α).
struct Envelope {
  double width, slope;
};
Envelope envelope(const Row& row, double l, double sign, const Angle& t) {
  std::array<double, kMaxRowSites> b;
  bounds_at(row, l, sign, t, b);
  double lo = -kInf, hi = kInf;
  int lo_k = 0, hi_k = 2;
  for (int k = 0; k < site_count(row); ++k) {
    const double bk = b[static_cast<std::size_t>(k)];
    if (is_lower(k)) {
      if (bk > lo) lo = bk, lo_k = k;
    } else if (bk < hi) {
      hi = bk, hi_k = k;
    }
  }
  const auto slope = [&](int k) {
    const double xs = side_x(row, row_site_at(k));
    return (k & 1) ? (sign * l - xs * t.s) / (t.c * t.c) : xs * t.s;
  };
  return {hi - lo, slope(hi_k) - slope(lo_k)};
}

// A bound times cos α·(1 + t²)² = 1 − t⁴ > 0 (t = tan(α/2), α < π/2) is a
// quartic in t, monomial coefficients from t⁰: with cos α = (1 − t²)/(1 + t²)
// and sin α = 2t/(1 + t²),
//   tip   xw − xs·cos α                   → (xw − xs, 0, 2xs, 0, −xw − xs),
//   mouth xw + (sign·l·sin α − xs)/cos α  → (xw − xs, 2·sign·l, −2xs, 2·sign·l, −xw − xs).
// A pair's width times 1 − t⁴ is the difference of its two quartics, exactly.
using Quartic = std::array<double, 5>;
Quartic bound_quartic(double xs, double xw, Level level, double l, double sign) {
  if (level == Level::Tip) return {xw - xs, 0, 2 * xs, 0, -xw - xs};
  return {xw - xs, 2 * sign * l, -2 * xs, 2 * sign * l, -xw - xs};
}
// The Bernstein coefficients of p(t0 + h·u) over u ∈ [0, 1]: Taylor shift to
// t0 (repeated synthetic division), scaling by h^k, then the degree-4 basis
// change b_j = Σ_{k≤j} C(j,k)/C(4,k)·a_k (Farouki & Rajan 1988).
Quartic bernstein(Quartic a, double t0, double h) {
  if (t0 != 0)
    for (int i = 0; i < 4; ++i)
      for (int j = 3; j >= i; --j) a[static_cast<std::size_t>(j)] += t0 * a[static_cast<std::size_t>(j) + 1];
  const double h2 = h * h;
  a[1] *= h, a[2] *= h2, a[3] *= h2 * h, a[4] *= h2 * h2;
  return {a[0], a[0] + a[1] / 4, a[0] + a[1] / 2 + a[2] / 6, a[0] + 0.75 * a[1] + a[2] / 2 + a[3] / 4,
          a[0] + a[1] + a[2] + a[3] + a[4]};
}
// Whether every upper bound exceeds every lower one by more than `margin` on
// t ∈ [0, t_end]. On a piece, a pair's quartic is a convex combination of its
// Bernstein coefficients, so it exceeds the margin where they all do; and the
// least j-th coefficient over the pairs is the least upper bound's minus the
// largest lower bound's: all pairs in O(N) a piece. A piece that fails is
// halved, up to 32 pieces in all (then false: the caller steps instead).
bool apart_on(const std::array<Quartic, kMaxRowSites>& p, int sites, double t_end, double margin) {
  std::array<std::pair<double, double>, 16> todo;  // pieces (t0, h) still to check
  std::size_t open = 0;
  todo[open++] = {0.0, t_end};
  for (int checked = 0; open > 0; ++checked) {
    if (checked == 32) return false;
    const auto [t0, h] = todo[--open];
    Quartic up_min, lo_max;
    up_min.fill(kInf);
    lo_max.fill(-kInf);
    for (int k = 0; k < sites; ++k) {
      const Quartic b = bernstein(p[static_cast<std::size_t>(k)], t0, h);
      for (std::size_t j = 0; j < 5; ++j)
        if (is_lower(k)) lo_max[j] = std::max(lo_max[j], b[j]);
        else up_min[j] = std::min(up_min[j], b[j]);
    }
    bool apart = true;
    for (std::size_t j = 0; j < 5; ++j) apart = apart && up_min[j] - lo_max[j] > margin;
    if (apart) continue;
    if (open + 2 > todo.size()) return false;
    todo[open++] = {t0 + h / 2, h / 2};
    todo[open++] = {t0, h / 2};
  }
  return true;
}

}  // namespace

double holes_extent(const Row& row) {
  return (row.holes.back().x - row.holes.front().x) + row.holes.front().R + row.holes.back().R;
}

void validate(const Row& row) {
  const std::size_t n = row.pegs.size();
  if (n == 0) refuse("peg", ": a row needs at least one peg (none given)");
  if (n > static_cast<std::size_t>(kMaxPegs))
    refuse("peg", fmt::format(": at most {} pegs (got {})", kMaxPegs, n));
  if (row.holes.size() != n)
    refuse("hole", fmt::format(": one hole a peg is needed ({} holes for {} pegs)",
                               row.holes.size(), n));
  for (std::size_t i = 0; i < n; ++i) {
    const RowPeg& p = row.pegs[i];
    const RowHole& h = row.holes[i];
    require_finite(p.x, "peg", i, "x");
    require_finite(p.r, "peg", i, "r");
    if (!(p.r > 0)) refuse(entry("peg", i, "r"), fmt::format(" must be > 0 (got {})", p.r));
    require_finite(h.x, "hole", i, "x");
    require_finite(h.R, "hole", i, "R");
    if (!(h.R > p.r))
      refuse(entry("hole", i, "R"),
             fmt::format(" = {} must be larger than its peg's radius {} = {}", h.R,
                         entry("peg", i, "r"), p.r));
    if (!std::isfinite(h.chamfer.width) || h.chamfer.width < 0)
      refuse(entry("hole", i, "chamfer"),
             fmt::format(" (width) must be a finite number >= 0 (got {})", h.chamfer.width));
    if (!std::isfinite(h.chamfer.angle) || !(h.chamfer.angle > 0) ||
        !(h.chamfer.angle < std::numbers::pi / 2))
      refuse(entry("hole", i, "chamfer_angle"),
             fmt::format(" must be between 0 and 90 degrees from the hole axis (got {} deg)",
                         h.chamfer.angle * 180 / std::numbers::pi));
  }
  for (std::size_t i = 1; i < n; ++i) {
    const RowPeg &a = row.pegs[i - 1], &b = row.pegs[i];
    // Touching pegs are allowed, as two pegs with Sp = r1 + r2 are (geometry.hpp).
    if (!(b.x - a.x >= a.r + b.r))
      refuse(entry("peg", i, "x"),
             fmt::format(" = {} overlaps {}: the pegs go left to right with their axes at least "
                         "peg{}.r + peg{}.r = {} apart (got {})",
                         b.x, fmt::format("peg{}", i), i, i + 1, a.r + b.r, b.x - a.x));
    const RowHole &ha = row.holes[i - 1], &hb = row.holes[i];
    if (!(hb.x - ha.x > ha.R + hb.R))
      refuse(entry("hole", i, "x"),
             fmt::format(" = {} overlaps {}: the holes go left to right with their axes more than "
                         "hole{}.R + hole{}.R = {} apart (got {})",
                         hb.x, fmt::format("hole{}", i), i, i + 1, ha.R + hb.R, hb.x - ha.x));
    // The two chamfers on the wall between the holes need room (chamfer.hpp).
    const double wall = hb.x - ha.x - ha.R - hb.R;
    if (!(ha.chamfer.width + hb.chamfer.width < wall))
      refuse(entry("hole", i, "chamfer"),
             fmt::format(": the chamfers of hole{} and hole{} ({} + {}) leave no wall between "
                         "them (it is {} wide)",
                         i, i + 1, ha.chamfer.width, hb.chamfer.width, wall));
  }
  // Scales (docs/robustness.md "Scales"): round-off of the gaps is 1e-16 of the
  // largest coordinate; a radius below 1e-12 of it is not resolved.
  double size = 0, r_min = kInf;
  std::size_t i_min = 0;
  for (std::size_t i = 0; i < n; ++i) {
    size = std::max({size, std::abs(row.pegs[i].x) + row.pegs[i].r,
                     std::abs(row.holes[i].x) + row.holes[i].R});
    if (row.pegs[i].r < r_min) r_min = row.pegs[i].r, i_min = i;
  }
  if (!(size / r_min <= kScaleHi))
    refuse(entry("peg", i_min, "r"),
           fmt::format(": the scales are too far apart to compute with: the parts' extent / r "
                       "= {:.3g} (allowed up to 1e12)",
                       size / r_min));
  // At zero tilt peg i allows h_i − p_i − c_i ≤ x0 ≤ h_i − p_i + c_i (its tip
  // bounds, offset_bounds at θ = 0); the pegs fit when these meet.
  double lo = -kInf, hi = kInf;
  std::size_t i_lo = 0, i_hi = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const RowSite left{static_cast<int>(i), Flank::Left, Level::Tip};
    const RowSite right{static_cast<int>(i), Flank::Right, Level::Tip};
    const double l_i = wall_x(row, left) - side_x(row, left);
    const double h_i = wall_x(row, right) - side_x(row, right);
    if (l_i > lo) lo = l_i, i_lo = i;
    if (h_i < hi) hi = h_i, i_hi = i;
  }
  if (!(lo <= hi))
    refuse(entry("hole", std::max(i_lo, i_hi), "x"),
           fmt::format(": the pegs do not fit even untilted: peg{} needs x0 >= {} but peg{} "
                       "needs x0 <= {} (short by {:.6g})",
                       i_lo + 1, lo, i_hi + 1, hi, lo - hi));
}

Geometry pair_geometry(const Row& row, Friction f, double l) {
  validate(row);
  if (row.size() != 2)
    throw InputError(Field{"peg"}, fmt::format(": the paper's modes and their envelopes are of two pegs (the parts "
                                               "have {})",
                                               row.size()));
  Geometry g{Parts{row.pegs[0].r, row.pegs[1].r, row.pegs[1].x - row.pegs[0].x, row.holes[1].x - row.holes[0].x},
             f, l};
  validate(g);
  return g;
}

Row row_of(const Parts& g, const Holes& h, const Chamfer& ch) {
  Row row;
  row.pegs = {{-g.sp / 2, g.r1}, {g.sp / 2, g.r2}};
  row.holes = {{-g.sh / 2, h.R1, ch}, {g.sh / 2, h.R2, ch}};
  return row;
}

std::string site_name(RowSite s) {
  return fmt::format("peg{}.{}.{}", s.peg + 1, s.flank == Flank::Left ? "left" : "right",
                     s.level == Level::Tip ? "tip" : "mouth");
}

RowSite parse_row_site(std::string_view name, int pegs) {
  const auto fail = [&]() -> RowSite {
    throw InputError(fmt::format(
        "unknown contact site '{}' (expected peg1 to peg{} then .left or .right then .tip or "
        ".mouth, e.g. peg1.left.tip)",
        echo(name), pegs));
  };
  if (!name.starts_with("peg")) return fail();
  std::string_view rest = name.substr(3);
  int i = 0;
  const auto [end, ec] = std::from_chars(rest.data(), rest.data() + rest.size(), i);
  if (ec != std::errc() || end == rest.data() || rest.front() == '0' || i < 1 || i > pegs)
    return fail();
  rest.remove_prefix(static_cast<std::size_t>(end - rest.data()));
  for (Flank f : {Flank::Left, Flank::Right})
    for (Level v : {Level::Tip, Level::Mouth}) {
      const RowSite s{i - 1, f, v};
      if (site_name(s) == name) return s;
    }
  return fail();
}

RowSite row_site(Site s) {
  const bool left_peg = s.peg == Peg::Left;
  // The left peg's outer flank and the right peg's inner flank face −x.
  const bool faces_left = left_peg == (s.side == Side::Outer);
  return {left_peg ? 0 : 1, faces_left ? Flank::Left : Flank::Right, s.level};
}

Site pair_site(RowSite s) {
  if (s.peg < 0 || s.peg > 1)
    throw std::invalid_argument(fmt::format("{} has no two-peg name", site_name(s)));
  const bool left_peg = s.peg == 0;
  const bool outer = left_peg == (s.flank == Flank::Left);
  return {left_peg ? Peg::Left : Peg::Right, outer ? Side::Outer : Side::Inner, s.level};
}

RowSiteSet row_sites(SiteSet set) {
  RowSiteSet out;
  for (Site s : kAllSites)
    if (set.contains(s)) out.insert(row_site(s));
  return out;
}

SiteSet pair_sites(RowSiteSet set) {
  SiteSet out;
  for (int i = 0; i < 64; ++i)
    if ((set.bits >> i) & 1u) out.insert(pair_site(row_site_at(i)));
  return out;
}

std::string site_names(RowSiteSet set, std::string_view sep) {
  std::string out;
  for (int i = 0; i < 64; ++i)
    if ((set.bits >> i) & 1u) {
      if (!out.empty()) out += sep;
      out += site_name(row_site_at(i));
    }
  return out;
}

// parts.cpp's site_state with cos θ and sin θ given.
SiteState site_state(const Row& row, const Pose& pose, RowSite site, double c, double s) {
  const double xs = side_x(row, site), xw = wall_x(row, site), sigma = flank_sign(site.flank);
  SiteState st;
  if (site.level == Level::Tip) {
    // The corner (xs, 0) of P against the wall x = xw of H, horizontally.
    st.p_OC = {xs, 0.0};
    st.p_H = to_hole_frame(pose, st.p_OC, c, s);
    st.gap = sigma * (xw - st.p_H.x());
    st.gap_per_x0 = -sigma;
    st.n = {-sigma * c, -sigma * s};
  } else {
    // The edge (xw, 0) of H seen in P against the flank.
    const Eigen::Vector2d e = to_peg_frame(pose, {xw, 0.0}, c, s);
    st.gap = sigma * (e.x() - xs);
    st.gap_per_x0 = -sigma * c;
    st.p_OC = {xs, e.y()};
    st.p_H = to_hole_frame(pose, st.p_OC, c, s);
    st.n = {-sigma, 0.0};
  }
  return st;
}

SiteState site_state(const Row& row, const Pose& pose, RowSite s) {
  return site_state(row, pose, s, std::cos(pose.theta), std::sin(pose.theta));
}

std::array<double, kMaxRowSites> gaps(const Row& row, const Pose& pose) {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  std::array<double, kMaxRowSites> out;
  out.fill(kInf);
  for (int i = 0; i < site_count(row); ++i)
    out[static_cast<std::size_t>(i)] = site_state(row, pose, row_site_at(i), c, s).gap;
  return out;
}

std::array<OffsetBound, kMaxRowSites> offset_bounds(const Row& row, double l, double theta) {
  // parts.cpp's offset_bounds: site_state's gaps solved for x0 (gap = 0).
  const double c = std::cos(theta), s = std::sin(theta);
  std::array<OffsetBound, kMaxRowSites> out;
  for (int i = 0; i < site_count(row); ++i) {
    const RowSite site = row_site_at(i);
    const double xs = side_x(row, site), xw = wall_x(row, site), sigma = flank_sign(site.flank);
    const bool tip = site.level == Level::Tip;
    const double a = tip ? -sigma : -sigma * c;
    out[static_cast<std::size_t>(i)] = {tip ? xw - c * xs : xw + (s * l - xs) / c, a > 0, a};
  }
  return out;
}

double touch_tolerance(const Row& row) { return 1e-9 * holes_extent(row); }

double tilt_limit_in_hole(const Row& row, double l, Tilt tilt) {
  // A tip corner at x_P rises to z_H = l − sin θ·x_P: for θ > 0 the rightmost
  // corner first, for θ < 0 the leftmost.
  const double reach = tilt == Tilt::Plus ? row.pegs.back().x + row.pegs.back().r
                                          : -(row.pegs.front().x - row.pegs.front().r);
  if (!(reach > 0)) return std::numbers::pi / 2;
  const double ratio = l / reach;
  return ratio >= 1 ? std::numbers::pi / 2 : std::asin(ratio);
}

RowSiteSet touching_sites(const Row& row, const Pose& pose) {
  // site_state's gaps written out (no division, one sin/cos): the state at a
  // pose is on the hot path of a sweep.
  const double c = std::cos(pose.theta), s = std::sin(pose.theta), tol = touch_tolerance(row);
  const double lift = s * pose.l;
  RowSiteSet set;
  for (int i = 0; i < row.size(); ++i) {
    const RowPeg& p = row.pegs[static_cast<std::size_t>(i)];
    const RowHole& h = row.holes[static_cast<std::size_t>(i)];
    const double left_side = p.x - p.r, right_side = p.x + p.r;
    const double left_wall = h.x - h.R - pose.x0, right_wall = h.x + h.R - pose.x0;
    // Tip: σ·(x_wall − x0 − c·x_side); mouth: σ·(c·(x_wall − x0) + s·l − x_side).
    const double gaps[4] = {c * left_side - left_wall, left_side - c * left_wall - lift,
                            right_wall - c * right_side, c * right_wall + lift - right_side};
    for (int k = 0; k < 4; ++k)
      if (gaps[k] <= tol) set.bits |= std::uint64_t{1} << (4 * i + k);
  }
  return set;
}

RowFit fit(const Row& row, double l, double theta) {
  require_depth(l, row);
  require_tilt(theta);
  const auto b = offset_bounds(row, l, theta);
  const Ends e = ends(b, site_count(row));
  RowFit f;
  f.lo = e.lo;
  f.hi = e.hi;
  f.lo_site = row_site_at(e.lo_site);
  f.hi_site = row_site_at(e.hi_site);
  f.empty = !(e.lo <= e.hi);
  f.in_hole = std::abs(theta) < tilt_limit_in_hole(row, l, theta >= 0 ? Tilt::Plus : Tilt::Minus);
  if (!f.empty) {
    const double tol = touch_tolerance(row);
    f.at_lo = touching_at(b, site_count(row), e.lo, tol);
    f.at_hi = touching_at(b, site_count(row), e.hi, tol);
  }
  return f;
}

RowLargestTilt largest_tilt_stepped(const Row& row, double l, Tilt tilt) {
  const int n = row.size();
  const double sign = tilt == Tilt::Plus ? 1.0 : -1.0;
  const double cap = std::min(tilt_limit_in_hole(row, l, tilt), kSearchLimit);
  // states.cpp's certified second-order steps (states.hpp, file comment) over
  // every pair of an upper bound (a right flank's site) and a lower bound (a
  // left flank's): on a step no pair width's lower parabola reaches zero.
  const double noise = 1e-15 * holes_extent(row);
  std::array<Jet, 2 * kMaxPegs> uppers, lowers;
  // Over a step each bound stays within its own parabola: an upper bound is
  // at least up_min there, a lower bound at most lo_max (the ends of
  // value + slope·τ ∓ (|curvature| + span·third)·τ²/2, concave or convex). A
  // pair with up_min − lo_max > noise cannot close on the step, since its
  // own parabola lies above the difference of the two: it is skipped, and the
  // pairs left are those near closing (few, once the steps are short).
  std::array<double, 2 * kMaxPegs> up_min, lo_max;
  double a = 0;
  double span = cap;
  for (int step = 0; a < cap; ++step) {
    if (step == 10000)
      throw std::logic_error(fmt::format("largest_tilt: no convergence at depth {}", l));
    span = std::min(span, cap - a);
    const StepTrig k(a, a + span, sign);
    double lo_max_all = -kInf;
    for (int i = 0; i < n; ++i)
      for (int v = 0; v < 2; ++v) {
        const Level level = v == 0 ? Level::Tip : Level::Mouth;
        const RowSite lo{i, Flank::Left, level}, up{i, Flank::Right, level};
        const auto at = static_cast<std::size_t>(2 * i + v);
        const Jet& jl = lowers[at] = bound_jet(side_x(row, lo), wall_x(row, lo), level, l, sign, k);
        const Jet& ju = uppers[at] = bound_jet(side_x(row, up), wall_x(row, up), level, l, sign, k);
        const double bend_l = (std::abs(jl.curvature) + span * jl.third) * span * span / 2;
        const double bend_u = (std::abs(ju.curvature) + span * ju.third) * span * span / 2;
        lo_max[at] = std::max(jl.value, jl.value + jl.slope * span + bend_l);
        up_min[at] = std::min(ju.value, ju.value + ju.slope * span - bend_u);
        lo_max_all = std::max(lo_max_all, lo_max[at]);
      }
    double t = span;
    for (int i = 0; i < 2 * n; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      if (up_min[ui] - lo_max_all > noise) continue;
      const Jet& up = uppers[ui];
      for (int j = 0; j < 2 * n; ++j) {
        const auto lj = static_cast<std::size_t>(j);
        if (up_min[ui] - lo_max[lj] > noise) continue;
        const Jet& lo = lowers[lj];
        const double f = up.value - lo.value;
        const double m = std::abs(up.curvature - lo.curvature) + span * (up.third + lo.third);
        t = std::min(t, safe_step(f > noise ? f : 0.0, up.slope - lo.slope, m, t));
      }
    }
    if (!(a + t > a)) break;  // at a zero of the width
    a = a + t >= cap ? cap : a + t;
    span = 2 * t;
  }
  return largest_tilt_at(row, l, tilt, Angle::of(a), cap);
}

std::optional<RowLargestTilt> largest_tilt_direct(const Row& row, double l, Tilt tilt) {
  const double sign = tilt == Tilt::Plus ? 1.0 : -1.0;
  const double cap = std::min(tilt_limit_in_hole(row, l, tilt), kSearchLimit);
  // The stepped search's noise: a pair closer than this counts as closed.
  const double noise = 1e-15 * holes_extent(row);
  // Untilted every bound is its tip's, xw − xs (validate's): the width there.
  // Each bound as a quartic in tan(α/2) for the certificate below.
  std::array<Quartic, kMaxRowSites> quartics;
  double lo0 = -kInf, hi0 = kInf, scale = l;
  for (int k = 0; k < site_count(row); ++k) {
    const RowSite s = row_site_at(k);
    const double xs = side_x(row, s), xw = wall_x(row, s);
    if (is_lower(k)) lo0 = std::max(lo0, xw - xs);
    else hi0 = std::min(hi0, xw - xs);
    scale = std::max(scale, std::abs(xw) + std::abs(xs));
    quartics[static_cast<std::size_t>(k)] = bound_quartic(xs, xw, s.level, l, sign);
  }
  if (!(hi0 - lo0 > 4 * noise)) return std::nullopt;  // a fit closed or nearly so untilted
  // The zero of W by Newton's method, bracketed in [a_lo, a_hi]: W > 0 at
  // a_lo; at a_hi W ≤ 0 once `closed`, else a_hi is the cap, not yet tried.
  // To first order the mouth bounds move by sign·l·α and the tips not at
  // all, so W ≈ W(0) − l·α: the start. One cos/sin there; the angles
  // after it are turned from it (Angle::turned), being near.
  const double resolution = 8 * std::numeric_limits<double>::epsilon() * scale;
  double a_lo = 0, a_hi = cap, slope = 0;
  const Angle start = Angle::of(std::min((hi0 - lo0) / l, cap));
  Angle t = start, root = start;
  bool closed = false, open_at_cap = false;
  for (int it = 0;; ++it) {
    if (it == 60) return std::nullopt;
    const Envelope e = envelope(row, l, sign, t);
    if (e.width > 0) a_lo = t.a;
    else a_hi = t.a, closed = true;
    if (e.width > 0 && t.a == cap) {
      open_at_cap = true;
      root = t;
      break;
    }
    const bool bracketed = closed && !(a_hi - a_lo > 4 * std::numeric_limits<double>::epsilon() * a_hi);
    if (std::abs(e.width) <= resolution || bracketed) {
      if (!(e.slope < 0)) return std::nullopt;  // a graze, not a closing: left to the steps
      const double a = bracketed ? a_hi : std::clamp(t.a - e.width / e.slope, a_lo, a_hi);
      root = start.turned(a - start.a), slope = e.slope;
      break;
    }
    // Newton's step where it stays in the bracket (an opening envelope's
    // points away), else the cap while it is untried, else the midpoint.
    double next = t.a - e.width / e.slope;
    if (!(next > a_lo && next < a_hi)) next = closed ? 0.5 * (a_lo + a_hi) : cap;
    t = next == cap ? Angle::of(cap) : start.turned(next - start.a);
  }
  // Certify: no pair comes within the noise of closing on [0, a_c], a_c the
  // cap or short of the root by 4·noise/|W′| (where the closing pair's width
  // is 4·noise), and the fit is closed by more than the noise as far past
  // it. The steps, which never pass a zero, stop between the two: the answer
  // is theirs within 4·noise/|W′|, their own resolution of the stop.
  Angle end = root;
  if (!open_at_cap) {
    // The steps stop anywhere from where W first falls to the noise to its
    // zero, noise/|W′| apart: where that exceeds 1e-12 rad (a width closing
    // slowly, at shallow depths), the answer is theirs, so that largest_tilt
    // gives the steps' tilt to 1e-12 rad everywhere.
    const double short_by = 4 * noise / -slope;
    if (!(short_by < 0.5 * root.a && short_by <= 1e-12 * std::max(1.0, root.a))) return std::nullopt;
    end = root.turned(-short_by);
    // Closed past the root by more than the noise (not a graze the steps pass).
    if (root.a + short_by < cap && !(envelope(row, l, sign, root.turned(short_by)).width < -2 * noise))
      return std::nullopt;
  }
  if (!apart_on(quartics, site_count(row), end.s / (1 + end.c), noise)) return std::nullopt;  // tan(a/2)
  return largest_tilt_at(row, l, tilt, root, cap);
}

RowLargestTilt largest_tilt_of_valid(const Row& row, double l, Tilt tilt) {
  require_depth(l, row);
  if (auto direct = largest_tilt_direct(row, l, tilt)) return *direct;
  return largest_tilt_stepped(row, l, tilt);
}

RowLargestTilt largest_tilt(const Row& row, double l, Tilt tilt) {
  validate(row);
  return largest_tilt_of_valid(row, l, tilt);
}

RowFormingDepth forming_depth(const Row& row, double theta) {
  validate(row);
  require_tilt(theta);
  RowFormingDepth out;
  if (theta == 0) {
    out.reason = "untilted pegs fit at every depth";
    return out;
  }
  // states.cpp's forming_depth over the row's bounds: bound i at depth l is
  // A_i + B_i·l, B = tan θ for a mouth site, 0 for a tip.
  const int sites = site_count(row);
  const auto b0 = offset_bounds(row, 0.0, theta);
  const double t = std::tan(theta);
  const Tilt tilt = theta > 0 ? Tilt::Plus : Tilt::Minus;
  // Every tip below the mouths' plane: sin|θ|·reach (tilt_limit_in_hole's reach).
  const double reach = tilt == Tilt::Plus ? row.pegs.back().x + row.pegs.back().r
                                          : -(row.pegs.front().x - row.pegs.front().r);
  double l_min = std::max(0.0, std::sin(std::abs(theta)) * reach);
  double l_max = kInf;
  const double tol = touch_tolerance(row);
  for (int up = 0; up < sites; ++up) {
    const OffsetBound& bu = b0[static_cast<std::size_t>(up)];
    if (bu.lower) continue;
    for (int lo = 0; lo < sites; ++lo) {
      const OffsetBound& bl = b0[static_cast<std::size_t>(lo)];
      if (!bl.lower) continue;
      const double a = bu.x0_bound - bl.x0_bound;
      const auto rate_of = [t](int i) { return row_site_at(i).level == Level::Mouth ? t : 0.0; };
      const double rate = rate_of(up) - rate_of(lo);
      if (rate == 0) {
        if (a < -tol) {
          out.reason = fmt::format("{} and {} leave no offset at any depth at this tilt",
                                   site_name(row_site_at(up)), site_name(row_site_at(lo)));
          return out;
        }
      } else if (rate < 0) {
        if (a / -rate < l_max) l_max = a / -rate, out.upper = row_site_at(up), out.lower = row_site_at(lo);
      } else {
        l_min = std::max(l_min, -a / rate);
      }
    }
  }
  if (!(l_max >= l_min)) {
    out.reason = fmt::format(
        "at this tilt the pegs get stuck at depth {:.6g}, before every peg is in its hole (depth {:.6g})",
        l_max, l_min);
    return out;
  }
  out.exists = true;
  out.l = l_max;
  const auto b = offset_bounds(row, l_max, theta);
  const Ends e = ends(b, sites);
  out.x0 = 0.5 * (e.lo + e.hi);
  out.active = touching_at(b, sites, out.x0, tol);
  return out;
}

RowFormingState forming_state(const Row& row, Friction f, double theta) {
  RowFormingState fs;
  fs.depth = forming_depth(row, theta);
  fs.state.tilt = theta >= 0 ? Tilt::Plus : Tilt::Minus;
  if (!fs.depth.exists) {
    fs.name = fs.depth.reason;
    fs.wedging.result.reason = fs.depth.reason;
    return fs;
  }
  fs.state.active = fs.depth.active;
  if (row.size() == 2) fs.state.mode = paper_mode(pair_sites(fs.depth.active), fs.state.tilt);
  fs.name = state_name(fs.state, row.size());
  fs.wedging = state_wedging(row, f, {fs.depth.x0, fs.depth.l, theta}, fs.depth.active);
  return fs;
}

RowState state_reached(const RowLargestTilt& lt, int pegs) {
  RowState st;
  st.active = lt.active;
  st.tilt = lt.tilt;
  st.limit = lt.limit;
  // As name_state (states.cpp): a paper mode only where a contact ends the tilt.
  if (pegs == 2 && lt.limit == TiltLimit::Contact) st.mode = paper_mode(pair_sites(lt.active), lt.tilt);
  return st;
}

RowState state_reached(const Row& row, double l, Tilt tilt) {
  return state_reached(largest_tilt(row, l, tilt), row.size());
}

std::string state_name(const RowState& st, int pegs) {
  if (st.limit == TiltLimit::LeavesHole)
    return fmt::format("peg{} leaves its hole (a tip corner reaches the mouth plane)",
                       st.tilt == Tilt::Plus ? pegs : 1);
  if (st.limit == TiltLimit::SearchLimit) return "no contact up to 1.4 rad";
  if (st.active.empty()) return "no contact";
  if (st.mode) return fmt::format("{}: {}", name_state(pair_sites(st.active), st.tilt).name,
                                  site_names(st.active));
  for (int i = 0; i < pegs; ++i)
    for (Level tip_side : {Level::Tip, Level::Mouth}) {
      // Whitney's two-point contact of one peg: one flank's tip and the other's mouth.
      const Level other = tip_side == Level::Tip ? Level::Mouth : Level::Tip;
      RowSiteSet own;
      own.insert({i, Flank::Left, tip_side});
      own.insert({i, Flank::Right, other});
      if (st.active == own)
        return fmt::format("peg{}'s own two-point contact ({})", i + 1, site_names(own));
    }
  return fmt::format("contact at {}", site_names(st.active));
}

std::vector<FrictionContact> site_contacts(const Row& row, Friction f, const Pose& pose,
                                           RowSiteSet sites) {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  std::vector<FrictionContact> out;
  for (int i = 0; i < site_count(row); ++i)
    if ((sites.bits >> i) & 1u) {
      const SiteState st = site_state(row, pose, row_site_at(i), c, s);
      out.push_back({site_name(row_site_at(i)), st.p_OC, st.n, f.mu});
    }
  return out;
}

StateWedging state_wedging(const Row& row, Friction f, const Pose& pose, RowSiteSet sites,
                           bool witness) {
  StateWedging w;
  const int count = sites.size();
  if (count < 2) {
    w.result.possible = false;
    w.result.reason = count == 0 ? "no contact" : "a single contact cannot wedge";
    return w;
  }
  if (!witness && count <= static_cast<int>(kWedgingStackContacts)) {
    // The decision alone, without names or a vector (the sweep's hot path).
    std::array<FrictionContact, kWedgingStackContacts> cs;
    const double c = std::cos(pose.theta), s = std::sin(pose.theta);
    std::size_t k = 0;
    for (int i = 0; i < site_count(row); ++i)
      if ((sites.bits >> i) & 1u) {
        const SiteState st = site_state(row, pose, row_site_at(i), c, s);
        cs[k].p = st.p_OC, cs[k].n = st.n, cs[k].mu = f.mu;
        ++k;
      }
    w.result.possible = k == 2 ? two_contact_wedging(cs[0], cs[1])
                               : wedging_possible(std::span<const FrictionContact>(cs.data(), k));
    return w;
  }
  w.contacts = site_contacts(row, f, pose, sites);
  w.result = wedging_test(w.contacts);
  return w;
}

RowDepthStates states_at_depth(const Row& row, Friction f, double l, bool witness) {
  RowDepthStates d;
  d.depth = l;
  for (Tilt t : {Tilt::Plus, Tilt::Minus}) {
    RowTiltState& r = d.tilts[t == Tilt::Plus ? 0 : 1];
    r.largest = largest_tilt(row, l, t);
    r.state = state_reached(r.largest, row.size());
    r.name = state_name(r.state, row.size());
    r.wedging = state_wedging(row, f, {r.largest.x0, l, r.largest.theta}, r.largest.active, witness);
  }
  return d;
}

void sweep_depths(const Row& row, Friction f, double lo, double hi, int samples,
                  const std::function<void(const RowDepthStates&)>& each) {
  if (!(samples >= 2)) throw InputError(fmt::format("samples must be >= 2 (got {})", samples));
  for (int i = 0; i < samples; ++i) {
    poll_cancel();
    each(states_at_depth(row, f, lo + (hi - lo) * i / (samples - 1), false));
  }
}

}  // namespace dualpeg
