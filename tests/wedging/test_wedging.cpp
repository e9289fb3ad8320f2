// The wedging test (lib/wedging.hpp): the LP against the two-contact closed
// form and against a second exact algorithm, witnesses checked independently,
// the paper's modes against the hand-derived small-angle conditions (Whitney
// 1982 for the single peg), the three-contact question, degenerate cases.
#include <algorithm>
#include <catch2/catch.hpp>
#include <random>
#include <fmt/format.h>

#include "dualpeg/errors.hpp"
#include "oracle.hpp"

using namespace dualpeg;
using wedge_test::check_witness;
using wedge_test::unit;
using Catch::Matchers::Contains;

namespace {

void require_valid_witness(const std::vector<FrictionContact>& cs, const WedgingResult& r) {
  REQUIRE(r.possible);
  REQUIRE(r.witness.size() == cs.size());
  const auto c = check_witness(cs, r.witness);
  CHECK(c.force <= 1e-12);
  CHECK(c.moment <= 1e-12 * std::max(1.0, [&] {
          double s = 0;
          for (const auto& x : cs) s = std::max(s, x.p.norm());
          return s;
        }()));
  CHECK(c.cone <= 1e-12);
  CHECK(c.sum <= 1e-12);
}

// The small-angle condition for a pair with opposite normals ±x, written from
// the hand derivation in wedging.cpp: |Δz| ≤ μ·|Δx|.
bool hand_pair_rule(const FrictionContact& a, const FrictionContact& b) {
  if (a.n.x() == b.n.x()) return false;
  const Eigen::Vector2d d = b.p - a.p;
  return std::abs(d.y()) <= a.mu * std::abs(d.x());
}

}  // namespace

TEST_CASE("LP and the two-contact closed form agree on 10^4 random pairs; witnesses balance") {
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> pos(-20, 20), jitter(-1.2, 1.2), mu(0.02, 1.0),
      ang(-M_PI, M_PI);
  int wedging = 0, not_wedging = 0, skipped = 0;
  for (int trial = 0; trial < 10000; ++trial) {
    const Eigen::Vector2d pa(pos(rng), pos(rng)), pb(pos(rng), pos(rng));
    const Eigen::Vector2d u = (pb - pa).normalized();
    // Half the pairs with normals roughly along the segment (squeeze or stretch,
    // so that about half of those wedge), half with random normals.
    Eigen::Vector2d na, nb;
    if (trial % 2 == 0) {
      const double s = trial % 4 == 0 ? 1.0 : -1.0;
      const double base = std::atan2(s * u.y(), s * u.x());
      na = unit(base + jitter(rng) * 0.5);
      nb = unit(base + M_PI + jitter(rng) * 0.5);
    } else {
      na = unit(ang(rng));
      nb = unit(ang(rng));
    }
    const FrictionContact a{"a", pa, na, mu(rng)}, b{"b", pb, nb, mu(rng)};
    // Skip the measure-zero border (within 1e-9 rad of a cone edge).
    const auto border = [&](const FrictionContact& c, Eigen::Vector2d v) {
      double best = 1e9;
      for (double s : {1.0, -1.0}) {
        const Eigen::Vector2d w = s * v;
        const double angle = std::atan2(std::abs(c.n.x() * w.y() - c.n.y() * w.x()), c.n.dot(w));
        best = std::min(best, std::abs(angle - std::atan(c.mu)));
      }
      return best;
    };
    if (border(a, u) < 1e-9 || border(b, u) < 1e-9) {
      ++skipped;
      continue;
    }
    const std::vector<FrictionContact> cs{a, b};
    const WedgingResult r = wedging_test(cs);
    INFO(fmt::format("trial {}: a=({},{}) n=({},{}) mu={}  b=({},{}) n=({},{}) mu={}", trial,
                     pa.x(), pa.y(), na.x(), na.y(), a.mu, pb.x(), pb.y(), nb.x(), nb.y(), b.mu));
    REQUIRE(r.possible == two_contact_wedging(a, b));
    REQUIRE(r.possible == wedging_possible(cs));
    if (r.possible) {
      ++wedging;
      require_valid_witness(cs, r);
    } else {
      ++not_wedging;
      REQUIRE(r.witness.empty());
    }
  }
  // Both answers occur often enough for the agreement to mean something.
  CHECK(wedging > 2000);
  CHECK(not_wedging > 2000);
  CHECK(skipped < 10);
}

