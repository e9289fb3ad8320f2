// Chamfered mouths for a row (row_chamfer.hpp, issue 23): two pegs with one
// chamfer on both holes equal chamfer.hpp's functions and the insertion's
// gradients (insertion_model.hpp) with the sites mapped; one and three pegs,
// with equal and unequal chamfers, by hand from lines through two points (the
// face through A and B, the flank through two of its points, the tip plane
// through the two corners); the gradients against central differences of the
// gap on its branch.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include "../../lib/src/insertion_model.hpp"
#include "dualpeg/errors.hpp"
#include "rng.hpp"
#include "dualpeg/row_chamfer.hpp"

using namespace dualpeg;

using dualpeg_test::Rng;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = std::numbers::pi / 180;
// The branches of a site of each level (chamfer.hpp): a tip corner on its
// wall or face, a mouth edge against the flank or open.
std::array<ChamferKind, 2> branches(Level level) {
  if (level == Level::Tip) return {ChamferKind::Wall, ChamferKind::ChamferFace};
  return {ChamferKind::MouthEdge, ChamferKind::Open};
}

// |a − b|, 0 when both are the same infinity.
double diff(double a, double b) { return a == b ? 0.0 : std::abs(a - b); }
double diff(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return (a - b).cwiseAbs().maxCoeff(); }
double diff(const SiteState& a, const SiteState& b, double extent) {
  return std::max({diff(a.gap, b.gap), diff(a.gap_per_x0, b.gap_per_x0) * extent, diff(a.p_OC, b.p_OC),
                   diff(a.n, b.n) * extent, diff(a.p_H, b.p_H)});
}

// Two random pegs that fit untilted with a chamfer that leaves wall between
// the holes (sharp one time in five).
struct PairCase {
  Parts g;
  Holes h;
  Chamfer ch;
};
PairCase random_pair(Rng& rnd) {
  PairCase p;
  p.g.r1 = rnd.u(0.5, 10);
  p.g.r2 = rnd.i(0, 3) == 0 ? p.g.r1 : rnd.u(0.5, 10);
  p.g.sp = p.g.r1 + p.g.r2 + rnd.u(0.5, 40);
  const double c1 = std::pow(10.0, rnd.u(-4, -1)), c2 = std::pow(10.0, rnd.u(-4, -1));
  p.h = {p.g.r1 + c1, p.g.r2 + c2};
  p.g.sh = p.g.sp + rnd.u(-0.98, 0.98) * (c1 + c2);
  const double wall = p.g.sh - p.h.R1 - p.h.R2;
  p.ch = {rnd.i(0, 4) == 0 ? 0.0 : rnd.u(0.01, 0.45) * std::min(wall, 4.0), rnd.u(15, 75) * kDeg};
  validate(p.g, p.h, p.ch);
  return p;
}

// A pose near the mouths: an offset within the chamfer and clearance, a depth
// from above the chamfer's lower edge to well below it, a small tilt.
Pose random_pose(Rng& rnd, double room, double hc) {
  return {rnd.u(-1, 1) * room, rnd.u(0.02, 3) * std::max(hc, room),
          rnd.sign() * std::pow(10.0, rnd.u(-5, -1.3))};
}

// A random row of n pegs that fits untilted, each hole its own chamfer (sharp
// one time in four), validated.
Row random_row(Rng& rnd, int n) {
  for (;;) {
    Row row;
    const double shift_p = rnd.u(-20, 20), shift_h = rnd.u(-20, 20);
    double x = 0;
    for (int i = 0; i < n; ++i) {
      const double r = rnd.u(1, 10);
      if (i > 0) x += row.pegs.back().r + r + rnd.u(1, 30);
      const double c = rnd.u(2e-3, 0.1);
      const Chamfer ch{rnd.i(0, 3) == 0 ? 0.0 : rnd.u(0.02, 0.4), rnd.u(20, 70) * kDeg};
      row.pegs.push_back({x + shift_p, r});
      row.holes.push_back({x + shift_p + shift_h + rnd.u(-0.95, 0.95) * c, r + c, ch});
    }
    try {
      validate(row);
      return row;
    } catch (const InputError&) {
    }
  }
}

double extent_of(const Row& row) {
  return row.holes.back().x + row.holes.back().R - (row.holes.front().x - row.holes.front().R);
}

