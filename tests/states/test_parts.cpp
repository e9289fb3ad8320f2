// Parts and pose: gaps at poses whose rotation the test computes by hand, their
// signs, the fit interval, mirror symmetry and bad input.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "dualpeg/errors.hpp"
#include "dualpeg/states.hpp"

using namespace dualpeg;
using Catch::Matchers::Contains;

namespace {

// Unequal pegs and clearances so that no two formulas coincide by accident.
Geometry pegs() {
  Geometry g;
  g.friction.mu = 0.3;
  g.l = 5;
  g.r1 = 5;
  g.r2 = 4;
  g.sp = 30;
  g.sh = 30.01;
  return g;
}
constexpr Holes kHoles{5.03, 4.02};

Site site(std::string_view name) { return parse_site(name); }

}  // namespace

TEST_CASE("gaps at a hand-rotated pose", "[parts]") {
  const Geometry g = pegs();
  const Pose pose{0.003, 5.0, 0.01};
  // The rotation written out: p_H = (x0, l) + [c s; -s c]·p_P. Going up the
  // pegs, (0, -1) in P, is (-s, -c) in H: toward -x for theta > 0.
  const double c = std::cos(0.01), s = std::sin(0.01);
  const auto H = [&](double x, double z) { return std::pair{0.003 + c * x + s * z, 5.0 - s * x + c * z}; };
  const auto P = [&](double x, double z) {  // inverse: R^T ((x, z) - (x0, l))
    const double dx = x - 0.003, dz = z - 5.0;
    return std::pair{c * dx - s * dz, s * dx + c * dz};
  };
  // Tip corners: left peg's sides at x_P = -15 -/+ 5, right's at 15 -/+ 4;
  // walls at -15.005 -/+ 5.03 and 15.005 -/+ 4.02. Gap = horizontal distance
  // in H, positive when the corner is inside the hole.
  const double lot = H(-20, 0).first - (-15.005 - 5.03);
  const double lit = (-15.005 + 5.03) - H(-10, 0).first;
  const double rit = H(11, 0).first - (15.005 - 4.02);
  const double rot = (15.005 + 4.02) - H(19, 0).first;
  // Mouth edges (wall, 0) in H, seen in P, against the sides x_P = const.
  const double lom = -20 - P(-15.005 - 5.03, 0).first;
  const double lim = P(-15.005 + 5.03, 0).first - (-10);
  const double rim = 11 - P(15.005 - 4.02, 0).first;
  const double rom = P(15.005 + 4.02, 0).first - 19;
  const auto close = [](double a, double b) { return std::abs(a - b) <= 1e-13; };
  CHECK(close(site_state(g, kHoles, pose, site("left.outer.tip")).gap, lot));
  CHECK(close(site_state(g, kHoles, pose, site("left.inner.tip")).gap, lit));
  CHECK(close(site_state(g, kHoles, pose, site("right.inner.tip")).gap, rit));
  CHECK(close(site_state(g, kHoles, pose, site("right.outer.tip")).gap, rot));
  CHECK(close(site_state(g, kHoles, pose, site("left.outer.mouth")).gap, lom));
  CHECK(close(site_state(g, kHoles, pose, site("left.inner.mouth")).gap, lim));
  CHECK(close(site_state(g, kHoles, pose, site("right.inner.mouth")).gap, rim));
  CHECK(close(site_state(g, kHoles, pose, site("right.outer.mouth")).gap, rom));
  // At this pose the left peg's upper part leans on the left mouth edge: that
  // gap is negative (penetration), the right peg's tip is clear.
  CHECK(lom < 0);
  CHECK(rot > 0);

  SECTION("positions and normals") {
    const SiteState tip = site_state(g, kHoles, pose, site("right.outer.tip"));
    CHECK(tip.p_OC.x() == 19);
    CHECK(tip.p_OC.y() == 0);
    // The right outer wall pushes toward -x in H: (-1, 0) in H is (-c, -s) in P.
    CHECK(std::abs(tip.n.x() + c) < 1e-15);
    CHECK(std::abs(tip.n.y() + s) < 1e-15);
    const SiteState mouth = site_state(g, kHoles, pose, site("left.outer.mouth"));
    CHECK(mouth.p_OC.x() == -20);
    CHECK(std::abs(mouth.p_OC.y() - P(-20.035, 0).second) < 1e-13);
    CHECK(mouth.n == Eigen::Vector2d(1, 0));  // perpendicular to the tilted side
    CHECK(std::abs(mouth.p_H.y() - H(mouth.p_OC.x(), mouth.p_OC.y()).second) < 1e-13);
  }
}

