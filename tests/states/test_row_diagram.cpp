// The jamming diagram of a row's state (row_diagram.hpp, issue 23): the
// small-angle contacts against contacts.hpp's placement for two pegs and
// against the exact normals of row.hpp; one contact's vertical line and two
// contacts' line by hand; a paper mode's ties (k) as mode_line takes them; the
// refusals name the state.
#include <catch2/catch.hpp>

#include <cmath>

#include "dualpeg/contacts.hpp"
#include "dualpeg/errors.hpp"
#include "dualpeg/row_diagram.hpp"

using namespace dualpeg;
using Catch::Matchers::Contains;

namespace {

Row three_pins() {  // geometries/parts/three-pins.toml without the chamfer
  Row row;
  row.pegs = {{-12.0, 3.0}, {0.0, 2.5}, {9.0, 2.0}};
  row.holes = {{-12.0, 3.02, {}}, {0.01, 2.53, {}}, {9.0, 2.03, {}}};
  return row;
}

RowState state_of(std::initializer_list<RowSite> sites, Tilt t = Tilt::Plus) {
  RowState st;
  for (RowSite s : sites) st.active.insert(s);
  st.tilt = t;
  return st;
}

}  // namespace

TEST_CASE("two pegs: a row site's small-angle contact is contacts.hpp's of the same site") {
  Parts p;
  p.r1 = 4, p.r2 = 6, p.sp = 25, p.sh = 25.01;
  const Holes h{4.03, 6.02};
  const Geometry g(p, Friction{0.3}, 7.5);
  const Row row = row_of(p, h);
  for (Site s : kAllSites) {
    const PlacedContact pair = place(Contact{"f1", s.peg, s.side, s.level}, g);
    const PlacedContact mine = place(row, g.l, row_site(s));
    CHECK(mine.p_OC.x() == Approx(pair.p_OC.x()).margin(1e-12));
    CHECK(mine.p_OC.y() == Approx(pair.p_OC.y()).margin(1e-12));
    CHECK(mine.n_x == pair.n_x);
    // Mirroring: row.hpp's peg i <-> N+1-i, flank swapped, is contacts.hpp's left <-> right peg.
    CHECK(mirrored(row_site(s), 2) == row_site(mirrored(s)));
  }
  CHECK(moment_radius(row) == g.r());
}

TEST_CASE("a row site's normal has the sign of the exact one at a small tilt") {
  const Row row = three_pins();
  for (int i = 0; i < 4 * row.size(); ++i) {
    const RowSite s = row_site_at(i);
    const SiteState exact = site_state(row, {0.001, 2.0, 0.003}, s);
    const PlacedContact c = place(row, 2.0, s);
    CHECK(c.n_x == (exact.n.x() > 0 ? 1.0 : -1.0));
    CHECK(c.p_OC.x() == exact.p_OC.x());                     // on the flank, exactly
    CHECK(c.p_OC.y() == Approx(exact.p_OC.y()).margin(0.05));  // the mouth's foot to O(θ)
  }
  CHECK(mirrored(RowSite{0, Flank::Left, Level::Mouth}, 3) == RowSite{2, Flank::Right, Level::Mouth});
  CHECK(mirrored(RowSite{1, Flank::Right, Level::Tip}, 3) == RowSite{1, Flank::Left, Level::Tip});
}

TEST_CASE("one contact: the vertical line X = -n/mu and the strip") {
  // One normal force f: Fx = -n f, Fz = mu f (A f = -w), so X = Fx/Fz = -n/mu.
  const Row row = three_pins();
  const double mu = 0.25;
  const RowStateDiagram d = row_state_diagram(row, {mu}, 2.0, state_of({{1, Flank::Left, Level::Tip}}));
  REQUIRE(d.plus.vertical);
  REQUIRE(d.minus.vertical);
  CHECK(d.plus.x == Approx(-1 / mu));                       // peg2.left: n = +1
  CHECK(d.minus.x == Approx(1 / mu));                       // mirrored: peg2.right, n = -1
  CHECK(d.sites_minus.contains({1, Flank::Right, Level::Tip}));
  CHECK_FALSE(d.region.bounded);
  CHECK_FALSE(d.mode);
}

