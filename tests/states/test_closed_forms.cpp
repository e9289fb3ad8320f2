// The small-angle closed forms of docs/states-closed-forms.md, checked with
// GiNaC on a symbolic model written here from scratch (rotation, corners,
// mouth edges, gaps), and the exact kinematics of lib against them as limits.
#include <catch2/catch.hpp>
#include <cmath>
#include <ginac/ginac.h>
#include <random>

#include "dualpeg/state_wedging.hpp"

using namespace GiNaC;

namespace {

// The symbols of the derivation.
struct Sym {
  symbol th{"theta"}, l{"l"}, x0{"x0"}, sp{"Sp"}, sh{"Sh"}, r1{"r1"}, r2{"r2"}, R1{"R1"},
      R2{"R2"};
};

// The symbolic fit, eqs. (1)-(2): p_H = (x0, l) + R p_P with R = [c s; -s c].
// Each site's gap as an expression; its zero solved for x0 gives the bound.
struct SymbolicFit {
  Sym s;
  ex c = cos(s.th), sn = sin(s.th);
  ex hole_x(const ex& px, const ex& pz) const { return s.x0 + c * px + sn * pz; }
  ex peg_x(const ex& hx, const ex& hz) const { return c * (hx - s.x0) - sn * (hz - s.l); }
  // peg: -1 left, +1 right; side: +1 outer, -1 inner (offset sign = peg * side).
  ex side_x(int peg, int side) const {
    return peg * s.sp / 2 + peg * side * (peg < 0 ? s.r1 : s.r2);
  }
  ex wall_x(int peg, int side) const {
    return peg * s.sh / 2 + peg * side * (peg < 0 ? s.R1 : s.R2);
  }
  ex tip_gap(int peg, int side) const {
    const ex sigma = peg * side;  // the wall is on the side of sigma
    return sigma * (wall_x(peg, side) - hole_x(side_x(peg, side), 0));
  }
  ex mouth_gap(int peg, int side) const {
    const ex sigma = peg * side;
    return sigma * (peg_x(wall_x(peg, side), 0) - side_x(peg, side));
  }
  ex bound(const ex& gap) const { return lsolve(gap == 0, s.x0); }
  // The pair of an upper bound (x0 <=) and a lower bound (x0 >=) closes when
  // F = upper - lower reaches 0.
  ex pair(const ex& upper_gap, const ex& lower_gap) const {
    return bound(upper_gap) - bound(lower_gap);
  }
};

ex small_angle(const ex& e, const symbol& th, int order) {
  return series_to_poly(e.series(th == 0, order)).expand();
}

}  // namespace

TEST_CASE("GiNaC: zero-tilt fit and the two-point relations to second order", "[closed-forms]") {
  SymbolicFit f;
  const Sym& s = f.s;
  const ex c1 = s.R1 - s.r1, c2 = s.R2 - s.r2, delta = s.sh - s.sp;
  // Which bounds are upper: moving x0 to +x closes the gap of the sites facing +x.
  const ex lit = f.tip_gap(-1, -1), rot = f.tip_gap(+1, +1);
  const ex lom = f.mouth_gap(-1, +1), rim = f.mouth_gap(+1, -1);
  REQUIRE(diff(lit, s.x0).is_equal(-1));
  REQUIRE(diff(rot, s.x0).is_equal(-1));
  REQUIRE(diff(lom, s.x0).expand().is_equal(cos(s.th)));
  REQUIRE(diff(rim, s.x0).expand().is_equal(cos(s.th)));
  struct Case {
    const char* name;
    ex F, room, k;
  };
  // eqs. (5)-(8): F = room - l·θ + k·θ² + O(θ³) with the rooms of eq. (3).
  const Case cases[] = {
      {"two-point inner", f.pair(lit, rim), c1 + c2 - delta, (s.r1 - s.r2) / 2},
      {"two-point outer", f.pair(rot, lom), c1 + c2 + delta, (s.r2 - s.r1) / 2},
      {"left peg's own", f.pair(lit, lom), 2 * c1, -s.sp / 2},
      {"right peg's own", f.pair(rot, rim), 2 * c2, s.sp / 2},
  };
  for (const auto& cs : cases) {
    INFO(cs.name);
    const ex at_zero = cs.F.subs(s.th == 0).expand();
    CHECK((at_zero - cs.room).expand().is_zero());
    const ex second = small_angle(cs.F, s.th, 3);
    CHECK((second - (cs.room - s.l * s.th + cs.k * pow(s.th, 2))).expand().is_zero());
    // Exactly linear in the depth with slope -tan θ (eq. 4).
    CHECK((diff(cs.F, s.l) * cos(s.th) + sin(s.th)).expand().normal().is_zero());
  }
  // eq. (9): the differences of the rooms that decide which pair closes first.
  CHECK((cases[0].room - cases[1].room + 2 * delta).expand().is_zero());
  CHECK((cases[0].room - cases[2].room - (c2 - c1 - delta)).expand().is_zero());
  CHECK((cases[1].room - cases[2].room - (c2 - c1 + delta)).expand().is_zero());
  CHECK((cases[2].room - cases[3].room - 2 * (c1 - c2)).expand().is_zero());
}