// The test's own geometry of a chamfered row (independent of row_chamfer.cpp),
// from the pose's definition p_H = (x0, l) + [c s; −s c]·p_P (parts.hpp) and
// the signed distance of a point to the line through two points, made
// positive on the side of a given inner point. `hc` are the heights worked out
// by hand in each test.
struct HandSite {
  ChamferKind kind;
  double margin, gap;
  Eigen::Vector2d p_H, n_H;  // n_H: unit, towards `inner`
};
struct Line {
  Eigen::Vector2d a, b;
  Eigen::Vector2d u() const { return (b - a).normalized(); }
  // Signed distance of p, > 0 on the side of `inner`.
  double distance(const Eigen::Vector2d& p, const Eigen::Vector2d& inner) const {
    const auto cross = [&](const Eigen::Vector2d& q) {
      return u().x() * (q - a).y() - u().y() * (q - a).x();
    };
    return cross(inner) > 0 ? cross(p) : -cross(p);
  }
  Eigen::Vector2d normal_towards(const Eigen::Vector2d& inner) const {
    const Eigen::Vector2d n(-u().y(), u().x());
    return n.dot(inner - a) > 0 ? n : Eigen::Vector2d(-n);
  }
  Eigen::Vector2d foot(const Eigen::Vector2d& p) const { return a + (p - a).dot(u()) * u(); }
};
// On the natural branch, or on `forced` (ChamferFace only with a chamfer).
HandSite hand_site(const Row& row, const std::vector<double>& hc, const Pose& pose, RowSite s,
                   std::optional<ChamferKind> forced = std::nullopt) {
  const auto to_H = [&](double x, double z) -> Eigen::Vector2d {
    const double c = std::cos(pose.theta), sn = std::sin(pose.theta);
    return {pose.x0 + c * x + sn * z, pose.l - sn * x + c * z};
  };
  const RowPeg& peg = row.pegs[static_cast<std::size_t>(s.peg)];
  const RowHole& hole = row.holes[static_cast<std::size_t>(s.peg)];
  const double h = hc[static_cast<std::size_t>(s.peg)], w = hole.chamfer.width;
  const bool right = s.flank == Flank::Right;
  const double flank = right ? peg.x + peg.r : peg.x - peg.r,
               wall = right ? hole.x + hole.R : hole.x - hole.R;
  const Eigen::Vector2d B(wall, h), A(right ? wall + w : wall - w, 0.0);
  const Eigen::Vector2d hole_axis(hole.x, h), peg_axis = to_H(peg.x, 0);
  HandSite out{};
  if (s.level == Level::Tip) {
    const Eigen::Vector2d corner = to_H(flank, 0);
    out.margin = w == 0 ? kInf : corner.y() - h;
    out.kind = forced.value_or(out.margin >= 0 ? ChamferKind::Wall : ChamferKind::ChamferFace);
    out.p_H = corner;
    if (out.kind == ChamferKind::Wall) {  // below B: the vertical wall, horizontally
      out.gap = right ? wall - corner.x() : corner.x() - wall;
      out.n_H = {right ? -1.0 : 1.0, 0.0};
    } else {  // above B: the face's line through A and B
      const Line face{A, B};
      out.gap = face.distance(corner, hole_axis);
      out.n_H = face.normal_towards(hole_axis);
    }
    return out;
  }
  // B below the tip plane (the line through the two corners), away from the pegs: Open.
  const Line tips{to_H(peg.x - peg.r, 0), to_H(peg.x + peg.r, 0)};
  out.margin = tips.distance(B, to_H(peg.x, -1));
  out.kind = forced.value_or(out.margin > 0 ? ChamferKind::MouthEdge : ChamferKind::Open);
  if (out.kind == ChamferKind::Open) {
    out.gap = kInf;
    out.p_H = out.n_H = Eigen::Vector2d::Zero();
    return out;
  }
  const Line side{to_H(flank, 0), to_H(flank, -1)};  // the flank, up the peg
  out.gap = -side.distance(B, peg_axis);             // B outside the flank: apart
  out.p_H = side.foot(B);
  out.n_H = side.normal_towards(peg_axis);
  return out;
}

