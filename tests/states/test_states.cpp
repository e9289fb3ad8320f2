// Largest tilt against an independent method, the state reached and its name,
// the forming depth, mirror symmetry of states.
#include <catch2/catch.hpp>

#include "brute_tilt.hpp"
#include <cmath>
#include <iomanip>
#include <random>
#include <vector>

#include "dualpeg/errors.hpp"
#include "dualpeg/states.hpp"

using namespace dualpeg;

namespace {

// The test's own derivation of the fit (independent of parts.cpp): with
// c = cos θ, s = sin θ the eight gaps ≥ 0 read, written as bounds on x0,
//   left.outer.tip    x0 ≥ c(Sp/2 + r1) − Sh/2 − R1
//   right.inner.tip   x0 ≥ Sh/2 − R2 − c(Sp/2 − r2)
//   left.outer.mouth  x0 ≥ (Sp/2 + r1 + s·l)/c − Sh/2 − R1
//   right.inner.mouth x0 ≥ Sh/2 − R2 + (s·l − Sp/2 + r2)/c
//   left.inner.tip    x0 ≤ R1 − Sh/2 + c(Sp/2 − r1)
//   right.outer.tip   x0 ≤ Sh/2 + R2 − c(Sp/2 + r2)
//   left.inner.mouth  x0 ≤ R1 − Sh/2 + (s·l + Sp/2 − r1)/c
//   right.outer.mouth x0 ≤ Sh/2 + R2 + (s·l − Sp/2 − r2)/c
// and both pegs are in their holes while every tip corner is below the mouth
// plane: l − s·x > 0 for the corners x = ±(Sp/2 + r).
struct HandFit {
  Geometry g;
  Holes h;
  double width(double l, double th) const {
    const double c = std::cos(th), s = std::sin(th), hs = g.sh / 2, hp = g.sp / 2;
    const double lo = std::max({c * (hp + g.r1) - hs - h.R1, hs - h.R2 - c * (hp - g.r2),
                                (hp + g.r1 + s * l) / c - hs - h.R1,
                                hs - h.R2 + (s * l - hp + g.r2) / c});
    const double hi = std::min({h.R1 - hs + c * (hp - g.r1), hs + h.R2 - c * (hp + g.r2),
                                h.R1 - hs + (s * l + hp - g.r1) / c,
                                hs + h.R2 + (s * l - hp - g.r2) / c});
    return hi - lo;
  }
  bool in_holes(double l, double th) const {
    const double s = std::sin(th);
    return l - s * (g.sp / 2 + g.r2) > 0 && l + s * (g.sp / 2 + g.r1) > 0;
  }
  bool fits(double l, double th) const { return in_holes(l, th) && width(l, th) >= 0; }
  // The brute-force largest tilt (brute_tilt.hpp).
  double largest(double l, double sign) const {
    return dualpeg_test::first_misfit_tilt([&](double th) { return fits(l, th); }, sign);
  }
};

struct Sampler {
  std::mt19937_64 rng{20261214};
  double u(double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(rng); }
  HandFit parts(bool equal_clearance) {
    HandFit p;
    p.g.friction.mu = u(0.05, 0.8);
    p.g.r1 = u(1, 10);
    p.g.r2 = u(1, 10);
    p.g.sp = p.g.r1 + p.g.r2 + u(1, 40);
    const double c1 = u(0.002, 0.1), c2 = equal_clearance ? c1 : u(0.002, 0.1);
    p.h = {p.g.r1 + c1, p.g.r2 + c2};
    p.g.sh = p.g.sp + u(-0.95, 0.95) * (c1 + c2);
    p.g.l = 1;
    return p;
  }
};

// An exact first-zero search, independent of states.cpp's stepping: every
// pair width f = upper − lower of the hand fit's bounds has the form
// A + B·c + (C + D·s)/c (tip bounds α0 + α1·c, mouth bounds α0 + (α2 + l·s)/c),
// and with t = tan(θ/2) the polynomial P(t) = (1 + t²)²·c·f
//   = A(1 − t⁴) + B(1 − t²)² + C(1 + t²)² + 2D·t(1 + t²)
// has the sign of f for |θ| < π/2. Its sign changes are isolated exactly by
// recursion on the derivatives (P is monotone between the sign changes of P′)
// and bisected in long double; the fit closes at the first place where some
// pair's P turns negative, however briefly.
using Poly = std::vector<long double>;  // coefficients, constant first

long double eval(const Poly& p, long double x) {
  long double v = 0;
  for (auto it = p.rbegin(); it != p.rend(); ++it) v = v * x + *it;
  return v;
}

// The points in (lo, hi) where p changes sign (from < 0 to ≥ 0 or back), sorted.
std::vector<long double> sign_changes(const Poly& p, long double lo, long double hi) {
  if (p.size() <= 1) return {};
  Poly dp;
  for (std::size_t k = 1; k < p.size(); ++k) dp.push_back(static_cast<long double>(k) * p[k]);
  std::vector<long double> cuts = {lo};
  for (long double x : sign_changes(dp, lo, hi)) cuts.push_back(x);
  cuts.push_back(hi);
  std::vector<long double> out;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    long double a = cuts[k], b = cuts[k + 1];
    const bool neg_a = eval(p, a) < 0;
    if (neg_a == (eval(p, b) < 0)) continue;
    for (int it = 0; it < 200; ++it) {
      const long double m = (a + b) / 2;
      if (m <= a || m >= b) break;
      ((eval(p, m) < 0) == neg_a ? a : b) = m;
    }
    out.push_back(b);  // the first point of the other sign
  }
  return out;
}