TEST_CASE("LP agrees with circuit enumeration on 10^4 random sets of 3 and 4 contacts") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-10, 10), ang(-M_PI, M_PI), mu(0.05, 0.8);
  int yes = 0, three_no_pair = 0, four_no_triple = 0;
  for (int trial = 0; trial < 10000; ++trial) {
    const int m = 3 + trial % 2;
    std::vector<FrictionContact> cs;
    for (int i = 0; i < m; ++i)
      cs.push_back({fmt::format("c{}", i), {pos(rng), pos(rng)},
                    trial % 3 == 0 ? Eigen::Vector2d(rng() % 2 ? 1.0 : -1.0, 0.0) : unit(ang(rng)),
                    mu(rng)});
    const WedgingResult r = wedging_test(cs);
    INFO("trial " << trial);
    REQUIRE(r.possible == wedge_test::circuit_wedging(cs));
    if (!r.possible) continue;
    ++yes;
    require_valid_witness(cs, r);
    bool pair = false;
    for (int i = 0; i < m; ++i)
      for (int j = i + 1; j < m; ++j)
        pair = pair || two_contact_wedging(cs[static_cast<std::size_t>(i)], cs[static_cast<std::size_t>(j)]);
    if (pair) continue;
    if (m == 3) ++three_no_pair;
    bool triple = m == 3;
    for (int drop = 0; m == 4 && drop < 4; ++drop) {
      std::vector<FrictionContact> sub;
      for (int i = 0; i < 4; ++i)
        if (i != drop) sub.push_back(cs[static_cast<std::size_t>(i)]);
      triple = triple || wedge_test::circuit_wedging(sub);
    }
    if (!triple) ++four_no_triple;
  }
  CHECK(yes > 2000);
  // The answer to "can three or four contacts wedge when no pair does?": yes,
  // both happen (the circuit oracle decides the sub-sets, independently of the LP).
  CHECK(three_no_pair > 100);
  CHECK(four_no_triple > 0);
}

// With normals ±x and one μ, a wedging set always holds a wedging subset of at
// most three contacts (the proof is in docs/wedging.md, "Can three or four contacts
// wedge…"): write a contact's cone as the segment g = z − x·τ, |τ| ≤ μ, of the
// (τ, g) plane; all segments span the same τ-interval, so the hull of a group is
// the quadrilateral of its lowest and highest end points at τ = ±μ, and two hulls
// meet when neither lies above the other at both ends. The test builds the
// subset the proof names and checks it with the circuit oracle, on sets of 4 to 6.
namespace {
double seg_g(const FrictionContact& c, double tau) { return c.p.y() - c.p.x() * tau; }

// The contacts the proof picks: for each of the two "not above at both ends"
// conditions, the extreme contact of each group at the end where it holds.
std::vector<FrictionContact> proof_subset(const std::vector<FrictionContact>& cs, double mu) {
  std::vector<std::size_t> pos, neg;
  for (std::size_t i = 0; i < cs.size(); ++i) (cs[i].n.x() > 0 ? pos : neg).push_back(i);
  const auto arg = [&](const std::vector<std::size_t>& group, double tau, bool highest) {
    std::size_t best = group.front();
    for (std::size_t i : group)
      if (highest ? seg_g(cs[i], tau) > seg_g(cs[best], tau) : seg_g(cs[i], tau) < seg_g(cs[best], tau)) best = i;
    return best;
  };
  std::vector<std::size_t> pick;
  // Condition 1: hi(+x group) >= lo(-x group) at some end; condition 2 the same with the groups swapped.
  for (int swap = 0; swap < 2; ++swap) {
    const auto& up = swap ? neg : pos;
    const auto& down = swap ? pos : neg;
    for (double tau : {-mu, mu}) {
      const std::size_t a = arg(up, tau, true), b = arg(down, tau, false);
      if (seg_g(cs[a], tau) >= seg_g(cs[b], tau)) {
        pick.push_back(a);
        pick.push_back(b);
        break;
      }
    }
  }
  std::sort(pick.begin(), pick.end());
  pick.erase(std::unique(pick.begin(), pick.end()), pick.end());
  std::vector<FrictionContact> out;
  for (std::size_t i : pick) out.push_back(cs[i]);
  return out;
}
}  // namespace