// Every site of the row at the pose against the hand: the natural kind and
// margin, and on every branch the gap, contact point, normal (in H) and
// ∂gap/∂x0 (the hand's gap at x0 ± 1/2: it is affine in x0); the all-sites
// forms too. Counts the natural kinds seen.
void check_by_hand(const Row& row, const std::vector<double>& hc, const Pose& pose,
                   std::array<int, 4>& seen) {
  const double tol = 1e-12 * extent_of(row);
  const RowChamfers ch(row);
  for (std::size_t i = 0; i < hc.size(); ++i)
    CHECK(std::abs(ch.cut[i].height - hc[i]) <= 1e-15 * (1 + hc[i]));
  const auto kinds = natural_kinds(row, ch, pose);
  const auto gaps = chamfered_gaps(row, ch, pose, kinds);
  for (int i = 0; i < 4 * row.size(); ++i) {
    const RowSite s = row_site_at(i);
    INFO(site_name(s) << " at x0 = " << pose.x0 << ", l = " << pose.l << ", theta = " << pose.theta);
    const HandSite want = hand_site(row, hc, pose, s);
    ++seen[static_cast<std::size_t>(want.kind)];
    CHECK(natural_kind(row, pose, s) == want.kind);
    CHECK(kinds[static_cast<std::size_t>(i)] == want.kind);
    CHECK(diff(branch_margin(row, pose, s), want.margin) <= tol);
    CHECK(diff(branch_margin(row, ch, pose, s), want.margin) <= tol);
    CHECK(diff(gaps[static_cast<std::size_t>(i)], want.gap) <= tol);
    // Every branch of the site (a face only with a chamfer), natural or not.
    for (ChamferKind kind : branches(s.level)) {
      if (kind == ChamferKind::ChamferFace && row.holes[static_cast<std::size_t>(s.peg)].chamfer.width == 0)
        continue;
      INFO(chamfer_kind_name(kind));
      const HandSite on = hand_site(row, hc, pose, s, kind);
      const SiteState got = chamfered_site_state(row, pose, s, kind);
      CHECK(diff(got.gap, on.gap) <= tol);
      CHECK(diff(chamfered_site_state(row, ch, pose, s, kind), got, 1) == 0);
      if (kind == ChamferKind::Open) continue;
      CHECK(diff(got.p_H, on.p_H) <= tol);
      CHECK(diff(normal_in_hole_frame(pose, got), on.n_H) <= 1e-12);
      const double ahead = hand_site(row, hc, {pose.x0 + 0.5, pose.l, pose.theta}, s, kind).gap;
      const double behind = hand_site(row, hc, {pose.x0 - 0.5, pose.l, pose.theta}, s, kind).gap;
      CHECK(std::abs(got.gap_per_x0 - (ahead - behind)) <= 1e-9);
    }
  }
  for (int i = 4 * row.size(); i < kMaxRowSites; ++i) {
    CHECK(gaps[static_cast<std::size_t>(i)] == kInf);
    CHECK(kinds[static_cast<std::size_t>(i)] == ChamferKind::Open);
  }
}

}  // namespace