TEST_CASE("a gap is affine in x0 with slope -+1 (tip) or -+cos(theta) (mouth)", "[parts]") {
  const Geometry g = pegs();
  for (double theta : {-0.02, 0.0, 0.013})
    for (Site s : kAllSites) {
      const double a = site_state(g, kHoles, {0.0, 3.0, theta}, s).gap;
      const double b = site_state(g, kHoles, {0.001, 3.0, theta}, s).gap;
      const double slope = (b - a) / 0.001;
      const double expect = (s.level == Level::Tip ? 1.0 : std::cos(theta));
      CHECK(std::abs(std::abs(slope) - expect) < 1e-9);
      // Moving toward the wall closes the gap: the outer side of the left peg
      // and the inner side of the right one face -x.
      const bool faces_minus_x = (s.peg == Peg::Left) == (s.side == Side::Outer);
      CHECK((slope > 0) == faces_minus_x);
    }
}

TEST_CASE("untilted and centred, every gap is the clearance on its side", "[parts]") {
  Geometry g = pegs();
  g.sh = g.sp;
  const auto gp = gaps(g, kHoles, {0.0, 2.0, 0.0});
  for (Site s : kAllSites)
    CHECK(std::abs(gp[static_cast<std::size_t>(index(s))] -
                   (s.peg == Peg::Left ? 0.03 : 0.02)) < 1e-13);
}

TEST_CASE("mirroring the parts mirrors every gap", "[parts][mirror]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<> u(0, 1);
  for (int i = 0; i < 200; ++i) {
    Geometry g = pegs();
    g.r1 = 2 + 6 * u(rng), g.r2 = 2 + 6 * u(rng);
    g.sp = g.r1 + g.r2 + 5 + 30 * u(rng);
    const Holes h{g.r1 + 0.05 * u(rng) + 1e-3, g.r2 + 0.05 * u(rng) + 1e-3};
    g.sh = g.sp + 0.02 * (u(rng) - 0.5);
    const Pose pose{0.01 * (u(rng) - 0.5), 0.5 + 10 * u(rng), 0.02 * (u(rng) - 0.5)};
    Geometry gm = g;
    std::swap(gm.r1, gm.r2);
    const Holes hm{h.R2, h.R1};
    const Pose pm{-pose.x0, pose.l, -pose.theta};
    for (Site s : kAllSites) {
      const SiteState a = site_state(g, h, pose, s), b = site_state(gm, hm, pm, mirrored(s));
      CHECK(std::abs(a.gap - b.gap) < 1e-12);
      CHECK(std::abs(a.p_OC.x() + b.p_OC.x()) < 1e-12);
      CHECK(std::abs(a.p_OC.y() - b.p_OC.y()) < 1e-12);
      CHECK(std::abs(a.n.x() + b.n.x()) < 1e-15);
      CHECK(std::abs(a.n.y() - b.n.y()) < 1e-15);
    }
  }
}

TEST_CASE("fit interval: the offsets with no negative gap, touching at the ends", "[parts][fit]") {
  const Geometry g = pegs();
  const double theta = 0.0015, l = 4;
  const FitInterval f = fit(g, kHoles, l, theta);
  REQUIRE_FALSE(f.empty);
  REQUIRE(f.lo < f.hi);
  const double tol = touch_tolerance(g, kHoles);
  const auto min_gap = [&](double x0) {
    double m = 1e300;
    for (double v : gaps(g, kHoles, {x0, l, theta})) m = std::min(m, v);
    return m;
  };
  CHECK(std::abs(min_gap(f.lo)) <= tol);
  CHECK(std::abs(min_gap(f.hi)) <= tol);
  CHECK(min_gap(0.5 * (f.lo + f.hi)) > 0);
  CHECK(min_gap(f.lo - 1e-6) < 0);
  CHECK(min_gap(f.hi + 1e-6) < 0);
  for (Site s : kAllSites) {
    CHECK(f.at_lo.contains(s) == (std::abs(site_state(g, kHoles, {f.lo, l, theta}, s).gap) <= tol));
    CHECK(f.at_hi.contains(s) == (std::abs(site_state(g, kHoles, {f.hi, l, theta}, s).gap) <= tol));
  }
  // Tilted too far: empty, and the reason names the two sites.
  const FitInterval e = fit(g, kHoles, l, 0.05);
  CHECK(e.empty);
  CHECK_THAT(e.reason, Contains("needs x0 >=") && Contains("needs x0 <="));
}