struct ExactTilt {
  double theta = 0;  // |θ| where the fit closes, or the cap
  double cap = 0;    // where a tip corner reaches the mouth plane (or 1.4 rad)
  bool contact = false;
  SiteSet pair;  // the pair that closes first
};

// The first |θ| of the sign at which some pair width falls below `below`
// (0: where the fit closes), or the cap. Bounds as {α0, α1, α2, α3}:
// α0 + α1·c + (α2 + α3·s)/c (HandFit's comment); f − below has the polynomial
// P − below·(1 − t⁴).
ExactTilt exact_largest(const HandFit& p, double l, double sign, double below = 0) {
  const Geometry& g = p.g;
  const Holes& h = p.h;
  const long double hp = g.sp / 2.0L, hs = g.sh / 2.0L, L = l;
  struct Bound {
    const char* site;
    std::array<long double, 4> a;
  };
  const Bound lower[] = {{"left.outer.tip", {-hs - h.R1, hp + g.r1, 0, 0}},
                         {"right.inner.tip", {hs - h.R2, -(hp - g.r2), 0, 0}},
                         {"left.outer.mouth", {-hs - h.R1, 0, hp + g.r1, L}},
                         {"right.inner.mouth", {hs - h.R2, 0, -hp + g.r2, L}}};
  const Bound upper[] = {{"left.inner.tip", {h.R1 - hs, hp - g.r1, 0, 0}},
                         {"right.outer.tip", {hs + h.R2, -(hp + g.r2), 0, 0}},
                         {"left.inner.mouth", {h.R1 - hs, 0, hp - g.r1, L}},
                         {"right.outer.mouth", {hs + h.R2, 0, -hp - g.r2, L}}};
  // Both pegs in their holes: the rising outer tip corner stays below the mouths.
  const double reach = g.sp / 2 + (sign > 0 ? g.r2 : g.r1);
  const double cap = std::min(l < reach ? std::asin(l / reach) : 2.0, 1.4);
  const long double u_cap = std::tan(cap / 2.0L);
  ExactTilt out{cap, cap, false, {}};
  long double best = u_cap;
  for (const Bound& up : upper)
    for (const Bound& lo : lower) {
      const long double A = up.a[0] - lo.a[0], B = up.a[1] - lo.a[1], C = up.a[2] - lo.a[2],
                        D = up.a[3] - lo.a[3];
      // P(σu) for θ = σ·α, u = tan(α/2) ≥ 0.
      Poly q = {A + B + C - below, 2 * D * sign, 2 * C - 2 * B, 2 * D * sign, B + C - A + below};
      long double first = -1;
      if (eval(q, 0) < 0) first = 0;
      for (long double x : sign_changes(q, 0, best))
        if (first < 0 && eval(q, x) < 0) first = x;
      if (first >= 0 && first < best) {
        best = first;
        out.contact = true;
        out.pair = {};
        out.pair.insert(parse_site(up.site));
        out.pair.insert(parse_site(lo.site));
      }
    }
  if (out.contact) out.theta = static_cast<double>(2 * std::atan(best));
  return out;
}

