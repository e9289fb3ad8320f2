#include "dualpeg/states.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numbers>

#include "dualpeg/errors.hpp"

namespace dualpeg {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// The search for the largest tilt stops here (80°): beyond it the parts are not
// a peg-in-hole problem any more.
constexpr double kSearchLimit = 1.4;

void require_depth(double l) {
  if (!std::isfinite(l)) throw InputError(fmt::format("depth must be a finite number (got {})", l));
  if (!(l > 0)) throw InputError(fmt::format("depth must be > 0 (got {})", l));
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

double width(const Geometry& g, const Holes& h, double l, double theta) {
  const Ends e = ends(offset_bounds(g, h, l, theta));
  return e.hi - e.lo;
}

// A bound on |dw/dθ| for |θ| ≤ theta_hi: a tip bound is x_wall − cos θ·x_side
// (derivative ≤ X·sin θ), a mouth bound x_wall + l·tan θ − x_side/cos θ
// (derivative ≤ (l + X·sin θ)/cos²θ), X = the largest |x_side|; w = min − max
// of such bounds, so |w′| ≤ twice the largest of them.
double width_slope_bound(const Geometry& g, double l, double theta_hi) {
  const double X = g.sp / 2 + std::max(g.r1, g.r2);
  const double s = std::sin(theta_hi), c = std::cos(theta_hi);
  return 2 * std::max(X * s, (l + X * s) / (c * c));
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

FitInterval fit(const Geometry& g, const Holes& h, double l, double theta) {
  require_depth(l);
  require_tilt(theta);
  const auto b = offset_bounds(g, h, l, theta);
  const Ends e = ends(b);
  const double tol = touch_tolerance(g, h);
  FitInterval f;
  f.lo = e.lo;
  f.hi = e.hi;
  f.empty = !(e.lo <= e.hi);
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

std::string_view tilt_limit_name(TiltLimit l) {
  switch (l) {
    case TiltLimit::Contact: return "contact";
    case TiltLimit::LeavesHole: return "leaves-hole";
    case TiltLimit::SearchLimit: return "search-limit";
  }
  return "";
}

LargestTilt largest_tilt(const Geometry& g, const Holes& h, double l, Tilt tilt) {
  validate(g, h);
  require_depth(l);
  const double sign = tilt == Tilt::Plus ? 1.0 : -1.0;
  const double cap = std::min(tilt_limit_in_hole(g, l, tilt), kSearchLimit);
  const double scale = g.sh + h.R1 + h.R2;
  const double converged = 1e-7 * scale;  // then a bracketed polish to round-off
  const auto w = [&](double a) { return width(g, h, l, sign * a); };

  LargestTilt out;
  out.tilt = tilt;
  out.limit = TiltLimit::Contact;
  // Certified steps (file comment of states.hpp): on [θ, θ + Δ] with
  // Δ ≤ w(θ)/L, w cannot reach 0 because |w′| ≤ L there.
  double a = 0, wa = std::max(w(0.0), 0.0);
  for (int step = 0; step < 10000 && wa > converged; ++step) {
    const double reach = std::min(cap, a + 2 * wa / width_slope_bound(g, l, a));
    const double delta = std::min(wa / width_slope_bound(g, l, reach), reach - a);
    if (a + delta >= cap) {
      a = cap;
      wa = w(cap);
      break;
    }
    a += delta;
    wa = w(a);
  }
  if (a >= cap && wa > converged) {
    out.limit = cap < kSearchLimit ? TiltLimit::LeavesHole : TiltLimit::SearchLimit;
  } else if (wa > 0) {
    // Polish: w(a) > 0 is tiny; bracket the zero just ahead and close it by
    // regula falsi to round-off.
    // |w′| ≈ L/2 at a simple zero, so 4·w/L is just past it; double until it is.
    double b = std::min(cap, a + 4 * wa / width_slope_bound(g, l, std::min(cap, 2 * a)));
    double wb = w(b);
    for (int expand = 0; expand < 60 && wb > 0 && b < cap; ++expand) {
      const double step = 2 * (b - a);
      a = b, wa = wb;
      b = std::min(cap, a + step);
      wb = w(b);
    }
    if (wb > 0) {
      a = b, wa = wb;
      out.limit = cap < kSearchLimit ? TiltLimit::LeavesHole : TiltLimit::SearchLimit;
    } else {
      // Illinois (regula falsi halving the weight of a stale end), a bisection
      // whenever the bracket fails to halve; w = 0 counts as fitting. Stops at
      // round-off of θ or of w.
      const double w_floor = 1e-15 * scale;
      int stale = 0;
      double last_width = b - a;
      for (int it = 0; it < 200 && b - a > 4 * std::numeric_limits<double>::epsilon() * b; ++it) {
        double m = (a * wb - b * wa) / (wb - wa);
        if (!(m > a && m < b) || stale >= 3) m = 0.5 * (a + b), stale = 0;
        const double wm = w(m);
        if (wm >= 0) {
          a = m, wa = wm;
          wb /= 2;  // Illinois: the end that stayed weighs less
          if (wm <= w_floor) break;
        } else {
          b = m, wb = wm;
          wa /= 2;
        }
        if (b - a > 0.5 * last_width) ++stale;
        else stale = 0, last_width = b - a;
      }
    }
  }
  out.theta = sign * a;
  const auto bounds = offset_bounds(g, h, l, out.theta);
  const Ends e = ends(bounds);
  out.x0 = 0.5 * (e.lo + e.hi);
  out.active = touching_at(bounds, out.x0, touch_tolerance(g, h));
  return out;
}

FormingDepth forming_depth(const Geometry& g, const Holes& h, double theta) {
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

SiteSet touching_sites(const Geometry& g, const Holes& h, const Pose& pose) {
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
    return EquilibriumSystem(placed, g.mu, kq).sliding_line(g.r());
  } catch (const InputError&) {
    return std::nullopt;  // two contacts that put no constraint on M
  }
}

}  // namespace dualpeg