TEST_CASE("row chamfers: two pegs with one chamfer equal the pair's, sites mapped (issue 23)",
          "[row][chamfer]") {
  Rng rnd(2306);
  double worst = 0, worst_gradient = 0;
  int near_switch = 0;
  std::array<int, 4> seen{};
  for (int run = 0; run < 2000; ++run) {
    const PairCase pc = random_pair(rnd);
    const Row row = row_of(pc.g, pc.h, pc.ch);
    const RowChamfers rch(row);
    const double hc = pc.ch.height(), extent = pc.g.sh + pc.h.R1 + pc.h.R2, tol = 1e-12 * extent;
    InsertionProblem problem;
    problem.parts = pc.g;
    problem.holes = pc.h;
    problem.chamfer = pc.ch;
    const insertion::Model model(problem);
    const double room = pc.ch.width + clearance_left(pc.g, pc.h) + clearance_right(pc.g, pc.h);
    for (int k = 0; k < 3; ++k) {
      const Pose pose = random_pose(rnd, room, hc);
      const Eigen::Vector3d q(pose.x0, pose.theta, pose.l);
      // Random branches for the all-sites forms.
      std::array<ChamferKind, 8> pair_kinds{};
      std::array<ChamferKind, kMaxRowSites> row_kinds{};
      for (Site s : kAllSites) {
        ChamferKind kind = branches(s.level)[static_cast<std::size_t>(rnd.i(0, 1))];
        if (kind == ChamferKind::ChamferFace && pc.ch.width == 0) kind = ChamferKind::Wall;
        pair_kinds[static_cast<std::size_t>(index(s))] = kind;
        row_kinds[static_cast<std::size_t>(index(row_site(s)))] = kind;
      }
      const auto pair_gaps = chamfered_gaps(pc.g, pc.h, pc.ch, hc, pose, pair_kinds);
      const auto row_gaps = chamfered_gaps(row, rch, pose, row_kinds);
      const auto pair_natural = natural_kinds(pc.g, pc.h, pc.ch, hc, pose);
      const auto row_natural = natural_kinds(row, rch, pose);
      for (Site s : kAllSites) {
        const RowSite rs = row_site(s);
        const auto i = static_cast<std::size_t>(index(s)), j = static_cast<std::size_t>(index(rs));
        INFO("run " << run << ", " << site_name(s));
        worst = std::max(worst, diff(pair_gaps[i], row_gaps[j]) / extent);
        const double margin = branch_margin(pc.g, pc.h, pc.ch, pose, s);
        worst = std::max({worst, diff(margin, branch_margin(row, pose, rs)) / extent,
                          diff(margin, branch_margin(row, rch, pose, rs)) / extent});
        // A kind is the margin's sign: only a margin within round-off of 0 may differ.
        if (std::abs(margin) <= tol) {
          ++near_switch;
        } else {
          CHECK(natural_kind(row, pose, rs) == natural_kind(pc.g, pc.h, pc.ch, pose, s));
          CHECK(row_natural[j] == pair_natural[i]);
          ++seen[static_cast<std::size_t>(pair_natural[i])];
        }
        for (ChamferKind kind : branches(s.level)) {
          if (kind == ChamferKind::ChamferFace && pc.ch.width == 0) continue;  // no face: NaN
          const SiteState want = chamfered_site_state(pc.g, pc.h, pc.ch, pose, s, kind);
          worst = std::max({worst, diff(want, chamfered_site_state(row, pose, rs, kind), extent) / extent,
                            diff(want, chamfered_site_state(row, rch, pose, rs, kind), extent) / extent});
          const Eigen::Vector3d g_pair = model.gap_gradient(q, i, kind);
          const Eigen::Vector3d g_row = gap_gradient(row, rch, pose, rs, kind);
          CHECK(g_row == gap_gradient(row, pose, rs, kind));
          // Components (1, length, 1): the θ one is a length.
          worst_gradient =
              std::max(worst_gradient,
                       (g_pair - g_row).cwiseAbs().cwiseQuotient(Eigen::Vector3d(1, extent, 1)).maxCoeff());
        }
      }
      for (std::size_t j = 8; j < kMaxRowSites; ++j) CHECK(row_gaps[j] == kInf);
    }
  }
  INFO("worst relative difference " << worst << ", gradient " << worst_gradient
                                    << ", margins within "
                                       "round-off of a switch "
                                    << near_switch);
  CHECK(worst <= 1e-12);
  CHECK(worst_gradient <= 1e-12);
  CHECK(near_switch <= 5);
  // The poses reach every branch naturally, and often.
  for (int n : seen) CHECK(n >= 1000);
}