SiteSet sites(std::initializer_list<const char*> names) {
  SiteSet s;
  for (const char* n : names) s.insert(parse_site(n));
  return s;
}

}  // namespace

TEST_CASE("largest tilt agrees with an independent scan-and-bisect on the hand fit", "[states]") {
  Sampler rnd;
  int contact = 0, leaves = 0;
  for (int i = 0; i < 300; ++i) {
    const HandFit p = rnd.parts(i % 2 == 0);
    const double l = rnd.u(0.05, 30);
    for (Tilt t : {Tilt::Plus, Tilt::Minus}) {
      const LargestTilt lt = largest_tilt(p.g, p.h, l, t);
      const double expect = p.largest(l, t == Tilt::Plus ? 1 : -1);
      INFO("i = " << i << " l = " << l << " tilt " << tilt_sign(t));
      CHECK(std::abs(lt.theta - expect) <= 1e-10 * std::abs(expect) + 1e-14);
      (lt.limit == TiltLimit::Contact ? contact : leaves)++;
      if (lt.limit == TiltLimit::Contact) CHECK(lt.active.size() >= 2);
    }
  }
  // Both limits were exercised.
  CHECK(contact > 100);
  CHECK(leaves > 10);
}

// Issue 20, item 11a: just deeper than the depth l* where a rising peg's own
// pair first closes, that pair's width dips below zero over a narrow window of
// tilts (by 1e-7 mm over 2e-4 rad at the issue's parts) and the search stepped
// over it. Here the exact search above locates l* and the first zero at depths
// l*·(1 ± δ), δ from 1e-9 to 1e-4, at the issue's parts and at random ones.
TEST_CASE("largest tilt does not step over a narrow closed window (issue 20 item 11a)", "[states]") {
  HandFit issue;
  issue.g.friction.mu = 0.4143;
  issue.g.r1 = 4.227;
  issue.g.r2 = 4.1099;
  issue.g.sp = 37.9449;
  issue.g.sh = 37.940604;
  issue.g.l = 1;
  issue.h = {4.232783, 4.141432};
  // The issue's command: tilt − at depth 0.9367254 closes at 0.024613, in the
  // left peg's own pair (it was reported at −0.035303, two-point outer).
  {
    const LargestTilt lt = largest_tilt(issue.g, issue.h, 0.9367254, Tilt::Minus);
    const ExactTilt ex = exact_largest(issue, 0.9367254, -1);
    REQUIRE(ex.contact);
    CHECK(ex.pair == sites({"left.inner.mouth", "left.outer.tip"}));
    CHECK(std::abs(ex.theta - 0.024613) < 5e-7);
    CHECK(lt.theta == Approx(-ex.theta).epsilon(1e-9));
    CHECK(lt.limit == TiltLimit::Contact);
    CHECK(lt.active == ex.pair);
  }
  const auto check_band = [](const HandFit& p, int& windows) {
    for (double sign : {1.0, -1.0})
      for (const char* up : {"left.inner.mouth", "left.inner.tip", "right.outer.mouth", "right.outer.tip"})
        for (const char* lo : {"left.outer.tip", "left.outer.mouth", "right.inner.tip", "right.inner.mouth"}) {
          const SiteSet pair = sites({up, lo});
          if (site_names(pair).find("left") != std::string::npos &&
              site_names(pair).find("right") != std::string::npos)
            continue;  // a peg's own pairs only
          // l* by bisection on "this pair closes below the cap" (its width
          // falls with depth at the rising peg, so this is monotone in l).
          const auto closes = [&](double l) {
            HandFit only = p;
            const ExactTilt ex = exact_largest(only, l, sign);
            return ex.contact && ex.pair == pair;
          };
          double a = 0.01, b = 0.01;
          while (!closes(b) && b < 200) b *= 1.5;
          if (!closes(b) || closes(a)) continue;
          for (int it = 0; it < 200 && b - a > 1e-15 * b; ++it) {
            const double m = 0.5 * (a + b);
            (closes(m) ? b : a) = m;
          }
          for (double delta : {1e-9, 1e-8, 1e-7, 1e-6, 3e-6, 1e-5, 2e-5, 3e-5, 1e-4})
            for (double side : {1.0, -1.0}) {
              const double l = b * (1 + side * delta);
              const Tilt t = sign > 0 ? Tilt::Plus : Tilt::Minus;
              const LargestTilt lt = largest_tilt(p.g, p.h, l, t);
              const ExactTilt ex = exact_largest(p, l, sign);
              INFO(std::setprecision(17) << "pair " << site_names(pair) << " tilt " << tilt_sign(t) << " l* = " << b
                           << " l = " << l << " exact " << ex.theta << " got " << lt.theta);
              // Between the first tilt where the width falls below +ε and the
              // first where it falls below −ε (ε = 1e-13 of the extent, a few
              // hundred times the round-off of the widths): not stopped early,
              // and no closed window deeper than round-off stepped over. (Near
              // a tangency the width is flat, so round-off moves its zero.)
              const double extent = p.g.sh + p.h.R1 + p.h.R2, eps = 1e-13 * extent;
              const double first = exact_largest(p, l, sign, eps).theta;
              const double last = exact_largest(p, l, sign, -eps).theta;
              CHECK(std::abs(lt.theta) >= first * (1 - 1e-12));
              CHECK(std::abs(lt.theta) <= last * (1 + 1e-12));
              if (lt.limit == TiltLimit::Contact) {
                CHECK(lt.active.size() >= 2);
                // A clear crossing: the pair found by the exact search touches.
                if (ex.contact && last - first < 1e-9 * ex.theta)
                  CHECK((lt.active.bits & ex.pair.bits) == ex.pair.bits);
              } else {
                // The cap, with the fit still open by more than the touch
                // tolerance (1e-9 of the extent, parts.hpp).
                CHECK(std::abs(lt.theta) == Approx(ex.cap).epsilon(1e-15));
                CHECK(p.width(l, lt.theta) > 1e-9 * extent);
              }
              windows += ex.contact && ex.pair == pair;
            }
        }
  };
  int windows = 0;
  check_band(issue, windows);
  CHECK(windows >= 9);
  Sampler rnd;
  for (int i = 0; i < 40; ++i) check_band(rnd.parts(i % 4 == 0), windows);
  CHECK(windows > 300);
}