namespace {

struct PartsWithHoles {
  dualpeg::Geometry g;
  dualpeg::Holes h;
};

// A geometry with clearances c1, c2 and Sh − Sp = delta.
PartsWithHoles parts(double c1, double c2, double delta, double r1 = 5, double r2 = 4) {
  PartsWithHoles p;
  p.g.friction.mu = 0.2;
  p.g.l = 1;
  p.g.r1 = r1;
  p.g.r2 = r2;
  p.g.sp = 30;
  p.g.sh = 30 + delta;
  p.h = {r1 + c1, r2 + c2};
  return p;
}

dualpeg::SiteSet sites(std::initializer_list<const char*> names) {
  dualpeg::SiteSet s;
  for (const char* n : names) s.insert(dualpeg::parse_site(n));
  return s;
}

}  // namespace

TEST_CASE("exact forming depth tends to the closed forms at theta = 1e-4 ... 1e-6",
          "[closed-forms][limits]") {
  using namespace dualpeg;
  struct Case {
    PartsWithHoles p;
    SiteSet pair;
    double room, k;
  };
  const double c1 = 0.03, c2 = 0.02;
  const std::vector<Case> cases = {
      // inner: Sh − Sp = 0.03 > |c1 − c2|
      {parts(c1, c2, 0.03), sites({"left.inner.tip", "right.inner.mouth"}), c1 + c2 - 0.03, 0.5},
      // outer: Sp − Sh = 0.03
      {parts(c1, c2, -0.03), sites({"left.outer.mouth", "right.outer.tip"}), c1 + c2 - 0.03, -0.5},
      // own right (c2 < c1, |Sh − Sp| < c1 − c2)
      {parts(c1, c2, 0.002), sites({"right.outer.tip", "right.inner.mouth"}), 2 * c2, 15},
  };
  for (const auto& cs : cases)
    for (double theta : {1e-4, 1e-5, 1e-6}) {
      const FormingDepth f = forming_depth(cs.p.g, cs.p.h, theta);
      REQUIRE(f.exists);
      CHECK(f.active == cs.pair);
      // First order (θ·l ≈ room) is off by O(θ); the second-order form
      // θ·l = room + k·θ² by O(θ²·(room + ...)) relative.
      const double first = std::abs(f.l * theta - cs.room) / cs.room;
      const double second = std::abs(f.l * theta - (cs.room + cs.k * theta * theta)) / cs.room;
      INFO("theta " << theta << " first " << first << " second " << second);
      CHECK(first <= 40 * theta * theta / cs.room * 30 + 1e-11);
      CHECK(second <= 10 * theta * theta + 1e-11);
    }
}