TEST_CASE("bad parts and poses are refused naming the field", "[parts][input]") {
  const Geometry g = pegs();
  CHECK_THROWS_WITH(validate(g, Holes{5.0, 4.02}), Contains("R1") && Contains("larger than"));
  CHECK_THROWS_WITH(validate(g, Holes{5.03, 3.9}), Contains("R2") && Contains("larger than"));
  Geometry close = g;
  close.sp = 9.5, close.sh = 9.5;
  close.r1 = close.r2 = 4.7;
  CHECK_THROWS_WITH(validate(close, Holes{4.8, 4.8}), Contains("overlap"));
  Geometry miss = g;
  miss.sh = 30.1;
  CHECK_THROWS_WITH(validate(miss, kHoles), Contains("do not fit") && Contains("by 0.05"));
  CHECK_THROWS_WITH(validate(g, Holes{std::nan(""), 4.02}), Contains("R1"));
  CHECK_THROWS_WITH(fit(g, kHoles, 0.0, 0.001), Contains("depth"));
  CHECK_THROWS_WITH(fit(g, kHoles, -1.0, 0.001), Contains("depth"));
  CHECK_THROWS_WITH(fit(g, kHoles, std::nan(""), 0.001), Contains("depth"));
  CHECK_THROWS_WITH(fit(g, kHoles, 1.0, std::numbers::pi / 2), Contains("tilt"));
  CHECK_THROWS_WITH(fit(g, kHoles, 1.0, std::nan("")), Contains("tilt"));
  CHECK_THROWS_WITH(validate(Pose{0, 1, 2.0}), Contains("tilt"));
  CHECK_THROWS_WITH(validate(Pose{std::nan(""), 1, 0}), Contains("x0"));
  CHECK_THROWS_WITH(largest_tilt(g, kHoles, 0.0, Tilt::Plus), Contains("depth"));
  // A depth out of scale with the pegs (depth/r outside 1e-12 .. 1e12, r the mean radius):
  // at 1e300 the search used to answer "no contact" at θ = 0.
  CHECK_THROWS_WITH(largest_tilt(g, kHoles, 1e300, Tilt::Plus), Contains("out of scale") && Contains("depth/r"));
  CHECK_THROWS_WITH(largest_tilt(g, kHoles, 1e-300, Tilt::Minus), Contains("out of scale"));
  const double r = 0.5 * (g.r1 + g.r2);
  CHECK_THROWS_WITH(fit(g, kHoles, 1.01e12 * r, 0.0), Contains("out of scale"));
  CHECK_NOTHROW(fit(g, kHoles, 0.99e12 * r, 0.0));
  CHECK_THROWS_WITH(largest_tilt(g, kHoles, 0.99e-12 * r, Tilt::Plus), Contains("out of scale"));
  CHECK_NOTHROW(largest_tilt(g, kHoles, 1.01e-12 * r, Tilt::Plus));
  CHECK_THROWS_WITH(parse_site("left.middle.tip"), Contains("left.outer.tip"));
}

TEST_CASE("offset bounds are the zeros of site_state's gaps", "[parts][fit]") {
  const Geometry g = pegs();
  for (double theta : {-0.03, -1e-5, 0.0, 0.002, 0.4})
    for (double l : {0.3, 5.0}) {
      const auto b = offset_bounds(g, kHoles, l, theta);
      for (Site s : kAllSites) {
        const auto& bi = b[static_cast<std::size_t>(index(s))];
        const SiteState at = site_state(g, kHoles, {bi.x0_bound, l, theta}, s);
        CHECK(std::abs(at.gap) < 1e-13);
        CHECK(bi.gap_per_x0 == Approx(at.gap_per_x0).epsilon(1e-15));
        CHECK(bi.lower == (at.gap_per_x0 > 0));
      }
    }
}