TEST_CASE("the default outer geometry with holes reaches two-point outer contact", "[states]") {
  const Geometry g = default_geometry(Mode::TwoPointOuter);  // Sp = 30, Sh = 29.98, d = 10
  const Holes h{5.025, 5.025};                               // D = 10.05
  const LargestTilt plus = largest_tilt(g, h, 5.0, Tilt::Plus);
  const State st = name_state(plus.active, Tilt::Plus, plus.limit);
  REQUIRE(st.mode);
  CHECK(*st.mode == Mode::TwoPointOuter);
  CHECK(st.active == sites({"left.outer.mouth", "right.outer.tip"}));
  // Small angle, docs eq. 6: θ·l ≈ c1 + c2 + (Sh − Sp) = 0.05 − 0.02.
  CHECK(std::abs(plus.theta - 0.03 / 5) < 1e-5);
  const LargestTilt minus = largest_tilt(g, h, 5.0, Tilt::Minus);
  const State sm = name_state(minus.active, Tilt::Minus, minus.limit);
  REQUIRE(sm.mode);
  CHECK(*sm.mode == Mode::TwoPointOuter);
  CHECK(sm.active == sites({"left.outer.tip", "right.outer.mouth"}));
  // Its line is the paper mode's line.
  Geometry at = g;
  at.l = 5;
  const auto line = state_line(st, at);
  REQUIRE(line);
  CHECK(line->slope == mode_line(Mode::TwoPointOuter, Tilt::Plus, at).slope);
}

