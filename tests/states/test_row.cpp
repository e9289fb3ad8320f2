// Any number of pegs in a row (row.hpp, issue 23): two pegs equal today's
// two-peg functions with the sites mapped; one peg is Whitney's single peg by
// hand; three and four pegs against a brute-force scan of exact gaps written
// here; wedging of many contacts against an enumeration of cone edges; the
// refusals name the entry.
#include <Eigen/QR>
#include <catch2/catch.hpp>

#include "brute_tilt.hpp"
#include <cmath>
#include <iomanip>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include "dualpeg/errors.hpp"
#include "rng.hpp"
#include "dualpeg/row.hpp"

using namespace dualpeg;
using Catch::Matchers::Contains;

using dualpeg_test::Rng;

namespace {

// Two random pegs that fit untilted (as tests/states/test_states.cpp's Sampler).
struct PairCase {
  Parts g;
  Holes h;
};
PairCase random_pair(Rng& rnd) {
  PairCase p;
  p.g.r1 = rnd.u(0.5, 10);
  p.g.r2 = rnd.i(0, 3) == 0 ? p.g.r1 : rnd.u(0.5, 10);
  p.g.sp = p.g.r1 + p.g.r2 + rnd.u(0.5, 40);
  const double c1 = std::pow(10.0, rnd.u(-4, -1)), c2 = rnd.i(0, 3) == 0 ? c1 : std::pow(10.0, rnd.u(-4, -1));
  p.h = {p.g.r1 + c1, p.g.r2 + c2};
  p.g.sh = p.g.sp + rnd.u(-0.98, 0.98) * (c1 + c2);
  return p;
}

// A random row of n pegs that fits untilted: each hole off its peg by less
// than its clearance, and the whole row put anywhere in P and in H.
Row random_row(Rng& rnd, int n, double c_lo = 2e-3, double c_hi = 0.1) {
  Row row;
  const double shift_p = rnd.u(-20, 20), shift_h = rnd.u(-20, 20);
  double x = 0;
  for (int i = 0; i < n; ++i) {
    const double r = rnd.u(1, 10);
    if (i > 0) x += row.pegs.back().r + r + rnd.u(1, 30);
    const double c = rnd.u(c_lo, c_hi);
    row.pegs.push_back({x + shift_p, r});
    row.holes.push_back({x + shift_p + shift_h + rnd.u(-0.95, 0.95) * c, r + c, {}});
  }
  return row;
}

RowSite rs(std::string_view name, int pegs = 4) { return parse_row_site(name, pegs); }
RowSiteSet rset(std::initializer_list<const char*> names) {
  RowSiteSet s;
  for (const char* n : names) s.insert(rs(n, kMaxPegs));
  return s;
}

// The test's own exact gaps of a row (independent of row.cpp): the pose maps
// p_P to p_H = (x0, l) + [c s; −s c]·p_P. A tip corner (x_flank, 0) of P lies
// at x = x0 + c·x_flank in H; its gap is the horizontal distance to the wall
// x_wall, inward positive: (x_wall − x) on a right flank, (x − x_wall) on a
// left one. A mouth edge (x_wall, 0) of H lies at x = c·(x_wall − x0) + s·l in
// P (R(θ)ᵀ of (x_wall − x0, −l)); the edge is outside the flank, so its gap is
// (x − x_flank) on a right flank and (x_flank − x) on a left one.
struct HandRow {
  const Row& row;
  double gap(int peg, bool right, bool mouth, double x0, double l, double th) const {
    const RowPeg& p = row.pegs[static_cast<std::size_t>(peg)];
    const RowHole& h = row.holes[static_cast<std::size_t>(peg)];
    const double flank = right ? p.x + p.r : p.x - p.r, wall = right ? h.x + h.R : h.x - h.R;
    const double c = std::cos(th), s = std::sin(th);
    if (!mouth) {
      const double x = x0 + c * flank;
      return right ? wall - x : x - wall;
    }
    const double x = c * (wall - x0) + s * l;
    return right ? x - flank : flank - x;
  }
  // The offsets where every gap ≥ 0: each gap is affine in x0, so its zero
  // bounds x0 (found here by two evaluations, not by a formula).
  std::pair<double, double> interval(double l, double th) const {
    double lo = -1e300, hi = 1e300;
    for (int i = 0; i < row.size(); ++i)
      for (bool right : {false, true})
        for (bool mouth : {false, true}) {
          const double g0 = gap(i, right, mouth, 0, l, th), g1 = gap(i, right, mouth, 1, l, th);
          const double zero = -g0 / (g1 - g0);
          if (g1 > g0) lo = std::max(lo, zero);
          else hi = std::min(hi, zero);
        }
    return {lo, hi};
  }
  bool in_holes(double l, double th) const {
    for (const RowPeg& p : row.pegs)
      for (double x : {p.x - p.r, p.x + p.r})
        if (!(l - std::sin(th) * x > 0)) return false;
    return true;
  }
  bool fits(double l, double th) const {
    const auto [lo, hi] = interval(l, th);
    return in_holes(l, th) && lo <= hi;
  }
  // The brute-force largest tilt (brute_tilt.hpp).
  double largest(double l, double sign) const {
    return dualpeg_test::first_misfit_tilt([&](double th) { return fits(l, th); }, sign);
  }
  RowSiteSet touching(double x0, double l, double th, double tol) const {
    RowSiteSet set;
    for (int i = 0; i < row.size(); ++i)
      for (bool right : {false, true})
        for (bool mouth : {false, true})
          if (gap(i, right, mouth, x0, l, th) <= tol)
            set.insert({i, right ? Flank::Right : Flank::Left, mouth ? Level::Mouth : Level::Tip});
    return set;
  }
};

}  // namespace