TEST_CASE("normals +-x, one mu: every wedging set of 4 to 6 contacts holds a wedging subset of at most 3") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(-10, 10), mu_law(0.05, 0.8);
  int wedging = 0, four_picked = 0, needed_three = 0;
  for (int trial = 0; trial < 6000; ++trial) {
    const int m = 4 + trial % 3;
    const double mu = mu_law(rng);
    std::vector<FrictionContact> cs;
    for (int i = 0; i < m; ++i)
      cs.push_back({fmt::format("c{}", i), {pos(rng), pos(rng)}, {i % 2 ? 1.0 : -1.0, 0.0}, mu});
    INFO("trial " << trial);
    const bool all = wedge_test::circuit_wedging(cs);
    REQUIRE(wedging_test(cs).possible == all);
    if (!all) continue;
    ++wedging;
    // The proof's picks: at most two per condition (four in all, possibly shared).
    std::vector<FrictionContact> sub = proof_subset(cs, mu);
    REQUIRE(sub.size() >= 2);
    REQUIRE(wedge_test::circuit_wedging(sub));
    if (sub.size() == 4) {
      ++four_picked;
      // Four picks: no single -x segment met the +x hull, so the -x picks lie one
      // above and one below it and hold it between them: one +x contact with them wedges.
      bool triple = false;
      for (std::size_t drop = 0; drop < 4 && !triple; ++drop) {
        std::vector<FrictionContact> t;
        for (std::size_t i = 0; i < 4; ++i)
          if (i != drop) t.push_back(sub[i]);
        triple = wedge_test::circuit_wedging(t);
      }
      REQUIRE(triple);
    }
    bool pair = false;
    for (std::size_t i = 0; i < cs.size(); ++i)
      for (std::size_t j = i + 1; j < cs.size(); ++j) pair = pair || two_contact_wedging(cs[i], cs[j]);
    if (!pair) ++needed_three;
  }
  CHECK(wedging > 1000);
  CHECK(four_picked > 10);   // the case the triple argument is for does occur
  CHECK(needed_three > 10);  // and sets that need a triple (no pair) occur too
}

TEST_CASE("three contacts wedge when no pair does: three-point bending, three-jaw chuck") {
  SECTION("normals +-x (small-angle contacts): two pushing +x at z = -3, +3, one -x at z = 0") {
    // Pure normal forces 1, 1, 2 balance: ΣFx = 1 + 1 − 2, ΣM = (−3)(1) + (3)(1) + 0 = 0.
    // Pairs: equal normals never wedge; opposite ones need |Δz| = 3 <= μ|Δx| = 0.2·10 = 2: no.
    const std::vector<FrictionContact> cs{{"p1", {-10, -3}, {1, 0}, 0.2},
                                          {"p2", {-10, 3}, {1, 0}, 0.2},
                                          {"q", {0, 0}, {-1, 0}, 0.2}};
    for (std::size_t i = 0; i < 3; ++i)
      for (std::size_t j = i + 1; j < 3; ++j) {
        CHECK_FALSE(two_contact_wedging(cs[i], cs[j]));
        CHECK_FALSE(hand_pair_rule(cs[i], cs[j]));
        const std::vector<FrictionContact> pair{cs[i], cs[j]};
        CHECK_FALSE(wedging_test(pair).possible);
      }
    const WedgingResult r = wedging_test(cs);
    require_valid_witness(cs, r);
    CHECK_THAT(r.reason, Contains("no pair wedges alone"));
  }
  SECTION("three inward normals 120 degrees apart on a disc, mu = 0.3 < tan 30 deg") {
    // The chord between two contacts makes 30° with each normal: a pair needs
    // atan μ >= 30°. The three pure normal forces meet at the centre and sum to 0.
    std::vector<FrictionContact> cs;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector2d p = 5.0 * unit(2 * M_PI * i / 3);
      cs.push_back({fmt::format("jaw{}", i), p, -p.normalized(), 0.3});
    }
    for (std::size_t i = 0; i < 3; ++i)
      for (std::size_t j = i + 1; j < 3; ++j) CHECK_FALSE(two_contact_wedging(cs[i], cs[j]));
    require_valid_witness(cs, wedging_test(cs));
  }
}

