#include "dualpeg/states.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "dualpeg/errors.hpp"
#include "dualpeg/vocabulary.hpp"
#include "scales.hpp"

namespace dualpeg {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// The search for the largest tilt stops here (80°): beyond it the parts are not
// a peg-in-hole problem any more.
constexpr double kSearchLimit = 1.4;

// The depth, finite, > 0 and in scale with the pegs by the rule of the other
// scales (scales.hpp): at depth/r = 1e300 every tilt that closes a contact is
// below round-off of 1 and the search would report "no contact".
void require_depth(double l, double r) {
  if (!std::isfinite(l)) throw InputError(fmt::format("depth must be a finite number (got {})", l));
  if (!(l > 0)) throw InputError(fmt::format("depth must be > 0 (got {})", l));
  if (const double ratio = l / r; !(ratio >= kScaleLo && ratio <= kScaleHi))
    throw InputError(fmt::format("depth = {:.3g} is out of scale with the pegs: depth/r = {:.3g} (allowed 1e-12 to "
                                 "1e12; double precision cannot resolve the tilt beyond)",
                                 l, ratio));
}
void require_tilt(double theta) {
  if (!std::isfinite(theta))
    throw InputError(fmt::format("tilt theta must be a finite number (got {})", theta));
  if (!(std::abs(theta) < std::numbers::pi / 2))
    throw InputError(fmt::format("|tilt theta| must be < pi/2 (got {})", theta));
}

// The ends of the fit interval with the sites that set them.
struct Ends {
  double lo = -kInf, hi = kInf;
  int lo_site = -1, hi_site = -1;
};
Ends ends(const std::array<OffsetBound, 8>& b) {
  Ends e;
  for (int i = 0; i < 8; ++i) {
    const auto& bi = b[static_cast<std::size_t>(i)];
    if (bi.lower && bi.x0_bound > e.lo) e.lo = bi.x0_bound, e.lo_site = i;
    if (!bi.lower && bi.x0_bound < e.hi) e.hi = bi.x0_bound, e.hi_site = i;
  }
  return e;
}

// The sites whose gap at x0 is within tol (gap = a·(x0 − bound)).
SiteSet touching_at(const std::array<OffsetBound, 8>& b, double x0, double tol) {
  SiteSet set;
  for (Site s : kAllSites) {
    const auto& bi = b[static_cast<std::size_t>(index(s))];
    if (bi.gap_per_x0 * (x0 - bi.x0_bound) <= tol) set.insert(s);
  }
  return set;
}

// The eight bounds x0_k(θ) at θ = sign·α (offset_bounds' formulas) as
// functions of α = |θ| on a step [α, α_end]: the value, slope and curvature
// at α and a bound on the third derivative over the step. With s = sin α,
// c = cos α (s ≤ s_end, c_end ≤ c ≤ 1 on the step):
//   tip    x0 = x_wall − c·x_side:  ′ = s·x_side,  ″ = c·x_side,  |‴| = s·|x_side| ≤ s_end·|x_side|;
//   mouth  x0 = x_wall + (sign·s·l − x_side)/c:  ′ = (sign·l − s·x_side)/c²,
//          ″ = N/c³ with N = 2·sign·l·s − x_side(1 + s²),
//          ‴ = (N′c + 3Ns)/c⁴ with N′ = 2c(sign·l − s·x_side), so
//          |‴| ≤ (2(l + s_end|x_side|) + 3 s_end (2l·s_end + |x_side|(1 + s_end²)))/c_end⁴.
struct Jet {
  double value = 0, slope = 0, curvature = 0, third = 0;
};
std::array<Jet, 8> bound_jets(const Parts& g, const Holes& h, double l, double sign, double a,
                              double a_end) {
  const double c = std::cos(a), s = std::sin(a);
  const double ce = std::cos(a_end), se = std::sin(a_end);
  const double st = sign * s;  // sin θ
  std::array<Jet, 8> out{};
  for (Site site : kAllSites) {
    const double xs = side_x(g, site), xw = wall_x(g, h, site), ax = std::abs(xs);
    Jet& j = out[static_cast<std::size_t>(index(site))];
    if (site.level == Level::Tip) {
      j = {xw - c * xs, s * xs, c * xs, se * ax};
    } else {
      const double n_end = 2 * l * se + ax * (1 + se * se);  // ≥ |N| on the step
      j = {xw + (st * l - xs) / c, (sign * l - s * xs) / (c * c),
           (2 * sign * l * s - xs * (1 + s * s)) / (c * c * c),
           (2 * (l + se * ax) + 3 * se * n_end) / (ce * ce * ce * ce)};
    }
  }
  return out;
}

// The largest h ≤ span with f + f′·t − m·t²/2 ≥ 0 for 0 ≤ t ≤ h (f ≥ 0): the
// step over which a width f with slope f′ and |f″| ≤ m cannot reach zero.
double safe_step(double f, double slope, double m, double span) {
  // The parabola is concave: ≥ 0 at both ends of the span, it is ≥ 0 across.
  if (f + span * (slope - m * span / 2) >= 0) return span;
  if (m <= 0) return std::min(span, f / -slope);
  const double root = std::sqrt(slope * slope + 2 * m * f);
  // The positive root of the quadratic, written without cancellation.
  const double h = slope >= 0 ? (slope + root) / m : 2 * f / (root - slope);
  return std::min(span, h);
}

std::string_view peg_word(Peg p) { return p == Peg::Left ? "left" : "right"; }

// The mode's title from the one mode table (modes.hpp) as words in a sentence:
// "Two-point inner" → "two-point inner".
std::string mode_words(Mode m) {
  std::string s(mode_title(m));
  if (!s.empty()) s[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(s[0])));
  return s;
}

}  // namespace