TEST_CASE("row sites: names, parsing, the two-peg mapping both ways", "[row]") {
  CHECK(site_name(RowSite{0, Flank::Right, Level::Tip}) == "peg1.right.tip");
  CHECK(site_name(RowSite{11, Flank::Left, Level::Mouth}) == "peg12.left.mouth");
  CHECK(rs("peg12.left.mouth", 12) == RowSite{11, Flank::Left, Level::Mouth});
  for (const char* bad : {"peg0.left.tip", "peg5.left.tip", "peg1.up.tip", "peg01.left.tip",
                          "pegx.left.tip", "peg1.left", "left.outer.tip", ""})
    CHECK_THROWS_AS(parse_row_site(bad, 4), InputError);
  // The issue's mapping: peg1.right.tip is left.inner.tip, etc.
  const std::pair<const char*, const char*> map[] = {
      {"left.outer.tip", "peg1.left.tip"},     {"left.outer.mouth", "peg1.left.mouth"},
      {"left.inner.tip", "peg1.right.tip"},    {"left.inner.mouth", "peg1.right.mouth"},
      {"right.inner.tip", "peg2.left.tip"},    {"right.inner.mouth", "peg2.left.mouth"},
      {"right.outer.tip", "peg2.right.tip"},   {"right.outer.mouth", "peg2.right.mouth"}};
  for (const auto& [two, row] : map) {
    CHECK(row_site(parse_site(two)) == rs(row, 2));
    CHECK(pair_site(rs(row, 2)) == parse_site(two));
  }
  CHECK_THROWS_AS(pair_site(rs("peg3.left.tip", 3)), std::invalid_argument);
  // Sets: all eight both ways, and the names in peg order.
  SiteSet all;
  for (Site s : kAllSites) all.insert(s);
  CHECK(row_sites(all).size() == 8);
  CHECK(pair_sites(row_sites(all)) == all);
  CHECK(site_names(rset({"peg10.left.tip", "peg2.right.mouth", "peg2.left.tip"})) ==
        "peg2.left.tip + peg2.right.mouth + peg10.left.tip");
  RowSiteSet top;
  top.insert(RowSite{kMaxPegs - 1, Flank::Right, Level::Mouth});
  CHECK(top.contains(RowSite{kMaxPegs - 1, Flank::Right, Level::Mouth}));
  CHECK(top.size() == 1);
}

TEST_CASE("two pegs: every row function equals the two-peg one, sites mapped", "[row][pair]") {
  Rng rnd(20261221);
  int contact = 0, leaves = 0, touching_seen = 0;
  const int kCases = 4000;
  for (int n = 0; n < kCases; ++n) {
    const PairCase p = random_pair(rnd);
    const Row row = row_of(p.g, p.h);
    REQUIRE_NOTHROW(validate(row));
    const double ext = p.g.sh + p.h.R1 + p.h.R2;
    INFO("case " << n);
    CHECK(touch_tolerance(row) == touch_tolerance(p.g, p.h));
    // Gaps at a random pose.
    const double c_sum = p.h.R1 - p.g.r1 + p.h.R2 - p.g.r2;
    const Pose pose{rnd.u(-c_sum, c_sum), std::pow(10.0, rnd.u(-2, 1.5)), rnd.u(-0.02, 0.02)};
    const auto two = dualpeg::gaps(p.g, p.h, pose);
    const auto mine = dualpeg::gaps(row, pose);
    for (Site s : kAllSites) {
      CHECK(std::abs(mine[static_cast<std::size_t>(index(row_site(s)))] -
                     two[static_cast<std::size_t>(index(s))]) <= 1e-12 * ext);
      const SiteState a = site_state(p.g, p.h, pose, s), b = site_state(row, pose, row_site(s));
      CHECK((a.p_OC - b.p_OC).norm() <= 1e-12 * ext);
      CHECK((a.n - b.n).norm() <= 1e-12);
    }
    CHECK(touching_sites(row, pose) == row_sites(touching_sites(p.g, p.h, pose)));
    // The fit interval at (l, θ).
    const FitInterval f2 = fit(p.g, p.h, pose.l, pose.theta);
    const RowFit f = fit(row, pose.l, pose.theta);
    CHECK(f.empty == f2.empty);
    CHECK(std::abs(f.lo - f2.lo) <= 1e-12 * ext);
    CHECK(std::abs(f.hi - f2.hi) <= 1e-12 * ext);
    CHECK(f.in_hole == f2.in_hole);
    if (!f.empty) {
      CHECK(f.at_lo == row_sites(f2.at_lo));
      CHECK(f.at_hi == row_sites(f2.at_hi));
    }
    // The largest tilt at a depth, both signs, with its bounding pair.
    for (Tilt t : {Tilt::Plus, Tilt::Minus}) {
      const LargestTilt a = largest_tilt(p.g, p.h, pose.l, t);
      const RowLargestTilt b = largest_tilt(row, pose.l, t);
      CHECK(std::abs(b.theta - a.theta) <= 1e-12 * std::max(1.0, std::abs(a.theta)));
      CHECK(std::abs(b.x0 - a.x0) <= 1e-12 * ext);
      CHECK(b.limit == a.limit);
      CHECK(b.active == row_sites(a.active));
      CHECK(tilt_limit_in_hole(row, pose.l, t) == tilt_limit_in_hole(p.g, pose.l, t));
      if (b.limit == TiltLimit::Contact) {
        ++contact;
        // The pair that bounds it: a lower (left flank) and an upper (right
        // flank) bound, both touching.
        CHECK(b.lower.flank == Flank::Left);
        CHECK(b.upper.flank == Flank::Right);
        CHECK(b.active.contains(b.lower));
        CHECK(b.active.contains(b.upper));
      } else {
        ++leaves;
      }
      // The state reached and its name via the mapping.
      const State st2 = name_state(a.active, t, a.limit);
      const RowState st = state_reached(b, 2);
      CHECK(st.mode == st2.mode);
      if (st.mode) CHECK_THAT(state_name(st, 2), Contains(st2.name));
      // Touching at the largest tilt's pose.
      const Pose at{b.x0, pose.l, b.theta};
      const RowSiteSet there = touching_sites(row, at);
      CHECK(there == row_sites(touching_sites(p.g, p.h, at)));
      touching_seen += there.empty() ? 0 : 1;
    }
  }
  CHECK(contact > kCases);
  CHECK(leaves > 100);
  CHECK(touching_seen > kCases);
}

// Issue 20 item 11a through the row: just deeper than where the left peg's own
// pair first closes, its width dips below zero over a window of 1e-4 rad that
// a coarse search steps over; the row's pruned steps must not.
TEST_CASE("two pegs: the narrow closed window of issue 20 is not stepped over", "[row][pair]") {
  Parts g;
  g.r1 = 4.227, g.r2 = 4.1099, g.sp = 37.9449, g.sh = 37.940604;
  const Holes h{4.232783, 4.141432};
  const Row row = row_of(g, h);
  // The issue's numbers (tests/states/test_states.cpp checks them exactly).
  const RowLargestTilt lt = largest_tilt(row, 0.9367254, Tilt::Minus);
  CHECK(std::abs(lt.theta + 0.024613) < 5e-7);
  CHECK(lt.active == rset({"peg1.right.mouth", "peg1.left.tip"}));
  // Around it, and across depths, the row equals the two-peg search.
  for (int k = -200; k <= 200; ++k) {
    const double l = 0.9367254 * (1 + 1e-6 * k * std::abs(k) / 40);
    for (Tilt t : {Tilt::Plus, Tilt::Minus}) {
      const LargestTilt two = largest_tilt(g, h, l, t);
      const RowLargestTilt mine = largest_tilt(row, l, t);
      INFO(std::setprecision(17) << "l " << l << " row " << mine.theta << " two " << two.theta);
      // Near the tangency the width is flat, so the round-off of the widths
      // (1e-15 of the extent, summed in another order here) moves its zero by
      // up to ~1e-10 of θ (measured 1.5e-10): 1e-9 of θ.
      CHECK(std::abs(mine.theta - two.theta) <= 1e-9 * std::abs(two.theta));
      CHECK(mine.active == row_sites(two.active));
    }
  }
}