TEST_CASE("paper modes at small angle against the hand-derived conditions") {
  SECTION("default two-point outer wedges (l = 5 < mu(Sp + d) = 8), deep one does not") {
    Geometry g = default_geometry(Mode::TwoPointOuter);
    for (Tilt t : {Tilt::Plus, Tilt::Minus}) {
      const auto cs = mode_friction_contacts(Mode::TwoPointOuter, t, g);
      REQUIRE(cs.size() == 2);
      const WedgingResult r = wedging_test(cs);
      require_valid_witness(cs, r);
      CHECK_THAT(r.reason, Contains("outer.mouth") && Contains("outer.tip"));
      // The witness by hand. Tilt +: the mouth contact (−20, −5), n = +x, pushes
      // along Δ = (40, 5) towards the tip contact (20, 0), n = −x, which pushes
      // back: normals 1/2 each, z-components +0.0625 and −0.0625; with t = −z at
      // n = +x and t = +z at n = −x both tangentials are −0.0625. Tilt − is the
      // mirror image: Δ = (−40, 5), n = −x at the mouth, and both are +0.0625.
      const double tangential = t == Tilt::Plus ? -0.0625 : 0.0625;
      CHECK(r.witness[0].normal == Approx(0.5));
      CHECK(r.witness[1].normal == Approx(0.5));
      CHECK(r.witness[0].tangential == Approx(tangential));
      CHECK(r.witness[1].tangential == Approx(tangential));
    }
    g.l = 8.01;
    CHECK_FALSE(wedging_test(mode_friction_contacts(Mode::TwoPointOuter, Tilt::Plus, g)).possible);
    g.l = 7.99;
    CHECK(wedging_test(mode_friction_contacts(Mode::TwoPointOuter, Tilt::Plus, g)).possible);
  }
  SECTION("two-point inner: l < mu(Sp - d) = 4 on the default pegs") {
    Geometry g = default_geometry(Mode::TwoPointInner);
    CHECK_FALSE(wedging_test(mode_friction_contacts(Mode::TwoPointInner, Tilt::Plus, g)).possible);
    g.l = 3.99;
    for (Tilt t : {Tilt::Plus, Tilt::Minus})
      require_valid_witness(mode_friction_contacts(Mode::TwoPointInner, t, g),
                            wedging_test(mode_friction_contacts(Mode::TwoPointInner, t, g)));
  }
  SECTION("random geometries: every paper mode's verdict is its pairs' hand rule") {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> U(0, 1);
    for (int trial = 0; trial < 2000; ++trial) {
      Geometry g;  // drawn in the order mu, l, r1, r2, sp
      g.friction.mu = 0.05 + 0.6 * U(rng);
      g.l = 0.2 + 20 * U(rng);
      g.r1 = 1 + 9 * U(rng);
      g.r2 = 1 + 9 * U(rng);
      g.sh = 1;
      g.sp = g.r1 + g.r2 + 40 * U(rng);
      for (Mode m : kAllModes)
        for (Tilt t : {Tilt::Plus, Tilt::Minus}) {
          const auto cs = mode_friction_contacts(m, t, g);
          bool pair = false;
          for (std::size_t i = 0; i < cs.size(); ++i)
            for (std::size_t j = i + 1; j < cs.size(); ++j) pair = pair || hand_pair_rule(cs[i], cs[j]);
          INFO(fmt::format("{} tilt {} mu={} l={} r1={} r2={} sp={}", mode_name(m), tilt_sign(t),
                           g.friction.mu, g.l, g.r1, g.r2, g.sp));
          REQUIRE(wedging_test(cs).possible == pair);
        }
    }
  }
}

TEST_CASE("Whitney's single peg in two-point contact wedges when l < mu d") {
  // Whitney 1982: the peg's own two-point contact (inner tip corner, outer side
  // at the mouth) wedges when l/d < μ. d = 2r = 10, μ = 0.2: the border is l = 2.
  for (double mu : {0.1, 0.2, 0.5}) {
    for (double factor : {0.5, 0.99, 1.01, 3.0}) {
      Geometry g = default_geometry(Mode::FourPoint);
      g.friction.mu = mu;
      g.l = factor * mu * 2 * g.r1;
      const auto all = mode_friction_contacts(Mode::FourPoint, Tilt::Plus, g);
      // f1 = left.outer.mouth, f2 = left.inner.tip: the left peg alone.
      const std::vector<FrictionContact> peg{all[0], all[1]};
      REQUIRE(peg[0].name == "left.outer.mouth");
      REQUIRE(peg[1].name == "left.inner.tip");
      INFO("mu = " << mu << ", l = " << g.l);
      CHECK(wedging_test(peg).possible == (factor < 1));
      CHECK(two_contact_wedging(peg[0], peg[1]) == (factor < 1));
    }
  }
}