FitInterval fit(const Parts& g, const Holes& h, double l, double theta) {
  require_depth(l, g.r());
  require_tilt(theta);
  const auto b = offset_bounds(g, h, l, theta);
  const Ends e = ends(b);
  const double tol = touch_tolerance(g, h);
  FitInterval f;
  f.lo = e.lo;
  f.hi = e.hi;
  // A zero-width fit, missed by round-off (parts.hpp round_off): one offset.
  if (e.lo > e.hi && e.lo - e.hi <= round_off(g, h)) f.lo = f.hi = 0.5 * (e.lo + e.hi);
  f.empty = !(f.lo <= f.hi);
  const Tilt tilt = theta >= 0 ? Tilt::Plus : Tilt::Minus;
  f.in_hole = std::abs(theta) < tilt_limit_in_hole(g, l, tilt);
  if (!f.empty) {
    f.at_lo = touching_at(b, e.lo, tol);
    f.at_hi = touching_at(b, e.hi, tol);
  } else {
    const Site lo_site = kAllSites[static_cast<std::size_t>(e.lo_site)];
    const Site hi_site = kAllSites[static_cast<std::size_t>(e.hi_site)];
    f.reason = fmt::format("{} needs x0 >= {:.12g} but {} needs x0 <= {:.12g} (short by {:.6g})",
                           site_name(lo_site), e.lo, site_name(hi_site), e.hi, e.lo - e.hi);
  }
  if (!f.in_hole)
    f.reason += fmt::format("{}a tip corner of the {} peg is above the mouth plane at this tilt",
                            f.reason.empty() ? "" : "; ", theta >= 0 ? "right" : "left");
  return f;
}

namespace {
constexpr Vocabulary<TiltLimit, 3> kTiltLimits = {{{TiltLimit::Contact, "contact"},
                                                   {TiltLimit::LeavesHole, "leaves-hole"},
                                                   {TiltLimit::SearchLimit, "search-limit"}}};
static_assert(in_enum_order(kTiltLimits));
}  // namespace

std::string_view tilt_limit_name(TiltLimit l) { return name_of(kTiltLimits, l); }