TEST_CASE("two pegs: a state's wedging equals the two-peg one on random parts", "[row][pair][wedging]") {
  Rng rnd(7);
  int wedges = 0;
  for (int n = 0; n < 1000; ++n) {
    const PairCase p = random_pair(rnd);
    const Row row = row_of(p.g, p.h);
    const Friction mu{rnd.u(0.05, 1)};
    const double l = std::pow(10.0, rnd.u(-1, 1.5));
    for (Tilt t : {Tilt::Plus, Tilt::Minus}) {
      const LargestTilt a = largest_tilt(p.g, p.h, l, t);
      const Pose pose{a.x0, l, a.theta};
      const StateWedging w2 = state_wedging(p.g, p.h, mu, pose, a.active);
      const StateWedging w = state_wedging(row, mu, pose, row_sites(a.active));
      const StateWedging fast = state_wedging(row, mu, pose, row_sites(a.active), false);
      CHECK(w.result.possible == w2.result.possible);
      CHECK(fast.result.possible == w2.result.possible);
      wedges += w.result.possible;
    }
  }
  CHECK(wedges > 100);
}

// Whitney's single peg (radius r, hole R, axes at x = 0 in P and H). For θ > 0
// the two-point contact is the right tip corner against the right wall and the
// left mouth edge against the peg's left flank. With c = cos θ, s = sin θ:
//   right tip:  the corner (r, 0) is at x = x0 + c·r in H; it touches the wall
//               x = R when x0 = R − c·r;
//   left mouth: the edge (−R, 0) of H is at x = c·(−R − x0) + s·l in P; it
//               touches the flank x = −r when c·(R + x0) − s·l = r.
// Both: l = (2R·c − r(1 + c²))/s, the depth of P's origin (the tip's centre)
// below the mouth plane, along H's z. The mouth contact is at
// z_P = s·(−R − x0) − c·l in P: its height above the tip plane, measured along
// the peg's axis, is c·l + s·(2R − c·r) = (2R − 2r·c)/s — Whitney's
// (2R − 2r cos θ)/sin θ, the engagement along the peg, not the depth l of the pose.
double whitney_pose_depth(double r, double R, double th) {
  const double c = std::cos(th), s = std::sin(th);
  return (2 * R * c - r * (1 + c * c)) / s;
}
double whitney_engagement(double r, double R, double th) {
  return (2 * R - 2 * r * std::cos(th)) / std::sin(th);
}
Row single_peg(double r, double R) { return Row{{{0.0, r}}, {{0.0, R, {}}}}; }

TEST_CASE("one peg: Whitney's two-point depth, exact, from the mouth along the peg", "[row][whitney]") {
  Rng rnd(1982);
  for (int n = 0; n < 500; ++n) {
    const double r = rnd.u(0.5, 20), R = r * (1 + std::pow(10.0, rnd.u(-4, -1.5)));
    const Row row = single_peg(r, R);
    REQUIRE_NOTHROW(validate(row));
    const double th = (R - r) / r * rnd.u(0.05, 0.8);  // tilts where the depth is positive
    const double l = whitney_pose_depth(r, R, th);
    REQUIRE(l > 0);
    INFO("r " << r << " R " << R << " theta " << th);
    // At that depth and tilt the fit is one point, where both sites touch.
    const RowFit f = fit(row, l, th);
    CHECK(std::abs(f.hi - f.lo) <= 1e-9 * r);
    CHECK(std::abs(f.lo - (R - std::cos(th) * r)) <= 1e-9 * r);
    const RowSiteSet two = rset({"peg1.right.tip", "peg1.left.mouth"});
    CHECK(touching_sites(row, {f.lo, l, th}) == two);
    // The mouth contact's height along the peg is Whitney's formula.
    const SiteState m = site_state(row, {f.lo, l, th}, rs("peg1.left.mouth", 1));
    CHECK(std::abs(-m.p_OC.y() - whitney_engagement(r, R, th)) <=
          1e-9 * whitney_engagement(r, R, th));
    // And the largest tilt at that depth is that tilt, bounded by that pair.
    const RowLargestTilt lt = largest_tilt(row, l, Tilt::Plus);
    CHECK(lt.limit == TiltLimit::Contact);
    CHECK(std::abs(lt.theta - th) <= 1e-9 * th);
    CHECK(lt.active == two);
    CHECK(lt.lower == rs("peg1.left.mouth", 1));
    CHECK(lt.upper == rs("peg1.right.tip", 1));
    // Mirrored: tilt "−" gives −θ with the mirrored pair.
    const RowLargestTilt mi = largest_tilt(row, l, Tilt::Minus);
    CHECK(std::abs(mi.theta + th) <= 1e-9 * th);
    CHECK(mi.active == rset({"peg1.left.tip", "peg1.right.mouth"}));
    CHECK(state_name(state_reached(mi, 1), 1) ==
          "peg1's own two-point contact (peg1.left.tip + peg1.right.mouth)");
  }
}

TEST_CASE("one peg: the largest tilt at a depth solves Whitney's two-point depth", "[row][whitney]") {
  Rng rnd(11);
  int contact = 0;
  for (int n = 0; n < 500; ++n) {
    const double r = rnd.u(0.5, 20), R = r * (1 + std::pow(10.0, rnd.u(-4, -1.5)));
    const Row row = single_peg(r, R);
    const double l = r * rnd.u(0.05, 5);
    // The hand depth falls from +∞ at θ → 0; bisect for the tilt where it is l.
    double a = 1e-12, b = 1e-12;
    while (whitney_pose_depth(r, R, b) > l) a = b, b *= 1.5;
    for (int it = 0; it < 200; ++it) {
      const double m = 0.5 * (a + b);
      (whitney_pose_depth(r, R, m) > l ? a : b) = m;
    }
    const RowLargestTilt lt = largest_tilt(row, l, Tilt::Plus);
    // Before the two-point contact the peg's right tip corner may leave the
    // hole: sin θ = l / r (row.hpp: tilt_limit_in_hole).
    if (std::sin(a) >= l / r) {
      CHECK(lt.limit != TiltLimit::Contact);
      continue;
    }
    ++contact;
    INFO("r " << r << " R " << R << " l " << l);
    CHECK(lt.limit == TiltLimit::Contact);
    CHECK(std::abs(lt.theta - a) <= 1e-10 * a);
    CHECK(lt.active == rset({"peg1.right.tip", "peg1.left.mouth"}));
  }
  CHECK(contact > 400);
}