TEST_CASE("degenerate contact sets") {
  SECTION("frictionless: opposed collinear normals squeeze but do not wedge") {
    const std::vector<FrictionContact> cs{{"a", {0, 0}, {1, 0}, 0.0}, {"b", {10, 0}, {-1, 0}, 0.0}};
    const WedgingResult r = wedging_test(cs);
    CHECK_FALSE(r.possible);
    CHECK_THAT(r.reason, Contains("frictionless"));
    CHECK_FALSE(two_contact_wedging(cs[0], cs[1]));
    CHECK_FALSE(wedging_possible(cs));
  }
  SECTION("any friction at one contact makes the collinear squeeze a wedge") {
    const std::vector<FrictionContact> cs{{"a", {0, 0}, {1, 0}, 0.0}, {"b", {10, 0}, {-1, 0}, 0.1}};
    CHECK(two_contact_wedging(cs[0], cs[1]));
    require_valid_witness(cs, wedging_test(cs));
  }
  SECTION("coincident contacts: opposite normals wedge, a right angle only with enough friction") {
    const std::vector<FrictionContact> opposite{{"a", {1, 2}, {1, 0}, 0.1}, {"b", {1, 2}, {-1, 0}, 0.1}};
    CHECK(two_contact_wedging(opposite[0], opposite[1]));
    require_valid_witness(opposite, wedging_test(opposite));
    // Normals +x and +z at one point: the cones around +x and −(+z) = −z are 90°
    // apart, so they meet iff atan μa + atan μb >= 90°, i.e. μa·μb >= 1.
    std::vector<FrictionContact> corner{{"a", {1, 2}, {1, 0}, 0.8}, {"b", {1, 2}, {0, 1}, 0.8}};
    CHECK_FALSE(two_contact_wedging(corner[0], corner[1]));
    CHECK_FALSE(wedging_test(corner).possible);
    corner[0].mu = corner[1].mu = 1.1;
    CHECK(two_contact_wedging(corner[0], corner[1]));
    require_valid_witness(corner, wedging_test(corner));
  }
  SECTION("parallel normals pointing the same way never wedge") {
    std::vector<FrictionContact> cs;
    for (int i = 0; i < 5; ++i) cs.push_back({"c", {i * 1.0, i * 0.3}, {0, -1}, 0.9});
    CHECK_FALSE(wedging_test(cs).possible);
  }
  SECTION("fewer than two contacts") {
    CHECK_FALSE(wedging_test(std::vector<FrictionContact>{}).possible);
    CHECK_FALSE(wedging_test(std::vector<FrictionContact>{{"a", {0, 0}, {1, 0}, 0.5}}).possible);
  }
  SECTION("many contacts (beyond the stack buffer) still decide") {
    std::vector<FrictionContact> cs;
    for (int i = 0; i < 40; ++i) cs.push_back({"c", {i * 1.0, 0}, {0, -1}, 0.2});
    CHECK_FALSE(wedging_test(cs).possible);
    // A downward push far to the right of all the upward ones: their moment
    // about it (lever >= 61) exceeds what friction at lever 1 can hold (0.2).
    cs.push_back({"top", {100, -1}, {0, 1}, 0.2});
    CHECK_FALSE(wedging_test(cs).possible);
    // Between c7 and c8: three-point bending with them (no pair: |Δx| = 0.5 > μ·1).
    cs.push_back({"mid", {7.5, -1}, {0, 1}, 0.2});
    require_valid_witness(cs, wedging_test(cs));
    cs.pop_back();
    cs.push_back({"top2", {7.0, -1}, {0, 1}, 0.2});  // collinear with c7 and opposed: wedge
    require_valid_witness(cs, wedging_test(cs));
  }
}

TEST_CASE("bad contacts are refused naming the contact and the field") {
  const auto one = [](FrictionContact c) {
    return std::vector<FrictionContact>{c, {"ok", {0, 0}, {1, 0}, 0.2}};
  };
  CHECK_THROWS_WITH(wedging_test(one({"f1", {NAN, 0}, {1, 0}, 0.2})),
                    Contains("contact 'f1'") && Contains("position"));
  CHECK_THROWS_WITH(wedging_test(one({"f1", {0, 0}, {2, 0}, 0.2})),
                    Contains("contact 'f1'") && Contains("normal"));
  CHECK_THROWS_WITH(wedging_test(one({"f1", {0, 0}, {1, 0}, -0.1})),
                    Contains("contact 'f1'") && Contains("mu"));
  CHECK_THROWS_AS(wedging_test(one({"f1", {0, 0}, {1, 0}, INFINITY})), InputError);
}