LargestTilt largest_tilt(const Parts& g, const Holes& h, double l, Tilt tilt) {
  validate(g, h);
  require_depth(l, g.r());
  const double sign = tilt == Tilt::Plus ? 1.0 : -1.0;
  const double cap = std::min(tilt_limit_in_hole(g, l, tilt), kSearchLimit);

  // Certified second-order steps (file comment of states.hpp). The width is
  // the least of the 16 pair widths f = upper bound − lower bound; on a step
  // [α, α + t] each is at least f + f′·t − m·t²/2 (m bounds |f″| there), so a
  // step to the first root of that parabola cannot pass a zero of any pair,
  // however briefly it dips (issue 20: a dip 4e-7 deep and 2e-4 rad wide was
  // stepped over). The steps converge quadratically onto a simple zero and
  // by a constant factor onto a tangent one; they stop when no step is left
  // (w = 0 to round-off) or at the cap.
  // Widths within round-off of the kinematics (1e-15 of the parts' extent,
  // parts.hpp) count as 0: there the zero is reached (a step from a width
  // that is only noise would crawl by the noise).
  const double noise = 1e-15 * (g.sh + h.R1 + h.R2);
  double a = 0;
  double span = cap;  // the interval the curvature bounds are taken over
  for (int step = 0; a < cap; ++step) {
    // Far more than the steps take: 2 on average, at most 13 in 4·10^5 random
    // cases and 49 in 3·10^5 near a tangency (just deeper or shallower than l*).
    if (step == 10000)
      throw std::logic_error(fmt::format("largest_tilt: no convergence at depth {}", l));
    span = std::min(span, cap - a);
    const auto jets = bound_jets(g, h, l, sign, a, a + span);
    double t = span;
    for (int i = 0; i < 8; ++i) {
      if (side_sign(kAllSites[static_cast<std::size_t>(i)]) < 0) continue;  // a lower bound
      const Jet& up = jets[static_cast<std::size_t>(i)];
      for (int j = 0; j < 8; ++j) {
        if (side_sign(kAllSites[static_cast<std::size_t>(j)]) > 0) continue;  // an upper bound
        const Jet& lo = jets[static_cast<std::size_t>(j)];
        const double f = up.value - lo.value;
        // |f″| on the step ≤ |f″(α)| + span·(bound of |f‴|): tight where the
        // steps are short (near a tangency), so they shrink by a fixed factor.
        const double m = std::abs(up.curvature - lo.curvature) + span * (up.third + lo.third);
        t = std::min(t, safe_step(f > noise ? f : 0.0, up.slope - lo.slope, m, t));
      }
    }
    if (!(a + t > a)) break;  // at a zero of the width
    a = a + t >= cap ? cap : a + t;
    // The next curvature bounds over twice this step: wide enough not to cap
    // the step, narrow enough to stay tight.
    span = 2 * t;
  }
  LargestTilt out;
  out.tilt = tilt;
  out.theta = sign * a;
  const auto bounds = offset_bounds(g, h, l, out.theta);
  const Ends e = ends(bounds);
  const double tol = touch_tolerance(g, h);
  out.limit = a < cap || e.hi - e.lo <= tol ? TiltLimit::Contact
              : cap < kSearchLimit          ? TiltLimit::LeavesHole
                                            : TiltLimit::SearchLimit;
  out.x0 = 0.5 * (e.lo + e.hi);
  out.active = touching_at(bounds, out.x0, tol);
  return out;
}

FormingDepth forming_depth(const Parts& g, const Holes& h, double theta) {
  validate(g, h);
  require_tilt(theta);
  FormingDepth out;
  if (theta == 0) {
    out.reason = "an untilted pair fits at every depth";
    return out;
  }
  // Bound i at depth l: A_i + B_i·l with B = tan θ for a mouth site, 0 for a tip.
  const auto b0 = offset_bounds(g, h, 0.0, theta);
  const double t = std::tan(theta);
  const Tilt tilt = theta > 0 ? Tilt::Plus : Tilt::Minus;
  double l_min = std::sin(std::abs(theta)) * (g.sp / 2 + (tilt == Tilt::Plus ? g.r2 : g.r1));
  double l_max = kInf;
  const double tol = touch_tolerance(g, h);
  for (Site up : kAllSites) {
    const auto& bu = b0[static_cast<std::size_t>(index(up))];
    if (bu.lower) continue;
    for (Site lo : kAllSites) {
      const auto& bl = b0[static_cast<std::size_t>(index(lo))];
      if (!bl.lower) continue;
      const double a = bu.x0_bound - bl.x0_bound;
      const double rate = (up.level == Level::Mouth ? t : 0.0) - (lo.level == Level::Mouth ? t : 0.0);
      if (rate == 0) {
        if (a < -tol) {
          out.reason = fmt::format("{} and {} leave no offset at any depth at this tilt",
                                   site_name(up), site_name(lo));
          return out;
        }
      } else if (rate < 0) {
        l_max = std::min(l_max, a / -rate);
      } else {
        l_min = std::max(l_min, -a / rate);
      }
    }
  }
  if (!(l_max >= l_min)) {
    out.reason = fmt::format(
        "at this tilt the pair gets stuck at depth {:.6g}, before both pegs are in their holes "
        "(depth {:.6g})",
        l_max, l_min);
    return out;
  }
  out.exists = true;
  out.l = l_max;
  const auto b = offset_bounds(g, h, l_max, theta);
  const Ends e = ends(b);
  out.x0 = 0.5 * (e.lo + e.hi);
  out.active = touching_at(b, out.x0, tol);
  return out;
}