// Wedging of the two-point state (wedging.hpp's closed form, Whitney 1982):
// two forces balance only along the chord between the contacts. In P the
// mouth contact is (−r, −L) with normal (1, 0), the tip contact (r, 0) with
// normal (−c, −s), L the engagement. The chord from the mouth to the tip,
// (2r, L), lies in the mouth's cone when L/d ≤ μ (d = 2r); its opposite lies in
// the tip's cone when the angle between (−2r, −L) and (−c, −s), |atan(L/d) − θ|,
// is ≤ atan μ. So the state wedges exactly when L ≤ μ·d and θ ≤ atan μ + atan(L/d).
TEST_CASE("one peg: exact wedging is the chord against mu d", "[row][whitney][wedging]") {
  Rng rnd(1983);
  int wedges = 0, free = 0;
  for (int n = 0; n < 2000; ++n) {
    const double r = rnd.u(0.5, 20), R = r * (1 + std::pow(10.0, rnd.u(-4, -1.5)));
    const Row row = single_peg(r, R);
    const Friction mu{rnd.u(0.05, 1)};
    const double l = 2 * r * mu.mu * rnd.u(0.3, 2);  // around Whitney's l = μ·d
    const RowLargestTilt lt = largest_tilt(row, l, Tilt::Plus);
    if (lt.limit != TiltLimit::Contact) continue;
    const Pose pose{lt.x0, l, lt.theta};
    const double L = -site_state(row, pose, rs("peg1.left.mouth", 1)).p_OC.y();
    const double d = 2 * r;
    if (std::abs(L - mu.mu * d) <= 1e-9 * d) continue;  // the closed cone's border
    const bool hand = L <= mu.mu * d && lt.theta <= std::atan(mu.mu) + std::atan(L / d);
    INFO("r " << r << " mu " << mu.mu << " L " << L);
    CHECK(state_wedging(row, mu, pose, lt.active).result.possible == hand);
    CHECK(state_wedging(row, mu, pose, lt.active, false).result.possible == hand);
    (hand ? wedges : free)++;
  }
  CHECK(wedges > 300);
  CHECK(free > 300);
}

TEST_CASE("three and four pegs: largest tilt and touching set against a brute-force scan",
          "[row][brute]") {
  Rng rnd(34);
  int contact = 0, leaves = 0, three_or_more = 0;
  for (int n = 0; n < 120; ++n) {
    const int pegs = 3 + n % 2;
    const Row row = random_row(rnd, pegs);
    REQUIRE_NOTHROW(validate(row));
    const HandRow hand{row};
    const double l = std::pow(10.0, rnd.u(-2, 1.5));
    for (Tilt t : {Tilt::Plus, Tilt::Minus}) {
      const double sign = t == Tilt::Plus ? 1 : -1;
      const RowLargestTilt lt = largest_tilt(row, l, t);
      const double expect = hand.largest(l, sign);
      INFO("case " << n << " pegs " << pegs << " l " << l << " tilt " << tilt_sign(t));
      CHECK(std::abs(lt.theta - expect) <= 1e-10 * std::abs(expect) + 1e-14);
      if (lt.limit != TiltLimit::Contact) {
        ++leaves;
        continue;
      }
      ++contact;
      // The touching set there, from the hand gaps at the hand's interval midpoint.
      const auto [lo, hi] = hand.interval(l, expect);
      const RowSiteSet want = hand.touching(0.5 * (lo + hi), l, expect, touch_tolerance(row));
      CHECK(lt.active == want);
      CHECK(lt.active.contains(lt.lower));
      CHECK(lt.active.contains(lt.upper));
      three_or_more += lt.active.size() >= 3;
      // And the gaps at a random pose, site by site.
      const Pose pose{rnd.u(-0.1, 0.1), l, rnd.u(-0.02, 0.02)};
      const auto g = gaps(row, pose);
      for (int i = 0; i < 4 * pegs; ++i) {
        const RowSite s = row_site_at(i);
        CHECK(std::abs(g[static_cast<std::size_t>(i)] -
                       hand.gap(s.peg, s.flank == Flank::Right, s.level == Level::Mouth, pose.x0,
                                pose.l, pose.theta)) <= 1e-12 * 200);
      }
      CHECK(touching_sites(row, pose) ==
            hand.touching(pose.x0, pose.l, pose.theta, touch_tolerance(row)));
    }
  }
  CHECK(contact > 100);
  CHECK(leaves > 10);
}

TEST_CASE("three and four pegs at shallow depth: the touching set at the limit", "[row][brute]") {
  // A row whose middle peg sits tight: at small depth its own two-point contact
  // ends the tilt, deeper a pair of two pegs does (which pair is decided by the
  // hand scan, the row must agree).
  Row row{{{-10, 2}, {0, 2}, {10, 2}}, {{-10, 2.05, {}}, {0.002, 2.01, {}}, {10.01, 2.05, {}}}};
  REQUIRE_NOTHROW(validate(row));
  const HandRow hand{row};
  for (double l : {0.3, 1.0, 3.0, 10.0, 30.0})
    for (Tilt t : {Tilt::Plus, Tilt::Minus}) {
      const RowLargestTilt lt = largest_tilt(row, l, t);
      const double expect = hand.largest(l, t == Tilt::Plus ? 1 : -1);
      INFO("l " << l);
      CHECK(std::abs(lt.theta - expect) <= 1e-10 * std::abs(expect));
      const auto [lo, hi] = hand.interval(l, expect);
      CHECK(lt.active == hand.touching(0.5 * (lo + hi), l, expect, touch_tolerance(row)));
    }
}