TEST_CASE("which state is reached: the closed-form condition of eq. (9) on random parts",
          "[closed-forms]") {
  using namespace dualpeg;
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<> u(0, 1);
  int counts[4] = {0, 0, 0, 0};
  for (int i = 0; i < 2000; ++i) {
    const bool equal = i % 2 == 0;
    const double c1 = 0.005 + 0.05 * u(rng), c2 = equal ? c1 : 0.005 + 0.05 * u(rng);
    const double delta = (2 * u(rng) - 1) * 0.95 * (c1 + c2);
    const double rooms[4] = {c1 + c2 - delta, c1 + c2 + delta, 2 * c1, 2 * c2};
    int best = 0;
    for (int k = 1; k < 4; ++k)
      if (rooms[k] < rooms[best]) best = k;
    // Skip near-ties (those are the three- and four-point states).
    bool clear = true;
    for (int k = 0; k < 4; ++k)
      if (k != best && rooms[k] - rooms[best] < 0.02 * rooms[best]) clear = false;
    if (!clear) continue;
    const PartsWithHoles p = parts(c1, c2, delta);
    // Deep, so the tilt is ~1e-4 and the second-order terms do not matter.
    const double l = rooms[best] / 1e-4;
    const LargestTilt lt = largest_tilt(p.g, p.h, l, Tilt::Plus);
    const State st = name_state(lt.active, Tilt::Plus, lt.limit);
    // eq. (9): inner iff Sh − Sp > |c1 − c2|, outer iff Sp − Sh > |c1 − c2|,
    // else the tighter peg's own two-point contact.
    if (delta > std::abs(c1 - c2)) {
      CHECK(st.mode == Mode::TwoPointInner);
      ++counts[0];
    } else if (-delta > std::abs(c1 - c2)) {
      CHECK(st.mode == Mode::TwoPointOuter);
      ++counts[1];
    } else {
      CHECK_FALSE(st.mode);
      CHECK(st.name.find(c1 < c2 ? "left peg's own" : "right peg's own") == 0);
      ++counts[c1 < c2 ? 2 : 3];
    }
    // With equal clearances the paper's conditions hold: Sp < Sh gives inner.
    if (equal) CHECK((st.mode == Mode::TwoPointInner) == (p.g.sp < p.g.sh));
  }
  for (int n : counts) CHECK(n > 50);
}

TEST_CASE("unequal clearances: Sp < Sh does not give two-point inner", "[closed-forms]") {
  using namespace dualpeg;
  // Sh − Sp = 0.005 > 0 (the paper's inner condition), but c2 − c1 = 0.02 > 0.005.
  const PartsWithHoles p = parts(0.01, 0.03, 0.005);
  const LargestTilt lt = largest_tilt(p.g, p.h, 100, Tilt::Plus);
  const State st = name_state(lt.active, Tilt::Plus, lt.limit);
  CHECK_FALSE(st.mode);
  CHECK(st.active == sites({"left.inner.tip", "left.outer.mouth"}));
}

TEST_CASE("smallest wedging tilt: exact tends to room/(mu * spread) as clearances shrink",
          "[closed-forms][wedging]") {
  using namespace dualpeg;
  double previous = 1;
  for (double scale : {1.0, 0.1, 0.01}) {
    // Two-point outer, the default-like geometry, clearances scaled down.
    const PartsWithHoles p = parts(0.025 * scale, 0.025 * scale, -0.02 * scale, 5, 5);
    const auto onsets = wedging_onsets(p.g, p.h, p.g.friction, Tilt::Plus);
    const auto& outer = onsets[1];
    REQUIRE(outer.found);
    CHECK(outer.pair == sites({"left.outer.mouth", "right.outer.tip"}));
    CHECK(outer.room == Approx(0.03 * scale).epsilon(1e-9));
    CHECK(outer.spread == Approx(40).epsilon(1e-12));
    const double rel = std::abs(outer.theta_exact - outer.theta_small_angle) / outer.theta_small_angle;
    INFO("scale " << scale << " relative difference " << rel);
    CHECK(rel < 3 * outer.theta_small_angle + 1e-9);  // O(θ): 2.5·θ here
    CHECK(rel < previous);
    previous = rel;
    // At the onset the pair forms at the depth where l = μ·Δx (eq. 10).
    CHECK(outer.depth_at_onset == Approx(0.2 * 40).epsilon(0.02));
  }
}
