// Largest tilt against an independent method, the state reached and its name,
// the forming depth, mirror symmetry of states.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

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
  // The first tilt (of the sign) where the pair stops fitting: a fine scan for
  // the first failure, then bisection.
  double largest(double l, double sign) const {
    const double top = 1.4;
    const int n = 20000;
    double prev = 0;
    for (int i = 1; i <= n; ++i) {
      // Denser near zero: θ_i = top·(i/n)^3.
      const double th = top * std::pow(static_cast<double>(i) / n, 3);
      if (!fits(l, sign * th)) {
        double a = prev, b = th;
        for (int it = 0; it < 200; ++it) {
          const double m = 0.5 * (a + b);
          (fits(l, sign * m) ? a : b) = m;
        }
        return sign * a;
      }
      prev = th;
    }
    return sign * top;
  }
};

struct Sampler {
  std::mt19937_64 rng{20261214};
  double u(double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(rng); }
  HandFit parts(bool equal_clearance) {
    HandFit p;
    p.g.mu = u(0.05, 0.8);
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