// An independent wedging test: a self-balanced set exists exactly when some
// non-negative weights w of the cone edges, summing to 1 over the frictional
// contacts' edges, give zero force and zero moment (about P's origin here,
// not the LP's centroid). If such weights exist, a basic solution exists with
// at most 4 non-zero weights (4 equality rows), so enumerating every subset of
// 1 to 4 edges and solving its 4×k system decides it.
bool wedges_by_enumeration(const std::vector<FrictionContact>& cs, double mu_scale) {
  std::vector<Eigen::Vector4d> cols;
  for (const FrictionContact& c : cs) {
    const Eigen::Vector2d t(c.n.y(), -c.n.x());
    const double mu = c.mu * mu_scale;
    for (double s : {1.0, -1.0}) {
      const Eigen::Vector2d e = c.n + s * mu * t;
      cols.emplace_back(e.x(), e.y(), c.p.y() * e.x() - c.p.x() * e.y(), c.mu > 0 ? 1.0 : 0.0);
    }
  }
  const int m = static_cast<int>(cols.size());
  const Eigen::Vector4d b(0, 0, 0, 1);
  std::vector<int> pick;
  bool found = false;
  const auto solve = [&]() {
    Eigen::MatrixXd A(4, static_cast<Eigen::Index>(pick.size()));
    for (std::size_t k = 0; k < pick.size(); ++k)
      A.col(static_cast<Eigen::Index>(k)) = cols[static_cast<std::size_t>(pick[k])];
    const Eigen::VectorXd w = A.colPivHouseholderQr().solve(b);
    if ((A * w - b).norm() <= 1e-9 && w.minCoeff() >= -1e-12) found = true;
  };
  const auto recurse = [&](auto&& self, int from) -> void {
    if (found) return;
    if (!pick.empty()) solve();
    if (pick.size() == 4) return;
    for (int j = from; j < m && !found; ++j) {
      pick.push_back(j);
      self(self, j + 1);
      pick.pop_back();
    }
  };
  recurse(recurse, 0);
  return found;
}

TEST_CASE("wedging of many contacts: the LP against an enumeration of cone edges", "[row][wedging]") {
  Rng rnd(99);
  int decided = 0, yes = 0;
  // Random sets of 3 to 8 contacts, anywhere, any normals, some frictionless.
  for (int n = 0; n < 1500; ++n) {
    std::vector<FrictionContact> cs;
    const int k = rnd.i(3, 8);
    for (int i = 0; i < k; ++i) {
      const double a = rnd.u(-std::numbers::pi, std::numbers::pi);
      cs.push_back({"", {rnd.u(-3, 3), rnd.u(-3, 3)}, {std::cos(a), std::sin(a)},
                    rnd.i(0, 5) == 0 ? 0.0 : rnd.u(0.05, 0.6)});
    }
    // Decided only where a change of μ by 1e-6 does not change the answer (a
    // set on the border of its cones is a tie both ways).
    const bool below = wedges_by_enumeration(cs, 1 - 1e-6), above = wedges_by_enumeration(cs, 1 + 1e-6);
    if (below != above) continue;
    ++decided;
    yes += below;
    CHECK(wedging_test(cs).possible == below);
    CHECK(wedging_possible(cs) == below);
  }
  CHECK(decided > 1400);
  CHECK(yes > 200);
  CHECK(decided - yes > 200);
  // The states of rows of 3 and 4 pegs where three or more sites touch at once.
  int many = 0;
  for (int n = 0; n < 400; ++n) {
    const int pegs = 3 + n % 2;
    const Row row = random_row(rnd, pegs, 1e-3, 0.02);
    const double l = rnd.u(0.05, 10);
    for (Tilt t : {Tilt::Plus, Tilt::Minus}) {
      const RowLargestTilt lt = largest_tilt(row, l, t);
      const Friction mu{rnd.u(0.1, 1)};
      const Pose pose{lt.x0, l, lt.theta};
      // All touching sites plus the nearest non-touching ones: a set of 4 or more.
      RowSiteSet set = lt.active;
      for (int i = 0; i < 4 * pegs && set.size() < 4; ++i) set.insert(row_site_at(i));
      const auto cs = site_contacts(row, mu, pose, set);
      const bool below = wedges_by_enumeration(cs, 1 - 1e-6), above = wedges_by_enumeration(cs, 1 + 1e-6);
      if (below != above) continue;
      ++many;
      CHECK(state_wedging(row, mu, pose, set).result.possible == below);
      CHECK(state_wedging(row, mu, pose, set, false).result.possible == below);
    }
  }
  CHECK(many > 600);
}

// derivations/rows/largest-tilt.md, "Wedging": one mouth contact at (x_m, −l)
// pushed toward +x and several tip contacts at (x_k, 0) pushed toward −x (a
// state of tilt + with a tie) wedge exactly when l < μ·max|x_k − x_m|, the
// farthest tip's pair: the LP on random such sets.
TEST_CASE("wedging: one mouth and several tips wedge exactly when the farthest tip's pair does",
          "[row][wedging]") {
  Rng rnd(5);
  int yes = 0, no = 0;
  for (int n = 0; n < 3000; ++n) {
    const double mu = rnd.u(0.05, 1), l = rnd.u(0.1, 20), xm = rnd.u(-20, 20);
    std::vector<FrictionContact> cs = {{"mouth", {xm, -l}, {1, 0}, mu}};
    double far = 0;
    for (int k = 0, tips = rnd.i(2, 4); k < tips; ++k) {
      const double x = rnd.u(-30, 30);
      cs.push_back({"tip", {x, 0}, {-1, 0}, mu});
      far = std::max(far, std::abs(x - xm));
    }
    if (std::abs(l - mu * far) <= 1e-6 * l) continue;  // the cones' border
    const bool hand = l < mu * far;
    CHECK(wedging_test(cs).possible == hand);
    (hand ? yes : no)++;
  }
  CHECK(yes > 500);
  CHECK(no > 500);
}