TEST_CASE("row chamfers: one and three pegs with one chamfer, by hand (issue 23)", "[row][chamfer]") {
  std::array<int, 4> seen{};
  SECTION("one peg (Whitney's), 45 degrees: h_c = W") {
    Row row;
    row.pegs = {{0.0, 5.0}};
    row.holes = {{0.02, 5.05, {0.5, 45 * kDeg}}};
    validate(row);
    const std::vector<double> hc = {0.5};
    // l = 0.2, θ = 0.01: both tip corners at z = 0.2 ± 5·sin 0.01 ≈ 0.25, 0.15,
    // above B (z = 0.5): on the faces; B is then below the tip plane: both
    // mouths Open.
    const Pose shallow{0.3, 0.2, 0.01};
    for (Flank f : {Flank::Left, Flank::Right}) {
      CHECK(natural_kind(row, shallow, {0, f, Level::Tip}) == ChamferKind::ChamferFace);
      CHECK(natural_kind(row, shallow, {0, f, Level::Mouth}) == ChamferKind::Open);
    }
    // The left corner (0.3 − 5·cos 0.01, 0.2 + 5·sin 0.01) against the face
    // from A = (−5.53, 0) to B = (−5.03, 0.5): the line x − z = −5.53, the
    // corner's distance (x − z + 5.53)/√2 towards the axis.
    const double cx = 0.3 - 5 * std::cos(0.01), cz = 0.2 + 5 * std::sin(0.01);
    CHECK(chamfered_site_state(row, shallow, {0, Flank::Left, Level::Tip}, ChamferKind::ChamferFace).gap ==
          Approx((cx - cz + 5.53) / std::sqrt(2.0)).epsilon(1e-13));
    check_by_hand(row, hc, shallow, seen);
    // Deeper (l = 2): the corners below B on the walls, the edges B against the flanks.
    const Pose deep{-0.01, 2.0, -0.004};
    for (Flank f : {Flank::Left, Flank::Right}) {
      CHECK(natural_kind(row, deep, {0, f, Level::Tip}) == ChamferKind::Wall);
      CHECK(natural_kind(row, deep, {0, f, Level::Mouth}) == ChamferKind::MouthEdge);
    }
    check_by_hand(row, hc, deep, seen);
    check_by_hand(row, hc, {0.05, 0.52, 0.003}, seen);
    check_by_hand(row, hc, {-0.2, 0.45, -0.02}, seen);
  }
  SECTION("three pegs, 30 degrees on every hole: h_c = W·√3") {
    Row row;
    row.pegs = {{-30.0, 5.0}, {0.0, 4.0}, {30.0, 6.0}};
    row.holes = {
        {-29.98, 5.05, {0.4, 30 * kDeg}}, {0.01, 4.03, {0.4, 30 * kDeg}}, {30.02, 6.04, {0.4, 30 * kDeg}}};
    validate(row);
    const double h = 0.4 * std::sqrt(3.0);
    const std::vector<double> hc = {h, h, h};
    for (const Pose& pose : {Pose{0.01, 0.3, 0.002}, Pose{-0.1, 0.7, 0.01}, Pose{0.02, 0.69, -0.004},
                             Pose{0.0, 1.5, 0.03}, Pose{0.15, 0.2, -0.001}})
      check_by_hand(row, hc, pose, seen);
  }
  // Every branch is met somewhere.
  for (int n : seen) CHECK(n >= 1);
}

TEST_CASE("row chamfers: unequal chamfers, each hole its own, by hand (issue 23)", "[row][chamfer]") {
  // Hole 1: W = 0.3 at 30° (h_c = 0.3·√3 ≈ 0.520); hole 2 sharp; hole 3:
  // W = 0.8 at 60° (h_c = 0.8/√3 ≈ 0.462). The pair cannot have these.
  Row row;
  row.pegs = {{-30.0, 5.0}, {0.0, 4.0}, {30.0, 6.0}};
  row.holes = {
      {-29.98, 5.05, {0.3, 30 * kDeg}}, {0.01, 4.03, {0.0, 45 * kDeg}}, {30.02, 6.04, {0.8, 60 * kDeg}}};
  validate(row);
  const std::vector<double> hc = {0.3 * std::sqrt(3.0), 0.0, 0.8 / std::sqrt(3.0)};
  std::array<int, 4> seen{};
  // At l = 0.5, θ = 0.002: peg 1's corners at z = 0.5 + 0.002·(35, 25) ≈ 0.57,
  // 0.55 are below its B (0.520): walls; peg 3's at 0.5 − 0.002·(24, 36) ≈
  // 0.452, 0.428 are above its B (0.462): faces. One chamfer for all would put
  // them on the same side.
  const Pose pose{0.01, 0.5, 0.002};
  for (Flank f : {Flank::Left, Flank::Right}) {
    CHECK(natural_kind(row, pose, {0, f, Level::Tip}) == ChamferKind::Wall);
    CHECK(natural_kind(row, pose, {2, f, Level::Tip}) == ChamferKind::ChamferFace);
    // The sharp hole: walls, and its edges at z = 0 against the flanks, as row.hpp.
    const RowSite tip{1, f, Level::Tip}, mouth{1, f, Level::Mouth};
    CHECK(branch_margin(row, pose, tip) == kInf);
    CHECK(natural_kind(row, pose, mouth) == ChamferKind::MouthEdge);
    CHECK(diff(chamfered_site_state(row, pose, tip, ChamferKind::Wall), site_state(row, pose, tip), 1) == 0);
    CHECK(diff(chamfered_site_state(row, pose, mouth, ChamferKind::MouthEdge), site_state(row, pose, mouth),
               1) <= 1e-14);
  }
  // Peg 3's right corner (0.01 + 36·cos θ, 0.5 − 36·sin θ) against hole 3's
  // face from A = (36.86, 0) to B = (36.06, 0.8/√3): its direction (−0.8, 0.8/√3)
  // is (−√3, 1)/2, the normal towards the axis (−1, −√3)/2.
  const double c = std::cos(0.002), sn = std::sin(0.002);
  const double cx = 0.01 + 36 * c, cz = 0.5 - 36 * sn;
  CHECK(chamfered_site_state(row, pose, {2, Flank::Right, Level::Tip}, ChamferKind::ChamferFace).gap ==
        Approx(-((cx - 36.86) + std::sqrt(3.0) * cz) / 2).epsilon(1e-12));
  for (const Pose& p : {pose, Pose{-0.02, 0.3, -0.003}, Pose{0.0, 0.49, 0.0005}, Pose{0.05, 1.2, 0.02},
                        Pose{-0.1, 0.1, 0.001}})
    check_by_hand(row, hc, p, seen);
  for (int n : seen) CHECK(n >= 1);
}