TEST_CASE("at shallow depth the deeper peg's own two-point contact limits the tilt, "
          "three-point outer in between",
          "[states]") {
  const Geometry g = default_geometry(Mode::TwoPointOuter);
  const Holes h{5.025, 5.025};
  const State shallow = [&] {
    const LargestTilt lt = largest_tilt(g, h, 0.8, Tilt::Plus);
    return name_state(lt.active, Tilt::Plus, lt.limit);
  }();
  CHECK_FALSE(shallow.mode);
  CHECK(shallow.active == sites({"left.inner.tip", "left.outer.mouth"}));
  CHECK(shallow.name.find("left peg's own two-point contact") == 0);
  // A non-paper two-contact state still has a sliding line.
  Geometry at = g;
  at.l = 0.8;
  CHECK(state_line(shallow, at).has_value());
  // Between the two branches lies the depth where both pairs close together:
  // the paper's three-point outer sites. Bisect on which pair is active.
  double a = 0.8, b = 5.0;
  for (int it = 0; it < 100; ++it) {
    const double m = 0.5 * (a + b);
    const LargestTilt lt = largest_tilt(g, h, m, Tilt::Plus);
    (lt.active.contains(parse_site("left.inner.tip")) ? a : b) = m;
  }
  const LargestTilt at_cross = largest_tilt(g, h, a, Tilt::Plus);
  const State st = name_state(at_cross.active, Tilt::Plus);
  REQUIRE(st.mode);
  CHECK(*st.mode == Mode::ThreePointOuter);
}

TEST_CASE("mirroring the parts mirrors the state", "[states][mirror]") {
  Sampler rnd;
  for (int i = 0; i < 200; ++i) {
    const HandFit p = rnd.parts(false);
    const double l = rnd.u(0.2, 20);
    Geometry gm = p.g;
    std::swap(gm.r1, gm.r2);
    const Holes hm{p.h.R2, p.h.R1};
    for (Tilt t : {Tilt::Plus, Tilt::Minus}) {
      const Tilt tm = t == Tilt::Plus ? Tilt::Minus : Tilt::Plus;
      const LargestTilt a = largest_tilt(p.g, p.h, l, t), b = largest_tilt(gm, hm, l, tm);
      CHECK(std::abs(a.theta + b.theta) <= 1e-12 * std::abs(a.theta) + 1e-15);
      CHECK(std::abs(a.x0 + b.x0) <= 1e-9);
      SiteSet mirrored_a;
      for (Site s : kAllSites)
        if (a.active.contains(s)) mirrored_a.insert(mirrored(s));
      CHECK(mirrored_a == b.active);
      const State sa = name_state(a.active, t, a.limit), sb = name_state(b.active, tm, b.limit);
      CHECK(sa.mode == sb.mode);
    }
  }
}

TEST_CASE("forming depth: the deepest fit at a tilt, exact", "[states]") {
  Sampler rnd;
  for (int i = 0; i < 200; ++i) {
    const HandFit p = rnd.parts(i % 3 == 0);
    const double theta = (i % 2 ? 1 : -1) * rnd.u(1e-4, 0.02);
    const FormingDepth f = forming_depth(p.g, p.h, theta);
    if (!f.exists) continue;
    // Just shallower it fits, just deeper it does not (the hand fit).
    CHECK(p.width(f.l, theta) == Approx(0).margin(1e-11));
    CHECK(p.width(f.l * (1 - 1e-6), theta) > 0);
    CHECK(p.width(f.l * (1 + 1e-6), theta) < 0);
    // The largest tilt at that depth is θ itself (when contact limits it).
    const LargestTilt lt = largest_tilt(p.g, p.h, f.l, theta > 0 ? Tilt::Plus : Tilt::Minus);
    if (lt.limit == TiltLimit::Contact) CHECK(std::abs(lt.theta - theta) <= 1e-9 * std::abs(theta));
  }
}

TEST_CASE("state names", "[states]") {
  CHECK(name_state(sites({"left.inner.tip", "right.inner.mouth"}), Tilt::Plus).mode ==
        Mode::TwoPointInner);
  CHECK(name_state(sites({"right.inner.tip", "left.inner.mouth"}), Tilt::Minus).mode ==
        Mode::TwoPointInner);
  CHECK(name_state(sites({"left.outer.mouth", "left.inner.tip", "right.inner.mouth",
                          "right.outer.tip"}),
                   Tilt::Plus)
            .mode == Mode::FourPoint);
  const State own = name_state(sites({"right.outer.tip", "right.inner.mouth"}), Tilt::Plus);
  CHECK_FALSE(own.mode);
  CHECK(own.name == "right peg's own two-point contact (right.inner.mouth + right.outer.tip)");
  CHECK(name_state(sites({"left.outer.tip", "right.outer.tip", "left.inner.tip"}), Tilt::Plus)
            .name == "contact at left.inner.tip + left.outer.tip + right.outer.tip");
  CHECK(name_state({}, Tilt::Plus, TiltLimit::LeavesHole).name.find("right peg leaves") !=
        std::string::npos);
}