TEST_CASE("row validation names each bad entry", "[row][input]") {
  const Row good{{{-12, 3}, {0, 2.5}, {9, 2}}, {{-12, 3.02, {}}, {0.01, 2.53, {}}, {9, 2.03, {}}}};
  REQUIRE_NOTHROW(validate(good));
  const auto refused = [](const Row& row, const std::string& field, const std::string& words) {
    try {
      validate(row);
      FAIL("accepted; expected a refusal of " << field);
    } catch (const InputError& e) {
      CHECK(e.field() == field);
      CHECK_THAT(e.what(), Contains(field) && Contains(words));
    }
  };
  const double nan = std::nan("");
  const double inf = std::numeric_limits<double>::infinity();
  refused(Row{}, "peg", "at least one peg");
  Row many;
  for (int i = 0; i < kMaxPegs + 1; ++i) {
    many.pegs.push_back({10.0 * i, 1});
    many.holes.push_back({10.0 * i, 1.1, {}});
  }
  refused(many, "peg", "at most 16 pegs (got 17)");
  Row r = good;
  r.holes.pop_back();
  refused(r, "hole", "2 holes for 3 pegs");
  r = good, r.pegs[1].r = 0;
  refused(r, "peg2.r", "must be > 0");
  r = good, r.pegs[2].x = nan;
  refused(r, "peg3.x", "finite");
  r = good, r.holes[0].x = inf;
  refused(r, "hole1.x", "finite");
  r = good, r.holes[1].R = 2.5;
  refused(r, "hole2.R", "larger than its peg's radius peg2.r = 2.5");
  r = good, r.holes[2].R = nan;
  refused(r, "hole3.R", "finite");
  r = good, r.pegs[2].x = 4;  // 4 − 0 < 2.5 + 2
  refused(r, "peg3.x", "overlaps peg2");
  r = good, r.pegs[1].x = -13;  // out of order
  refused(r, "peg2.x", "left to right");
  r = good, r.holes[2].x = 4.5, r.pegs[2].x = 5;  // pegs 5 >= 2.5 + 2 apart, holes 4.49 < 2.53 + 2.03
  refused(r, "hole3.x", "overlaps hole2");
  r = good, r.holes[0].chamfer.width = -1;
  refused(r, "hole1.chamfer", ">= 0");
  r = good, r.holes[1].chamfer.angle = std::numbers::pi / 2;
  refused(r, "hole2.chamfer_angle", "between 0 and 90");
  r = good, r.holes[1].chamfer.width = 2.5, r.holes[2].chamfer.width = 2;  // wall 9 − 0.01 − 4.56 = 4.43
  refused(r, "hole3.chamfer", "leave no wall");
  r = good, r.holes[1].x = 0.06;  // hole 2 off by more than the clearances allow
  refused(r, "hole2.x", "do not fit even untilted");
  r = good, r.pegs[2].r = 1e-13, r.holes[2].R = 2e-13;
  refused(r, "peg3.r", "scales are too far apart");
  // A depth out of scale with the pegs: depth / (mean radius) outside 1e-12 .. 1e12.
  const Row three{{{-12, 3}, {0, 2.5}, {9, 2}}, {{-12, 3.02, {}}, {0.01, 2.53, {}}, {9, 2.03, {}}}};
  REQUIRE_NOTHROW(validate(three));
  const double r_mean = 2.5;
  CHECK_THROWS_WITH(largest_tilt(three, 1e300, Tilt::Plus), Contains("depth = 1e+300 is out of scale"));
  CHECK_THROWS_WITH(fit(three, 1.01e12 * r_mean, 0.0), Contains("depth/r"));
  CHECK_NOTHROW(fit(three, 0.99e12 * r_mean, 0.0));
  CHECK_THROWS_WITH(largest_tilt(three, 0.99e-12 * r_mean, Tilt::Minus), Contains("out of scale"));
  CHECK_NOTHROW(largest_tilt(three, 1.01e-12 * r_mean, Tilt::Minus));
}

// The small-angle form of the largest tilt for a row (derivations/rows/
// largest-tilt.md): to first order in θ the tip bounds do not move and the
// mouth bounds move by θ·l, so the width closes first between a left mouth
// bound and a right tip bound, x0 ≥ δ_i − c_i + θl and x0 ≤ δ_j + c_j
// (δ = hole − peg axis, c = R − r): θ·l = a_i + b_j with a_i = c_i − δ_i and
// b_j = c_j + δ_j, so the pair is (argmin a, argmin b) and θ_max·l is the
// zero-tilt fit's width. For θ < 0 the same pegs, tips and mouths exchanged.
TEST_CASE("three and four pegs: the small-angle pair and tilt against the exact largest tilt",
          "[row][small-angle]") {
  Rng rnd(3);
  int checked = 0;
  for (int n = 0; n < 600; ++n) {
    const int pegs = 3 + n % 2;
    const Row row = random_row(rnd, pegs, 1e-3, 1e-2);
    std::vector<double> a, b;
    double extent = 0;
    for (int i = 0; i < pegs; ++i) {
      const RowPeg& p = row.pegs[static_cast<std::size_t>(i)];
      const RowHole& h = row.holes[static_cast<std::size_t>(i)];
      a.push_back((h.R - p.r) - (h.x - p.x));
      b.push_back((h.R - p.r) + (h.x - p.x));
      extent = std::max({extent, std::abs(p.x) + p.r});
    }
    const auto argmin = [](const std::vector<double>& v) {
      return static_cast<int>(std::min_element(v.begin(), v.end()) - v.begin());
    };
    const int i = argmin(a), j = argmin(b);
    // A decisive case: the next-best room is further than the second-order terms.
    const auto margin = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return v[1] - v[0];
    };
    const double w0 = a[static_cast<std::size_t>(i)] + b[static_cast<std::size_t>(j)];
    const double l = rnd.u(50, 200);
    const double theta = w0 / l;
    if (std::min(margin(a), margin(b)) < 10 * theta * theta * extent) continue;
    ++checked;
    INFO("case " << n << " pegs " << pegs);
    const RowLargestTilt plus = largest_tilt(row, l, Tilt::Plus);
    CHECK(plus.lower == RowSite{i, Flank::Left, Level::Mouth});
    CHECK(plus.upper == RowSite{j, Flank::Right, Level::Tip});
    const double tol = 4 * theta * (1 + extent / l);
    CHECK(std::abs(plus.theta / theta - 1) <= tol);
    const RowLargestTilt minus = largest_tilt(row, l, Tilt::Minus);
    CHECK(minus.lower == RowSite{i, Flank::Left, Level::Tip});
    CHECK(minus.upper == RowSite{j, Flank::Right, Level::Mouth});
    CHECK(std::abs(-minus.theta / theta - 1) <= tol);
  }
  CHECK(checked > 400);
}