SiteSet mode_sites(Mode m, Tilt t) {
  SiteSet set;
  for (const Contact& c : mode_contacts(m, t)) set.insert(site_of(c));
  return set;
}

std::optional<Mode> paper_mode(SiteSet active, Tilt t) {
  // The sites of every mode and tilt, read once from the mode table.
  static const auto table = [] {
    std::array<std::array<SiteSet, 2>, kAllModes.size()> sets{};
    for (std::size_t m = 0; m < kAllModes.size(); ++m)
      for (Tilt tt : {Tilt::Plus, Tilt::Minus})
        sets[m][tt == Tilt::Plus ? 0 : 1] = mode_sites(kAllModes[m], tt);
    return sets;
  }();
  for (std::size_t m = 0; m < kAllModes.size(); ++m)
    if (table[m][t == Tilt::Plus ? 0 : 1] == active) return kAllModes[m];
  return std::nullopt;
}

SiteSet touching_sites(const Parts& g, const Holes& h, const Pose& pose) {
  const auto b = offset_bounds(g, h, pose.l, pose.theta);
  return touching_at(b, pose.x0, touch_tolerance(g, h));
}

State name_state(SiteSet active, Tilt tilt, TiltLimit limit) {
  State st;
  st.active = active;
  st.tilt = tilt;
  if (limit == TiltLimit::LeavesHole) {
    st.name = fmt::format("the {} peg leaves its hole (a tip corner reaches the mouth plane)",
                          tilt == Tilt::Plus ? "right" : "left");
    return st;
  }
  if (limit == TiltLimit::SearchLimit) {
    st.name = "no contact up to 1.4 rad";
    return st;
  }
  if (const auto m = paper_mode(active, tilt)) {
    st.mode = m;
    st.name = fmt::format("{} contact (paper §{})", mode_words(*m), mode_section(*m));
    return st;
  }
  for (Peg p : {Peg::Left, Peg::Right}) {
    SiteSet a, b;
    a.insert({p, Side::Inner, Level::Tip});
    a.insert({p, Side::Outer, Level::Mouth});
    b.insert({p, Side::Outer, Level::Tip});
    b.insert({p, Side::Inner, Level::Mouth});
    if (active == a || active == b) {
      st.name = fmt::format("{} peg's own two-point contact ({})", peg_word(p), site_names(active));
      return st;
    }
  }
  st.name = active.empty() ? std::string("no contact")
                           : fmt::format("contact at {}", site_names(active));
  return st;
}

std::optional<SlidingLine> state_line(const State& st, const Geometry& g, ForceRatios kq) {
  if (st.mode) return mode_line(*st.mode, st.tilt, g, kq);
  if (st.active.size() != 2) return std::nullopt;
  std::vector<Contact> cs;
  for (Site s : kAllSites)
    if (st.active.contains(s)) cs.push_back({cs.empty() ? "f1" : "f2", s.peg, s.side, s.level});
  try {
    const auto placed = place(cs, g);
    return EquilibriumSystem(placed, g.friction.mu, kq).sliding_line(g.r());
  } catch (const InputError&) {
    return std::nullopt;  // two contacts that put no constraint on M
  }
}

}  // namespace dualpeg