TEST_CASE("row chamfers: exact gradients against central differences on every branch (issue 23)",
          "[row][chamfer]") {
  Rng rnd(2307);
  double worst = 0;
  std::array<int, 4> seen{};
  for (int run = 0; run < 300; ++run) {
    const Row row = random_row(rnd, rnd.i(1, 5));
    const RowChamfers ch(row);
    const double extent = extent_of(row);
    double hc_max = 0;
    for (const RowChamfers::Cut& k : ch.cut) hc_max = std::max(hc_max, k.height);
    // Near the offset that fits (the holes are shifted from the pegs), around the chamfers' depth.
    const double x0_fit = row.holes[0].x - row.pegs[0].x;
    const Pose pose{x0_fit + rnd.u(-0.3, 0.3), rnd.u(0.05, 2) * std::max(hc_max, 0.1),
                    rnd.sign() * std::pow(10.0, rnd.u(-4, -1.3))};
    for (int i = 0; i < 4 * row.size(); ++i) {
      const RowSite s = row_site_at(i);
      for (ChamferKind kind : branches(s.level)) {
        if (kind == ChamferKind::ChamferFace && row.holes[static_cast<std::size_t>(s.peg)].chamfer.width == 0)
          continue;
        const Eigen::Vector3d exact = gap_gradient(row, ch, pose, s, kind);
        if (kind == ChamferKind::Open) {
          CHECK(exact == Eigen::Vector3d::Zero());
          continue;
        }
        ++seen[static_cast<std::size_t>(kind)];
        // g(x0, θ, l) on the branch; steps 1e-4 in x0 and l (the gaps are affine in them), 1e-5 in θ.
        const auto g = [&](double dx, double dth, double dl) {
          return chamfered_site_state(row, ch, {pose.x0 + dx, pose.l + dl, pose.theta + dth}, s, kind).gap;
        };
        const double hx = 1e-4, ht = 1e-5;
        const Eigen::Vector3d fd((g(hx, 0, 0) - g(-hx, 0, 0)) / (2 * hx),
                                 (g(0, ht, 0) - g(0, -ht, 0)) / (2 * ht),
                                 (g(0, 0, hx) - g(0, 0, -hx)) / (2 * hx));
        // Relative 1e-6 per component, of the component or its scale (1, extent, 1).
        const Eigen::Vector3d scale(1, extent, 1);
        for (int k = 0; k < 3; ++k)
          worst = std::max(worst, std::abs(fd[k] - exact[k]) / (std::abs(exact[k]) + scale[k]));
      }
    }
  }
  INFO("worst relative difference " << worst);
  CHECK(worst <= 1e-6);
  CHECK(seen[static_cast<std::size_t>(ChamferKind::ChamferFace)] > 100);
}