// Where pegs at a fixed tilt get stuck (forming_depth): for two pegs the
// two-peg closed form's answer (states.cpp, sites mapped); for one peg
// Whitney's two-point pose l = (2R cos θ − r (1 + cos² θ)) / sin θ (derived
// above, whitney_pose_depth); for one to four pegs the depth where the test's
// own exact interval (HandRow) closes, found by bisection in l.
TEST_CASE("forming depth of a row: the pair's, Whitney's, and a bisection of the exact fit", "[row][forming]") {
  Rng rnd(1224);
  int pair_exists = 0;
  for (int n = 0; n < 2000; ++n) {
    const PairCase p = random_pair(rnd);
    const Row row = row_of(p.g, p.h);
    const double c_sum = p.h.R1 - p.g.r1 + p.h.R2 - p.g.r2, ext = p.g.sh + p.h.R1 + p.h.R2;
    const double th = (rnd.i(0, 1) ? 1 : -1) * c_sum * std::pow(10.0, rnd.u(-2, 0.5));
    INFO("case " << n << " theta " << th);
    const FormingDepth a = forming_depth(p.g, p.h, th);
    const RowFormingDepth b = forming_depth(row, th);
    REQUIRE(b.exists == a.exists);
    if (!a.exists) continue;
    ++pair_exists;
    CHECK(std::abs(b.l - a.l) <= 1e-12 * std::max(1.0, a.l));
    CHECK(std::abs(b.x0 - a.x0) <= 1e-12 * ext);
    CHECK(b.active == row_sites(a.active));
    CHECK(b.active.contains(b.lower));
    CHECK(b.active.contains(b.upper));
  }
  CHECK(pair_exists > 1000);
  for (int n = 0; n < 300; ++n) {
    const double r = rnd.u(0.5, 20), R = r * (1 + std::pow(10.0, rnd.u(-4, -1.5)));
    const double th = (R - r) / r * rnd.u(0.05, 0.8);  // where the two-point pose is deep enough
    const RowFormingDepth f = forming_depth(single_peg(r, R), th);
    const double hand = whitney_pose_depth(r, R, th);
    INFO("r " << r << " R " << R << " theta " << th);
    if (std::sin(th) * r >= hand) {  // the corner would be above the mouth there
      CHECK_FALSE(f.exists);
      continue;
    }
    REQUIRE(f.exists);
    CHECK(std::abs(f.l - hand) <= 1e-9 * hand);
    CHECK(f.active == rset({"peg1.right.tip", "peg1.left.mouth"}));
  }
  int checked = 0;
  for (int n = 0; n < 400; ++n) {
    const int pegs = rnd.i(1, 4);
    const Row row = random_row(rnd, pegs, 1e-3, 0.05);
    const HandRow hand{row};
    const double th = (rnd.i(0, 1) ? 1 : -1) * std::pow(10.0, rnd.u(-4, -1.5));
    const RowFormingDepth f = forming_depth(row, th);
    INFO("pegs " << pegs << " theta " << th);
    if (!f.exists) {
      // No depth fits with every tip in: at the depth where the last tip goes
      // in, and deeper, the exact interval is empty.
      double l_in = 0;
      for (const RowPeg& q : row.pegs)
        for (double x : {q.x - q.r, q.x + q.r}) l_in = std::max(l_in, std::sin(th) * x);
      for (double k : {1.0 + 1e-9, 1.5, 3.0, 10.0}) CHECK_FALSE(hand.fits(l_in * k + 1e-12, th));
      continue;
    }
    ++checked;
    // Bisection: fits just above the depth where every tip is in, not at 1e6.
    double lo = f.l * (1 - 1e-3), hi = 1e6;
    REQUIRE(hand.fits(lo, th));
    REQUIRE_FALSE(hand.fits(hi, th));
    for (int it = 0; it < 200; ++it) {
      const double m = 0.5 * (lo + hi);
      (hand.fits(m, th) ? lo : hi) = m;
    }
    CHECK(std::abs(f.l - lo) <= 1e-9 * f.l);
  }
  CHECK(checked > 200);
}

TEST_CASE("forming state of a row: the state and wedging there; refusals", "[row][forming]") {
  const Row one = single_peg(5.0, 5.025);
  const Friction mu{0.2};
  // Whitney's single peg at θ = 0.02: stuck at the two-point pose, whose
  // engagement L = (2R − 2r cos θ)/sin θ ≈ 2.5 exceeds μ·d = 2: no wedge.
  const RowFormingState f = forming_state(one, mu, 0.02);
  REQUIRE(f.depth.exists);
  CHECK(std::abs(f.depth.l - whitney_pose_depth(5.0, 5.025, 0.02)) <= 1e-9);
  CHECK(f.name == "peg1's own two-point contact (peg1.left.mouth + peg1.right.tip)");
  CHECK(whitney_engagement(5.0, 5.025, 0.02) > 0.2 * 10);
  CHECK_FALSE(f.wedging.result.possible);
  // At θ = 0.04 the engagement is ≈ 1.25 < 2 and θ < atan μ + atan(L/d): it wedges.
  const RowFormingState g = forming_state(one, mu, 0.04);
  REQUIRE(g.depth.exists);
  CHECK(whitney_engagement(5.0, 5.025, 0.04) < 0.2 * 10);
  CHECK(g.wedging.result.possible);
  CHECK_FALSE(forming_state(one, mu, 0.0).depth.exists);
  CHECK_THROWS_AS(forming_depth(one, std::nan("")), InputError);
  CHECK_THROWS_AS(forming_depth(one, 2.0), InputError);
}

// The direct largest tilt (row.hpp: largest_tilt_direct) against the stepped
// search it replaces (largest_tilt_stepped, the reference): where the direct
// one certifies its answer, the same limit and touching set, and the same
// tilt to 1e-12 of it (rad, 1e-12 of the tilt beyond 1 rad: the pair test's
// criterion above) and within the reference's own resolution. The stepped
// search stops where a pair's width first falls within the noise (1e-15 of
// the holes' extent) of zero, so its tilt is short of the zero by up to
// noise/|W′|, W′ the fit width's slope there (here from the test's own exact
// interval, HandRow, by a central difference), and the direct one is the
// zero: within noise/|W′| of each other (1.5 for the slope's estimate and the
// round-off). At the cap both are the cap exactly.
namespace {
struct DirectCheck {
  int certified = 0, stepped = 0, contact = 0, leaves = 0;
  void compare(const Row& row, double l, Tilt t) {
    const RowLargestTilt ref = largest_tilt_stepped(row, l, t);
    const std::optional<RowLargestTilt> direct = largest_tilt_direct(row, l, t);
    // largest_tilt is the direct answer where there is one, else the reference.
    const RowLargestTilt pub = largest_tilt(row, l, t);
    CHECK(pub.theta == (direct ? direct->theta : ref.theta));
    if (!direct) {
      ++stepped;
      return;
    }
    ++certified;
    const RowLargestTilt& d = *direct;
    const HandRow hand{row};
    const RowHole &first = row.holes.front(), &last = row.holes.back();
    const double noise = 1e-15 * ((last.x + last.R) - (first.x - first.R));
    double tol = 1e-12 * std::abs(ref.theta);
    if (ref.limit == TiltLimit::Contact) {
      // A step above the widths' round-off (1e-14) that stays on this side of 0.
      const double h = std::min(0.5, 1e-6 + 1e-12 / std::abs(ref.theta)) * std::abs(ref.theta);
      const auto width = [&](double th) {
        const auto [lo, hi] = hand.interval(l, th);
        return hi - lo;
      };
      const double slope = (width(ref.theta + h) - width(ref.theta - h)) / (2 * h);
      tol += 1.5 * noise / std::abs(slope);
      ++contact;
    } else {
      ++leaves;
    }
    INFO(std::setprecision(17) << "pegs " << row.size() << " l " << l << " tilt " << tilt_sign(t)
                               << " direct " << d.theta << " stepped " << ref.theta << " tol " << tol);
    CHECK(d.tilt == t);
    CHECK(d.limit == ref.limit);
    CHECK(std::abs(d.theta - ref.theta) <= tol);
    CHECK(std::abs(d.theta - ref.theta) <= 1e-12 * std::max(1.0, std::abs(ref.theta)));
    CHECK(d.active == ref.active);
    double ext = 0;
    for (std::size_t i = 0; i < row.pegs.size(); ++i)
      ext = std::max({ext, std::abs(row.pegs[i].x) + row.pegs[i].r, std::abs(row.holes[i].x) + row.holes[i].R});
    // x0 is the interval's midpoint: every bound moves by at most (l + ext)/cos² θ per radian.
    CHECK(std::abs(d.x0 - ref.x0) <= 1e-12 * ext + 2 * (l + ext) * std::abs(d.theta - ref.theta));
    if (d.limit == TiltLimit::Contact) {
      CHECK(d.lower.flank == Flank::Left);
      CHECK(d.upper.flank == Flank::Right);
      CHECK(d.active.contains(d.lower));
      CHECK(d.active.contains(d.upper));
    }
  }
};
}  // namespace