TEST_CASE("two contacts of three pins: the line by hand") {
  // peg1.left.mouth (x = -15, z = -l, n = +1) and peg3.right.tip (x = 11, z = 0,
  // n = -1). With Fz = 1: f1 + f2 = 1/mu and f1 - f2 = -X, so
  // f1 = (1/mu - X)/2, f2 = (1/mu + X)/2, and
  //   M = -[f1 (z1 n1 + mu x1) + f2 (z2 n2 + mu x2)] = -[f1 (-l - 15 mu) + f2 (11 mu)],
  // Y = M/r: slope = -(-(-l - 15 mu)/2 + 11 mu/2)/r = -(l + 26 mu)/(2r),
  // intercept = -((-l - 15 mu) + 11 mu)/(2 mu r) = (l + 4 mu)/(2 mu r).
  const Row row = three_pins();
  const double mu = 0.2, l = 3.0, r = 7.5 / 3;
  const RowStateDiagram d = row_state_diagram(
      row, {mu}, l, state_of({{0, Flank::Left, Level::Mouth}, {2, Flank::Right, Level::Tip}}));
  CHECK(d.r == Approx(r));
  CHECK(d.plus.slope == Approx(-(l + 26 * mu) / (2 * r)));
  CHECK(d.plus.intercept == Approx((l + 4 * mu) / (2 * mu * r)));
  CHECK(d.plus.x_min == Approx(-1 / mu));
  CHECK(d.plus.x_max == Approx(1 / mu));
  // Its mirror: peg3.right.mouth (x = 11, z = -l, n = -1), peg1.left.tip (x = -15, n = +1):
  // f(peg1) = (1/mu - X)/2, f(peg3) = (1/mu + X)/2,
  // M = -[f(peg1)(-15 mu) + f(peg3)(l + 11 mu)]: slope = -(15 mu + l + 11 mu)/(2r),
  // intercept = -(-15 mu + l + 11 mu)/(2 mu r).
  CHECK(d.minus.slope == Approx(-(l + 26 * mu) / (2 * r)));
  CHECK(d.minus.intercept == Approx(-(l - 4 * mu) / (2 * mu * r)));
  CHECK_FALSE(d.region.empty());
}

TEST_CASE("two pegs: a paper mode's state takes the mode's ties and k") {
  Parts p;
  p.r1 = 5, p.r2 = 5, p.sp = 30, p.sh = 30;
  const Geometry g(p, Friction{0.2}, 5.0);
  const Row row = row_of(p, Holes{5.025, 5.025});
  for (Mode m : {Mode::ThreePointOuter, Mode::ThreePointInner, Mode::FourPoint, Mode::TwoPointInner})
    for (Tilt t : {Tilt::Plus, Tilt::Minus}) {
      RowState st;
      st.active = row_sites(mode_sites(m, t));
      st.tilt = t;
      st.mode = m;
      const ForceRatios kq{2.5, 0.4};
      const RowStateDiagram d = row_state_diagram(row, g.friction, g.l, st, kq);
      const SlidingLine plus = mode_line(m, Tilt::Plus, g, kq), minus = mode_line(m, Tilt::Minus, g, kq);
      CHECK(d.plus.slope == Approx(plus.slope).margin(1e-12));
      CHECK(d.plus.intercept == Approx(plus.intercept).margin(1e-12));
      CHECK(d.minus.slope == Approx(minus.slope).margin(1e-12));
      CHECK(d.minus.intercept == Approx(minus.intercept).margin(1e-12));
      CHECK(d.plus.jam_side == plus.jam_side);
      CHECK(d.sites_plus == row_sites(mode_sites(m, Tilt::Plus)));
    }
}

TEST_CASE("states without a line are refused naming the state") {
  const Row row = three_pins();
  RowState three = state_of(
      {{0, Flank::Left, Level::Mouth}, {1, Flank::Right, Level::Tip}, {2, Flank::Right, Level::Tip}});
  CHECK_THROWS_WITH(row_state_diagram(row, {0.2}, 2.0, three),
                    Contains("at depth 2, tilt +: contact at peg1.left.mouth + peg2.right.tip + peg3.right.tip") &&
                        Contains("3 contacts that are not one of the paper's modes"));
  CHECK_THROWS_WITH(row_state_diagram(row, {0.2}, 2.0, RowState{}), Contains("no contact"));
  RowState leaves = state_of({{2, Flank::Right, Level::Tip}});
  leaves.limit = TiltLimit::LeavesHole;
  CHECK_THROWS_WITH(row_state_diagram(row, {0.2}, 2.0, leaves), Contains("peg3 leaves its hole"));
  // Two contacts on one flank share one normal: their forces cannot balance Fx for any X but one.
  const RowState one_flank = state_of({{1, Flank::Left, Level::Tip}, {1, Flank::Left, Level::Mouth}});
  CHECK_THROWS_AS(row_state_diagram(row, {0.2}, 2.0, one_flank), InputError);
  CHECK_THROWS_WITH(row_state_diagram(row, {0.2}, 0.0, three), Contains("depth"));
}