TEST_CASE("direct largest tilt: the stepped search's answer on random rows of 1 to 8 pegs", "[row][direct]") {
  Rng rnd(2312);
  DirectCheck check;
  for (int n = 0; n < 4000; ++n) {
    const int pegs = 1 + n % 8;
    const Row row = random_row(rnd, pegs, std::pow(10.0, rnd.u(-4, -2)), 0.1);
    REQUIRE_NOTHROW(validate(row));
    const double l = std::pow(10.0, rnd.u(-2, 1.5));
    INFO("case " << n);
    for (Tilt t : {Tilt::Plus, Tilt::Minus}) check.compare(row, l, t);
  }
  // The direct search is what runs: it certifies nearly every case (a test
  // that could not fail otherwise), and both ends occur.
  WARN("direct " << check.certified << ", stepped " << check.stepped << " (contact " << check.contact
                  << ", at the cap " << check.leaves << ")");
  CHECK(check.certified >= 7900);
  CHECK(check.contact > 3000);
  CHECK(check.leaves > 1000);
}

// The near-degenerate rows: a fit of (nearly) zero width untilted, equal pegs
// in equal holes on an even pitch (several pairs close together), and depths
// where the contact and a tip corner reaching the mouths' plane coincide.
TEST_CASE("direct largest tilt: near-degenerate rows", "[row][direct]") {
  Rng rnd(2412);
  DirectCheck check;
  int declined_closed = 0;
  for (int n = 0; n < 600; ++n) {
    const int pegs = 2 + n % 7;
    INFO("case " << n << " pegs " << pegs);
    // Zero width untilted: hole k, whose peg sets the lower end, moved by the
    // width (its upper bound is not the least: k ≠ j); the row's round-off
    // leaves a width of about 1e-16 of the extent, either sign (validate
    // refuses a negative one). Then a width of 1e-10 of it: solved directly.
    Row row = random_row(rnd, pegs);
    double lo = -1e300, hi = 1e300;
    int k = 0, j = 0;
    for (int i = 0; i < pegs; ++i) {
      const RowPeg& p = row.pegs[static_cast<std::size_t>(i)];
      const RowHole& h = row.holes[static_cast<std::size_t>(i)];
      if (h.x - p.x - (h.R - p.r) > lo) lo = h.x - p.x - (h.R - p.r), k = i;
      if (h.x - p.x + (h.R - p.r) < hi) hi = h.x - p.x + (h.R - p.r), j = i;
    }
    if (k != j) {
      const double l = std::pow(10.0, rnd.u(-2, 1.5));
      for (double left : {0.0, 1e-10}) {
        Row tight = row;
        tight.holes[static_cast<std::size_t>(k)].x += (hi - lo) - left * (hi - lo);
        bool valid = true;
        try {
          validate(tight);
        } catch (const InputError&) {
          valid = false;
        }
        if (!valid) continue;
        for (Tilt t : {Tilt::Plus, Tilt::Minus}) {
          if (left == 0) {
            // Closed to the noise untilted: left to the steps.
            CHECK_FALSE(largest_tilt_direct(tight, l, t).has_value());
            ++declined_closed;
          }
          check.compare(tight, l, t);
        }
      }
    }
    // Equal pegs in equal holes on an even pitch, holes over their pegs, the
    // whole row shifted: every peg's own pairs close within the second-order
    // terms (x·θ²/2) of one another, near-ties of many pairs.
    const double r = rnd.u(1, 10), c = std::pow(10.0, rnd.u(-3, -1)), pitch = 2 * r + rnd.u(1, 30);
    const double shift = rnd.u(-20, 20);
    Row even;
    for (int i = 0; i < pegs; ++i) {
      even.pegs.push_back({shift + pitch * i, r});
      even.holes.push_back({shift + pitch * i, r + c, {}});
    }
    const double l = std::pow(10.0, rnd.u(-2, 1.5));
    for (Tilt t : {Tilt::Plus, Tilt::Minus}) check.compare(even, l, t);
    // Where the contact and the corner leaving its hole coincide: bisect the
    // depth between a contact (deep) and a corner out (shallow) by the
    // reference, then compare at both ends of the bracket.
    Row deep = random_row(rnd, pegs);
    for (Tilt t : {Tilt::Plus, Tilt::Minus}) {
      double a = 1e-3, b = 30;
      if (largest_tilt_stepped(deep, a, t).limit == TiltLimit::Contact ||
          largest_tilt_stepped(deep, b, t).limit != TiltLimit::Contact)
        continue;
      for (int it = 0; it < 60; ++it) {
        const double m = 0.5 * (a + b);
        (largest_tilt_stepped(deep, m, t).limit == TiltLimit::Contact ? b : a) = m;
      }
      check.compare(deep, a, t);
      check.compare(deep, b, t);
    }
  }
  WARN("direct " << check.certified << ", stepped " << check.stepped << " (contact " << check.contact
                  << ", at the cap " << check.leaves << "), declined closed untilted " << declined_closed);
  CHECK(declined_closed > 100);
  CHECK(check.certified > 2000);
  CHECK(check.contact > 1000);
  CHECK(check.leaves > 300);
}
