// Checks of the quasi-static insertion (insertion.hpp) and the chamfer
// geometry (chamfer.hpp) against answers derived by hand here, Whitney's
// single-peg results (D. E. Whitney, "Quasi-static assembly of compliantly
// supported rigid parts", ASME J. Dyn. Sys. Meas. Control 104:65–77, 1982),
// and the states helper's largest tilt (states.hpp, a different algorithm).
#include <catch2/catch.hpp>

#include "../common/random_insertion.hpp"
#include "../common/worked_insertion.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <nlohmann/json.hpp>

#include "../cli/run.hpp"
#include "dualpeg/chamfer.hpp"
#include "dualpeg/errors.hpp"
#include "dualpeg/insertion.hpp"
#include "dualpeg/states.hpp"

using namespace dualpeg;

namespace {

// The worked example of docs/insertion.md (tests/common/worked_insertion.hpp).
InsertionProblem dual_problem() { return dualpeg::test::worked_insertion(); }

// A single peg through the same code: the right hole is so large (R2 = 8 for
// a 5 mm peg) that the right peg never touches; the left peg (d = 10, D = 10.1)
// is Whitney's peg, its axis 7 to the left of O.
InsertionProblem single_peg_problem() {
  InsertionProblem p;
  p.parts = {5.0, 5.0, 14.0, 14.0};
  p.friction = {0.2};
  p.holes = {5.05, 8.0};
  p.chamfer = {0.0};
  p.compliance = {10, 1e4, 2};
  p.error = {0.0, 0.01};
  p.depth_max = 30;
  p.steps = 300;
  return p;
}

// Every step: the support wrench is the springs' at the pose (by hand), the
// contact forces plus the support wrench balance to 1e-9 relative, normals
// ≥ 0, friction μ·N on the tangent pointing up, no gap below −1e-12, touching
// gaps zero.
void check_every_step(const InsertionProblem& p, const InsertionResult& r) {
  const double mu = p.friction.mu, rr = p.parts.r(), lc = p.compliance.lc;
  for (const InsertionStep& s : r.steps) {
    INFO("depth " << s.pose.l);
    const double th = s.pose.theta;
    const double fx = -p.compliance.kx * (s.pose.x0 - lc * std::sin(th) - p.error.eps0);
    // Round-off of the deflection formed here from the pose (the solver keeps
    // the deflections themselves).
    const double fx_round = 1e-13 * p.compliance.kx * (std::abs(s.pose.x0) + lc + std::abs(p.error.eps0));
    REQUIRE(std::abs(s.wrench[0] - fx) <= fx_round);
    // S − O = (−Lc sin θ, −Lc cos θ); M = p_z·F_x − p_x·F_z + the angular spring.
    // A stuck step has no F_z (no equilibrium): its M is the springs' alone.
    REQUIRE(std::isnan(s.wrench[1]) == !s.sliding);
    const double fz = s.sliding ? s.wrench[1] : 0.0;
    const double spring = -p.compliance.ktheta * (th - p.error.theta0);
    const double m = spring - lc * std::cos(th) * fx + lc * std::sin(th) * fz;
    REQUIRE(std::abs(s.wrench[2] - m) <=
            lc * fx_round + 1e-13 * p.compliance.ktheta * std::abs(th) +
                1e-12 * (std::abs(spring) + lc * std::abs(fx) + lc * std::abs(fz)));
    Eigen::Vector3d sum(s.wrench[0], fz, s.wrench[2] / rr);
    double size = sum.norm();
    for (const SiteForce& f : s.forces) {
      REQUIRE(f.n_H.norm() == Approx(1.0).epsilon(1e-12));
      REQUIRE(std::abs(f.n_H.dot(f.t_H)) < 1e-12);
      REQUIRE(f.t_H.y() < 0);  // up: opposes insertion
      if (!s.sliding) continue;
      REQUIRE(f.normal >= 0);
      REQUIRE(f.tangential == Approx(mu * f.normal).margin(1e-15));
      const Eigen::Vector2d F = f.normal * f.n_H + f.tangential * f.t_H;
      const Eigen::Vector2d d = f.p_H - Eigen::Vector2d(s.pose.x0, s.pose.l);
      const Eigen::Vector3d w(F.x(), F.y(), (d.y() * F.x() - d.x() * F.y()) / rr);
      sum += w;
      size += w.norm();
    }
    // Relative to the forces, but not below 1e-9 of a force the springs
    // make at a deflection of 1e-3 of the parts' extent (just past a
    // contact's closing the forces are round-off-sized; the model's own floor
    // uses a force scale at least this large).
    const double floor = 1e-9 * (p.compliance.kx * 1e-3 * (p.parts.sh + p.holes.R1 + p.holes.R2) +
                                 p.compliance.ktheta * 1e-3 / rr);
    if (s.sliding && size > 0) REQUIRE(sum.norm() / std::max(size, floor) <= 1e-9);
    for (Site site : kAllSites) {
      const ChamferKind k = natural_kind(p.parts, p.holes, p.chamfer, s.pose, site);
      const double gap = chamfered_site_state(p.parts, p.holes, p.chamfer, s.pose, site, k).gap;
      REQUIRE(gap >= -1e-12);
      if (s.sliding && s.active.contains(site)) REQUIRE(std::abs(gap) <= 1e-12);
    }
  }
}

// Whether a step is a two-point contact in Whitney's sense: touching sites
// pushed from opposite sides (normals with opposite x components).
bool opposed_contacts(const InsertionStep& s) {
  bool left = false, right = false;
  for (const SiteForce& f : s.forces) (f.n_H.x() > 0 ? right : left) = true;
  return left && right;
}

}  // namespace

TEST_CASE("chamfer face: gap and normal of an untilted tip corner, by hand", "[chamfer]") {
  const Geometry g = default_geometry(Mode::TwoPointInner);
  const Holes h{5.025, 5.025};
  for (double deg : {30.0, 45.0, 60.0}) {
    const double a = deg * std::numbers::pi / 180;
    const Chamfer ch{0.5, a};
    const double hc = 0.5 / std::tan(a);
    // The left peg's inner corner at x = −15 + 5 + x0, depth z = l (untilted);
    // the left hole's inner wall at x_w = −15.01 + 5.025, its face at depth z
    // at x_w + W − z·tan α; the perpendicular distance is the horizontal one
    // times cos α; the normal points to the axis (−x) and up: (−cos α, −sin α).
    const double x0 = 0.2, l = 0.4 * hc;
    const Pose pose{x0, l, 0.0};
    const Site s{Peg::Left, Side::Inner, Level::Tip};
    REQUIRE(natural_kind(g, h, ch, pose, s) == ChamferKind::ChamferFace);
    const SiteState st = chamfered_site_state(g, h, ch, pose, s, ChamferKind::ChamferFace);
    const double xw = -15.01 + 5.025, x_face = xw + 0.5 - l * std::tan(a), x = -10 + x0;
    CHECK(st.gap == Approx((x_face - x) * std::cos(a)).margin(1e-14));
    const Eigen::Vector2d n = normal_in_hole_frame(pose, st);
    CHECK(n.x() == Approx(-std::cos(a)).margin(1e-14));
    CHECK(n.y() == Approx(-std::sin(a)).margin(1e-14));
  }
}

TEST_CASE("chamfer: the mouth edge is the chamfer's lower edge, distance to the tilted side by hand",
          "[chamfer]") {
  const Geometry g = default_geometry(Mode::TwoPointInner);
  const Holes h{5.025, 5.025};
  const Chamfer ch{0.5, std::numbers::pi / 4};
  const Pose pose{0.01, 3.0, 0.004};
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  for (Site site : kAllSites) {
    if (site.level != Level::Mouth) continue;
    REQUIRE(natural_kind(g, h, ch, pose, site) == ChamferKind::MouthEdge);
    // The side x = xs of P passes through its corner; B = (x_w, h_c); the
    // signed distance of B from the side along +x of P, (c, −s) in H, times
    // the site's sign σ (positive on the side away from the wall).
    const double peg = site.peg == Peg::Left ? -1 : 1;
    const double sigma = site.side == Side::Outer ? peg : -peg;
    const double xs = peg * 15 + sigma * 5, xw = peg * 15.01 + sigma * 5.025;
    const Eigen::Vector2d corner(pose.x0 + c * xs, pose.l - s * xs);
    const Eigen::Vector2d b(xw, 0.5);
    const double expected = sigma * (b - corner).dot(Eigen::Vector2d(c, -s));
    const SiteState st = chamfered_site_state(g, h, ch, pose, site, ChamferKind::MouthEdge);
    CHECK(st.gap == Approx(expected).margin(1e-13));
    // The contact point is B's foot on the side: B = foot + σ·gap·(c, −s).
    CHECK((st.p_H + sigma * st.gap * Eigen::Vector2d(c, -s) - b).norm() < 1e-13);
  }
}

TEST_CASE("chamfer: without a chamfer every site is parts.hpp's", "[chamfer]") {
  const Geometry g = default_geometry(Mode::TwoPointOuter);
  const Holes h{5.03, 5.03};
  const Chamfer none{0.0};
  for (const Pose& pose : {Pose{0.0, 2.0, 0.001}, Pose{-0.01, 6.0, -0.003}}) {
    for (Site s : kAllSites) {
      const ChamferKind k = natural_kind(g, h, none, pose, s);
      CHECK(k == (s.level == Level::Tip ? ChamferKind::Wall : ChamferKind::MouthEdge));
      const SiteState a = chamfered_site_state(g, h, none, pose, s, k), b = site_state(g, h, pose, s);
      CHECK(a.gap == b.gap);
      CHECK((a.p_H - b.p_H).norm() == 0);
    }
  }
}

TEST_CASE("chamfer validation names the field", "[chamfer]") {
  const Geometry g = default_geometry(Mode::TwoPointInner);
  const Holes h{5.025, 5.025};
  CHECK_THROWS_WITH(validate(g, h, Chamfer{-0.1}), Catch::Contains("width"));
  CHECK_THROWS_WITH(validate(g, h, Chamfer{0.1, 0.0}), Catch::Contains("angle"));
  CHECK_THROWS_WITH(validate(g, h, Chamfer{10.0}), Catch::Contains("no wall between the holes"));
}

TEST_CASE("dual pegs with a chamfer: checked at every step, centre far above gives two-point "
          "contact, centre at the tips does not (the RCC)", "[insertion]") {
  InsertionProblem far = dual_problem();
  const InsertionResult a = insert(far);
  check_every_step(far, a);
  REQUIRE(a.outcome == InsertionOutcome::Inserted);
  bool crossing = false, two_point = false;
  for (const auto& s : a.steps) {
    crossing = crossing || s.on_chamfer;
    two_point = two_point || (opposed_contacts(s) && s.state.mode == Mode::TwoPointInner);
  }
  CHECK(crossing);
  CHECK(two_point);

  InsertionProblem rcc = dual_problem();
  rcc.compliance = {10, 1e3, 0.0};
  const InsertionResult b = insert(rcc);
  check_every_step(rcc, b);
  REQUIRE(b.outcome == InsertionOutcome::Inserted);
  for (const auto& s : b.steps) {
    INFO("depth " << s.pose.l);
    CHECK_FALSE(opposed_contacts(s));
  }
  CHECK(b.stats.reversed_slips == 0);
}

// A contact's slip is the motion of its material point since the previous
// record, along −t: the point is p_H taken back into P at this step's pose,
// p_P = R(θ)ᵀ·(p_H − (x0, l)), and forward at the previous step's. At 60 grid
// steps the continuation takes internal steps between records (events cut
// them), and the slip is still the previous record's, not the last internal
// pose's (it was, before 2026-12-24: the golden slips changed with the step
// pattern's round-off).
TEST_CASE("insertion: each slip is measured from the previous recorded step", "[insertion]") {
  InsertionProblem p = dual_problem();
  p.steps = 60;
  const InsertionResult r = insert(p);
  REQUIRE(r.steps.size() > 2);
  int checked = 0;
  for (std::size_t k = 1; k < r.steps.size(); ++k) {
    const InsertionStep& now = r.steps[k];
    const Pose& was = r.steps[k - 1].pose;
    if (!now.sliding) continue;
    for (const SiteForce& f : now.forces) {
      const double c = std::cos(now.pose.theta), s = std::sin(now.pose.theta);
      const Eigen::Vector2d d = f.p_H - Eigen::Vector2d(now.pose.x0, now.pose.l);
      const Eigen::Vector2d p_P(c * d.x() - s * d.y(), s * d.x() + c * d.y());
      const double c0 = std::cos(was.theta), s0 = std::sin(was.theta);
      const Eigen::Vector2d before(was.x0 + c0 * p_P.x() + s0 * p_P.y(), was.l - s0 * p_P.x() + c0 * p_P.y());
      INFO("step " << k << " at depth " << now.pose.l << ", " << site_name(f.site));
      CHECK(f.slip == Approx(-(f.p_H - before).dot(f.t_H)).margin(1e-12));
      ++checked;
    }
  }
  CHECK(checked > 60);
}

// Stage 2's Newton may end without the residual at its last iterate, when the
// contraction it measured puts the steps after it below round-off
// (insertion_equilibrium.cpp). Every sliding step of random runs (the
// issue-22 ranges: Kθ to 1e6 and arms Lc to 4000, whose moments' round-off
// is the largest) is checked here from its record alone: the support wrench
// and the contact forces balance to 1e-10 of their sum (check_every_step
// asks 1e-9; the same floor, 1e-9 of a spring force at a deflection of 1e-3
// of the extent). Measured: 1.4e-11 at worst (6.8e-12 before a site's line
// was taken once a run), 5e-11 with the solve that evaluated every
// residual; a solve stopped as soon as its residual is below 1e-10 reaches
// 1.9e-8 and fails 12 steps.
TEST_CASE("insertion: every sliding step of random runs balances to 1e-10 of its forces", "[insertion]") {
  dualpeg_test::Draw d(2412);
  int steps = 0;
  double worst = 0;
  for (int run = 0; run < 60; ++run) {
    const InsertionProblem p = dualpeg_test::random_problem(d, 50);
    InsertionResult r;
    try {
      r = insert(p);
    } catch (const ModelLimitError&) {
      continue;  // the pegs turned out of their holes: no run to check
    }
    const double rr = p.parts.r();
    const double floor = 1e-9 * (p.compliance.kx * 1e-3 * (p.parts.sh + p.holes.R1 + p.holes.R2) +
                                 p.compliance.ktheta * 1e-3 / rr);
    for (const InsertionStep& s : r.steps) {
      if (!s.sliding || s.forces.empty()) continue;
      Eigen::Vector3d sum(s.wrench[0], s.wrench[1], s.wrench[2] / rr);
      double size = sum.norm();
      for (const SiteForce& f : s.forces) {
        const Eigen::Vector2d F = f.normal * f.n_H + f.tangential * f.t_H;
        const Eigen::Vector2d arm = f.p_H - Eigen::Vector2d(s.pose.x0, s.pose.l);
        const Eigen::Vector3d w(F.x(), F.y(), (arm.y() * F.x() - arm.x() * F.y()) / rr);
        sum += w;
        size += w.norm();
      }
      const double balance = sum.norm() / std::max(size, floor);
      worst = std::max(worst, balance);
      INFO("run " << run << " at depth " << s.pose.l);
      CHECK(balance <= 1e-10);
      ++steps;
    }
  }
  CHECK(steps > 1000);
  WARN(steps << " sliding steps with contact; the worst balance " << worst);
}

TEST_CASE("continuation and the step minimiser (either solver) at every step reach the same equilibria",
          "[insertion]") {
  InsertionProblem p = dual_problem();
  p.steps = 60;
  for (const StepSolver solver : {StepSolver::ActiveSet, StepSolver::Ipopt}) {
  INFO(step_solver_name(solver));
  const InsertionResult a = insert(p, {false, 500, solver});
  const InsertionResult b = insert(p, {true, 500, solver});
  REQUIRE(a.steps.size() == b.steps.size());
  CHECK(b.stats.stage1_solves >= static_cast<int>(b.steps.size()) - 1);
  CHECK(a.stats.stage1_solves < b.stats.stage1_solves);
  // Ipopt at every grid step and sub-step (the event search's trials by the
  // active-set solver, Continuation in insertion_driver.cpp).
  if (solver == StepSolver::Ipopt)
    CHECK(b.stats.ipopt_solves >= p.steps);
  else
    CHECK(b.stats.ipopt_solves == 0);
  // An event step's depth is located to 1e-9 (the two runs' brackets
  // differ), so its F_z may differ by the force's slope over that depth:
  // the run's steepest |ΔF_z/Δdepth| between steps 1e-6 or more apart.
  double slope = 0;
  for (std::size_t i = 1; i < a.steps.size(); ++i) {
    const double dz = a.steps[i].support_depth - a.steps[i - 1].support_depth;
    if (dz >= 1e-6 && a.steps[i].sliding && a.steps[i - 1].sliding)
      slope = std::max(slope, std::abs(a.steps[i].wrench[1] - a.steps[i - 1].wrench[1]) / dz);
  }
  for (std::size_t i = 0; i < a.steps.size(); ++i) {
    INFO("step " << i);
    const double dz = std::abs(a.steps[i].support_depth - b.steps[i].support_depth);
    // An event's far side is where the checks first see the new set (a
    // closing gap below Model::gap_floor): within 1e-7 of the located event.
    const bool far_side = !a.steps[i].event.empty() && a.steps[i].event.rfind("before: ", 0) != 0;
    CHECK(dz <= (far_side ? 1e-7 : 1e-9));
    CHECK(a.steps[i].active == b.steps[i].active);
    CHECK(a.steps[i].pose.x0 == Approx(b.steps[i].pose.x0).margin(1e-10));
    CHECK(a.steps[i].pose.theta == Approx(b.steps[i].pose.theta).margin(1e-12));
    CHECK(a.steps[i].wrench[1] == Approx(b.steps[i].wrench[1]).margin(1e-8 + slope * dz));
  }
  }
}

// Found by a random search of compliances (Kx 1..100, Kθ 1e2..1e5, Lc 0..60)
// and errors in the design box: both failed before the fixes named.
TEST_CASE("Ipopt at every step from a tilted start with the centre at the tips: the free steps are "
          "the springs at rest", "[insertion]") {
  // Newton on the empty set stopped at round-off-sized forces (1e-300) whose
  // "relative" balance is O(1): the free first step was refused (exit 3).
  InsertionProblem p = dual_problem();
  p.friction.mu = 0.15;
  p.compliance = {100, 100, 0};
  p.error = {-0.3, 0.002};
  p.steps = 60;
  const InsertionResult a = insert(p);
  const InsertionResult b = insert(p, {true, 500, StepSolver::Ipopt});
  check_every_step(p, b);
  REQUIRE(b.steps.size() >= 2);
  REQUIRE(b.steps[0].active.empty());
  // The rest pose by hand: S = (ε0, z_S) with Lc = 0 is O itself, θ = θ0.
  CHECK(b.steps[0].pose.x0 == p.error.eps0);
  CHECK(b.steps[0].pose.theta == p.error.theta0);
  CHECK(b.steps[0].wrench.norm() == 0);
  // At 0.864966 the right peg's inner corner leaves its chamfer face as the
  // mouth edge B closes on its flank (two events within 1e-10). Both runs
  // stopped there, jammed: "no sliding equilibrium", found from the face-side
  // pose. One exists, and every step past it passes check_every_step's
  // balance and signs (insertion_driver.cpp: coincident events).
  check_every_step(p, a);
  const auto past_the_edge = [](const InsertionResult& r) {
    return std::any_of(r.steps.begin(), r.steps.end(),
                       [](const InsertionStep& s) { return s.sliding && s.pose.l > 0.87; });
  };
  CHECK(past_the_edge(a));
  CHECK(past_the_edge(b));
  CHECK(a.outcome == b.outcome);
  REQUIRE(a.steps.size() == b.steps.size());
  for (std::size_t i = 0; i < a.steps.size(); ++i) {
    INFO("step " << i);
    CHECK(a.steps[i].active == b.steps[i].active);
    CHECK(a.steps[i].pose.x0 == Approx(b.steps[i].pose.x0).margin(1e-10));
  }
}

TEST_CASE("a stuck step names only sites that touch: a mouth edge below the peg's tip is not a "
          "contact", "[insertion]") {
  // The stuck pose put right.inner.mouth's edge below the tip (Open, no
  // normal), and the wedging test refused its zero normal: InputError out
  // of insert(), "normal must be a unit vector (got 0, 0)".
  InsertionProblem p = dual_problem();
  p.friction.mu = 0.16235801561683555;
  p.compliance = {2.0011275668753452, 125.8617721719928, 5.4005827189038147};
  p.error = {-0.19797154233170938, -0.00094604640824812809};
  p.steps = 60;
  InsertionResult r;
  REQUIRE_NOTHROW(r = insert(p));
  check_every_step(p, r);  // every force has a unit normal
  for (const InsertionStep& s : r.steps)
    for (Site site : kAllSites)
      if (s.active.contains(site))
        CHECK(natural_kind(p.parts, p.holes, p.chamfer, s.pose, site) != ChamferKind::Open);
}

TEST_CASE("single peg, rigid tilt: two-point contact begins where the tilted peg spans the hole "
          "(Whitney: l = c·D/θ in small angle)", "[insertion][whitney]") {
  InsertionProblem p = single_peg_problem();
  const double theta = 0.005, d = 10, D = 10.1;
  p.compliance = {10, 1e9, 0.0};  // Kθ → ∞: the tilt stays θ0
  p.error = {0.0, theta};
  p.depth_max = 22;
  p.steps = 2200;
  const InsertionResult r = insert(p);
  check_every_step(p, r);
  // Exact by hand: a peg of width d tilted by θ spans D when
  //   D = d / cos θ + l_c·tan θ,
  // l_c the depth of its tip corner on the far wall (the side through the
  // mouth edge meets the wall l_c lower, tan θ per unit depth). That corner is
  // the left peg's inner corner at x_P = −Sp/2 + r = −2: z_H = l + 2·sin θ.
  const double l_corner = (D - d / std::cos(theta)) / std::tan(theta);
  const double l_expected = l_corner - 2 * std::sin(theta);
  // Whitney's small-angle form, with the clearance ratio c = (D − d)/D:
  // l ≈ c·D/θ = (D − d)/θ (equal to c·d/θ to first order in c).
  const double whitney = (D - d) / theta;
  CHECK(std::abs(l_expected - whitney) / whitney < theta);
  const InsertionStep* first = nullptr;
  for (const auto& s : r.steps)
    if (opposed_contacts(s)) {
      first = &s;
      break;
    }
  REQUIRE(first);
  const double step = (p.depth_max - r.steps.front().support_depth) / p.steps;
  CHECK(first->pose.l >= l_expected - 1e-6);
  CHECK(first->pose.l <= l_expected + step + 1e-6);
  CHECK(first->active.contains({Peg::Left, Side::Inner, Level::Tip}));
  CHECK(first->active.contains({Peg::Left, Side::Outer, Level::Mouth}));
}

TEST_CASE("single peg, two-point contact: the insertion force follows Whitney's closed form",
          "[insertion][whitney]") {
  const InsertionProblem p = single_peg_problem();
  const InsertionResult r = insert(p);
  check_every_step(p, r);
  REQUIRE(r.outcome == InsertionOutcome::Inserted);
  // Small angle, by hand (after Whitney 1982's two-point analysis), in the
  // frame O: the tip contact N1 at (x_t, 0) with normal −x, the mouth contact
  // N2 at (x_m, −l) with normal +x, friction μ·N up at both; the support at
  // S = (−Lc·θ, −Lc) carries F_x = −Kx·(x0 − Lc·θ − ε0), the push F_z and
  // M_s = −Kθ·(θ − θ0). The geometry fixes x0 = x_w − x_t and the tilt
  // (exactly: D = d/cos θ + l_c·tan θ with l_c = l + 2·sin θ, see the test
  // above; θ ≈ (D − d)/l in small angle). The law is evaluated at the run's
  // tilt: F_z depends on θ − θ0, which is small just after the contact forms,
  // so the small-angle tilt would be a poor stand-in there.
  //   ΣFx:  F_x − N1 + N2 = 0
  //   ΣFz:  F_z − μ·N1 − μ·N2 = 0
  //   ΣM:   M_s − Lc·F_x + Lc·θ·F_z + μ·x_t·N1 + (μ·x_m − l)·N2 = 0
  // give N1 = F_x + N2, F_z = μ·(F_x + 2·N2) and
  //   N2 = (Lc·F_x − M_s − μ·Lc·θ·F_x − μ·x_t·F_x) / (2μ·Lc·θ + μ·(x_t + x_m) − l).
  const double mu = 0.2, d = 10, D = 10.1, Lc = 2, kx = 10, kt = 1e4, th0 = 0.01;
  const double xt = -7 + 5, xm = -7 - 5, xw = -7 + 5.05;
  int compared = 0;
  double last_relative = 1, offset_worst = 0, on_axis_worst = 0;
  for (const auto& s : r.steps) {
    if (!opposed_contacts(s)) continue;
    const double l = s.pose.l, th = s.pose.theta, x0 = xw - xt;
    CHECK(d / std::cos(th) + (l + 2 * std::sin(th)) * std::tan(th) == Approx(D).epsilon(1e-12));
    CHECK(th == Approx((D - d) / l).epsilon(d * th * th / (D - d) + 2 * th));
    const double Fx = -kx * (x0 - Lc * th), Ms = -kt * (th - th0);
    const double N2 = (Lc * Fx - Ms - mu * Lc * th * Fx - mu * xt * Fx) /
                      (2 * mu * Lc * th + mu * (xt + xm) - l);
    const double Fz = mu * (Fx + 2 * N2);
    // The small-angle form drops terms of relative order θ (normals tilted by
    // θ, friction along the tilted side, sin θ ≈ θ): allow 10·θ of the size of
    // the terms that make F_z.
    INFO("depth " << l << ": exact " << s.wrench[1] << ", small-angle " << Fz);
    CHECK(std::abs(s.wrench[1] - Fz) <= 10 * th * mu * (std::abs(Fx) + 2 * std::abs(N2)));
    last_relative = std::abs(s.wrench[1] / Fz - 1);
    // Whitney's closed form as printed puts the support on the peg's axis
    // (x_t = r, x_m = −r). Here the support sits 7 mm off it, as a dual
    // pegs' support sits Sp/2 off each peg: the on-axis form misses the
    // offset's moment (issue 22 item 5; the README's qualification).
    const double N2_axis = (Lc * Fx - Ms - mu * Lc * th * Fx - mu * 5 * Fx) / (2 * mu * Lc * th - l);
    on_axis_worst = std::max(on_axis_worst, std::abs(s.wrench[1] / (mu * (Fx + 2 * N2_axis)) - 1));
    offset_worst = std::max(offset_worst, last_relative);
    ++compared;
  }
  CHECK(compared > 100);
  CHECK(last_relative < 0.01);  // at l = 30, θ ≈ 0.0033
  // Measured (docs/insertion.md quotes them): over the whole two-point phase
  // the offset form agrees to 3 %, the on-axis form is off by 19 %.
  INFO("offset form worst " << offset_worst << ", on-axis form worst " << on_axis_worst);
  CHECK(offset_worst < 0.05);
  CHECK(on_axis_worst > 4 * offset_worst);
  WARN("Whitney's two-point force: the offset form within " << offset_worst << ", the on-axis form within "
                                                            << on_axis_worst);
}

// A zero-width fit, |Sh − Sp| = c1 + c2 (issue 22, "degenerate fits"): at
// θ = 0 the pegs are pinched between two walls with four sites touching and
// the pegs slide down upright. By hand, in O's frame (x right, z down, the
// centre at the tips: Lc = 0, so S = O), the θ-moment of a force F at p is
// F_x·p_z − F_z·p_x (a turn δθ moves p by δθ·(p_z, −p_x)). The wrist turns the
// pegs toward θ0 and the diagonal pair that resists it is loaded: for inner
// walls (Sh − Sp = c1 + c2) and θ0 < 0 the left hole's inner mouth edge a
// (x = r1 − Sp/2, z = −(l − h), pushing −x) and the right peg's inner tip b
// (x = Sp/2 − r2, z = 0, pushed +x), h the chamfer's height (the mouth edge is
// its lower edge); friction μ·N up (−z) at both. Balance:
//   x:  Kx·(ε0 − x0) − N_a + N_b = 0
//   θ:  Kθ·θ0 + N_a·(l − h) + μ·N_a·(r1 − Sp/2) + μ·N_b·(Sp/2 − r2) = 0
//   z:  F_z = μ·(N_a + N_b)
// with x0 = (c1 − c2)/2 (the left peg's inner side on its hole's inner wall).
// For outer walls (Sp − Sh = c1 + c2) and θ0 < 0 the left peg's outer tip a
// (x = −Sp/2 − r1, z = 0, pushed +x) and the right hole's outer mouth edge b
// (x = Sp/2 + r2, z = −(l − h), pushing −x):
//   x:  Kx·(ε0 − x0) + N_a − N_b = 0
//   θ:  Kθ·θ0 + N_b·(l − h) + μ·N_b·(Sp/2 + r2) − μ·N_a·(Sp/2 + r1) = 0
// with x0 = (c2 − c1)/2. θ0 > 0 is the mirror image (the run mirrored: x → −x).
// With Kx·(ε0 − x0) = 0 both give N_a = N_b = Kθ·|θ0| / (l − h + μ·(ra − rb))
// (inner; outer: rb − ra): unequal pegs leave a friction moment μ·N·(ra − rb)
// that the couple's arm must beat, so below l* = h − μ·(ra − rb) no sliding
// equilibrium exists and the pegs stop at once. (With all four sites loaded
// the same sums appear: the pair is the only way.) With a chamfer the pegs
// do not reach the pinch: see the chamfer branch below.
TEST_CASE("a zero-width fit: the pinched pegs slide down upright with the forces by hand (equal and "
          "unequal pegs, inner and outer walls, with and without chamfers)",
          "[insertion][degenerate]") {
  struct Case {
    double r1, r2, c1, c2;
    bool inner;
    double chamfer;
  };
  const Case cases[] = {{5, 5, 0.01, 0.01, true, 0},     {5, 5, 0.01, 0.01, false, 0},
                        {5, 4, 0.012, 0.008, true, 0},   {5, 4, 0.012, 0.008, false, 0},
                        {5, 4, 0.012, 0.008, true, 0.3}, {4.5, 5.5, 0.006, 0.02, false, 0.3}};
  for (const Case& c : cases)
    for (const double sign : {-1.0, 1.0}) {
      InsertionProblem p;
      p.friction = {0.2};
      const double sp = 30, gap = c.c1 + c.c2;
      // θ0 > 0: the mirror image, the left peg's role taken by the right one.
      p.parts = {c.r1, c.r2, sp, c.inner ? sp + gap : sp - gap};
      p.holes = {c.r1 + c.c1, c.r2 + c.c2};
      p.chamfer = {c.chamfer};
      p.compliance = {20, 1e5, 0};
      const double x0 = c.inner ? (c.c1 - c.c2) / 2 : (c.c2 - c.c1) / 2;
      // A sharp mouth admits no lateral error at zero clearance; a chamfer
      // takes one, and the lateral spring then loads the pair unequally.
      p.error = {x0 + (c.chamfer > 0 ? 0.004 : 0.0), sign * 0.002};
      p.depth_max = 10;
      p.steps = 60;
      INFO("r1 " << c.r1 << " r2 " << c.r2 << " c1 " << c.c1 << " c2 " << c.c2 << (c.inner ? " inner" : " outer")
                 << " chamfer " << c.chamfer << " theta0 " << p.error.theta0);
      REQUIRE_NOTHROW(validate(p));
      for (const StepSolver solver : {StepSolver::ActiveSet, StepSolver::Ipopt}) {
        const InsertionResult r = insert(p, {false, 500, solver});
        const double mu = 0.2, kx = 20, kt = 1e5, h = p.chamfer.height(), th0 = std::abs(p.error.theta0);
        // In the mirrored frame (θ0 < 0) the left peg of the formulas is the
        // run's right peg when θ0 > 0.
        const double ra = sign < 0 ? c.r1 : c.r2, rb = sign < 0 ? c.r2 : c.r1;
        const double l_star = h - mu * (c.inner ? ra - rb : rb - ra);
        if (c.chamfer == 0 && r.steps.front().pose.l < l_star) {
          // Stopped at once: no step slides and the stuck one is at the start.
          CHECK(r.outcome != InsertionOutcome::Inserted);
          CHECK(r.steps.size() == 1);
          CHECK(r.depth < l_star);
          continue;
        }
        if (c.chamfer > 0) {
          // With a chamfer one tip rides its chamfer face while the other peg
          // is already in its zero-clearance hole: the pegs turn, and the peg
          // in its hole spans it at once (a single peg's two-point contact,
          // its tip against one wall and the mouth edge against its other
          // side), well above μ·d: it wedges. Whitney's condition by hand: the
          // line between the two contact points lies inside both friction
          // cones (horizontal normals), |Δz| < μ·|Δx|.
          REQUIRE(r.outcome == InsertionOutcome::Wedged);
          const InsertionStep& last = r.steps.back();
          bool own_pair = false;
          for (const SiteForce& t : last.forces)
            for (const SiteForce& m : last.forces)
              if (t.site.level == Level::Tip && m.site.level == Level::Mouth && t.site.peg == m.site.peg &&
                  t.site.side != m.site.side) {
                own_pair = true;
                const Eigen::Vector2d chord = m.p_H - t.p_H;
                CHECK(std::abs(chord.y()) < mu * std::abs(chord.x()));
              }
          CHECK(own_pair);
          continue;
        }
        REQUIRE(r.outcome == InsertionOutcome::Inserted);
        const double x0m = sign < 0 ? x0 : -x0, eps0m = sign < 0 ? p.error.eps0 : -p.error.eps0;
        int pinched = 0;
        for (const InsertionStep& s : r.steps) {
          if (!s.sliding || s.active.size() != 2 || s.on_chamfer || s.pose.l < h + 0.5) continue;
          INFO("depth " << s.pose.l);
          CHECK(std::abs(s.pose.theta) <= 1e-12);
          CHECK(std::abs(s.pose.x0 - x0) <= 1e-12);
          const double arm = s.pose.l - h, fxs = kx * (eps0m - x0m);
          double na, nb;
          if (c.inner) {
            // N_a = fxs + N_b;  −Kθ·th0 + N_a·(arm + μ(ra − Sp/2)) + μ·N_b·(Sp/2 − rb) = 0
            nb = (kt * th0 - fxs * (arm + mu * (ra - sp / 2))) / (arm + mu * (ra - sp / 2) + mu * (sp / 2 - rb));
            na = fxs + nb;
          } else {
            // N_b = fxs + N_a;  −Kθ·th0 + N_b·(arm + μ(Sp/2 + rb)) − μ·N_a·(Sp/2 + ra) = 0
            na = (kt * th0 - fxs * (arm + mu * (sp / 2 + rb))) / (arm + mu * (sp / 2 + rb) - mu * (sp / 2 + ra));
            nb = fxs + na;
          }
          double sum = 0;
          for (const SiteForce& f : s.forces) sum += f.normal;
          CHECK(sum == Approx(na + nb).epsilon(1e-9));
          CHECK(s.wrench[1] == Approx(mu * (na + nb)).epsilon(1e-9));
          CHECK(std::min(na, nb) > 0);
          CHECK(*s.stable);
          ++pinched;
        }
        CHECK(pinched >= 40);
      }
    }
}

// Near a zero-width fit (issue 22, "within round-off"): typed in decimals,
// |Sh − Sp| = 40.02 − 40 and c1 + c2 = 0.001 + 0.019 differ by 2.7e-15 (the
// doubles of 40.02, 5.001 and 5.019), which refused the parts ("do not fit
// even untilted ... by 2.66e-15"). Within 16 ulps of the parts' extent
// (parts.hpp round_off) they fit at θ = 0 at one offset, x0 = (c1 − c2)/2 =
// −0.009 (the left peg's inner side on its hole's inner wall); a miss of
// 1e-12 is still refused. And an error that lands beside the one offset does
// not enter: the fit [0.002, 0.002] of unequal clearances lies right of 0,
// and a landing at 0.001 was let in before (only |x| ≤ hi was checked for
// x ≥ 0).
TEST_CASE("near a zero-width fit: round-off fits, a landing beside the one offset does not enter",
          "[insertion][degenerate]") {
  Parts parts{5, 5, 40, 40.02};
  const Holes holes{5.001, 5.019};
  REQUIRE(std::abs(parts.sh - parts.sp) > holes.R1 - parts.r1 + holes.R2 - parts.r2);  // the doubles miss
  REQUIRE_NOTHROW(validate(parts, holes));
  const FitInterval f = fit(parts, holes, 1.0, 0.0);
  REQUIRE_FALSE(f.empty);
  CHECK(f.hi - f.lo == 0);
  CHECK(f.lo == Approx(-0.009).margin(1e-14));
  InsertionProblem p;
  p.parts = parts;
  p.friction = {0.2};
  p.holes = holes;
  p.compliance = {20, 1e5, 0};
  p.error = {f.lo, -0.002};
  p.depth_max = 5;
  p.steps = 20;
  const InsertionResult r = insert(p);
  CHECK(r.outcome == InsertionOutcome::Inserted);
  // Equal pegs, inner walls, θ0 < 0, no lateral spring force: N_a = N_b =
  // Kθ·|θ0| / l (the zero-width test above), F_z = 2μ·N.
  for (const InsertionStep& s : r.steps) {
    if (s.active.size() != 2) continue;
    CHECK(s.wrench[1] == Approx(2 * 0.2 * 1e5 * 0.002 / s.pose.l).epsilon(1e-9));
  }
  parts.sh += 1e-12;
  CHECK_THROWS_WITH(validate(parts, holes), Catch::Contains("do not fit even untilted"));

  InsertionProblem q;
  q.parts = {5, 4, 30, 30.02};
  q.friction = {0.2};
  q.holes = {5.012, 4.008};
  q.compliance = {20, 1e5, 0};
  q.depth_max = 10;
  q.steps = 10;
  q.error = {0.002, 0.002};
  CHECK_NOTHROW(validate(q));
  q.error = {0.001, 0.002};
  CHECK_THROWS_WITH(validate(q), Catch::Contains("does not enter: the tips land at x = 0.001, outside the fit "
                                                 "[0.002, 0.002] widened by the chamfer 0 (error.eps0)"));
}

TEST_CASE("dual pegs, rigid tilt: two-point contact begins where the largest tilt equals θ0",
          "[insertion][states]") {
  InsertionProblem p = dual_problem();
  const double theta0 = 0.003;
  p.chamfer = {0.0};
  p.compliance = {10, 1e9, 0.0};
  p.error = {0.0, theta0};
  p.depth_max = 14;
  p.steps = 1400;
  const InsertionResult r = insert(p);
  check_every_step(p, r);
  // The states helper's largest tilt decreases with depth: bisect for the
  // depth where it equals θ0.
  const Parts& g = p.parts;
  double lo = 1, hi = 14;
  REQUIRE(largest_tilt(g, p.holes, lo, Tilt::Plus).theta > theta0);
  REQUIRE(largest_tilt(g, p.holes, hi, Tilt::Plus).theta < theta0);
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (largest_tilt(g, p.holes, mid, Tilt::Plus).theta > theta0 ? lo : hi) = mid;
  }
  const LargestTilt lt = largest_tilt(g, p.holes, hi, Tilt::Plus);
  const InsertionStep* first = nullptr;
  for (const auto& s : r.steps)
    if (s.active.size() >= 2) {
      first = &s;
      break;
    }
  REQUIRE(first);
  const double step = (p.depth_max - r.steps.front().support_depth) / p.steps;
  INFO("largest tilt = theta0 at l = " << hi << ", first two-site step at " << first->pose.l);
  CHECK(first->pose.l >= hi - 1e-6);
  CHECK(first->pose.l <= hi + step + 1e-6);
  CHECK(first->active == lt.active);
}

TEST_CASE("a centre far above the tips with a tilt error: wedged shallow, jammed deeper",
          "[insertion]") {
  // Wedging (wedging.hpp) of two-point inner contact: the contacts are about
  // Sp − d = 20 apart, so they can wedge while the mouth contact is less than
  // μ·20 = 4 above the tip contact (docs/design.md: l < μ(Sp − d)).
  InsertionProblem p = dual_problem();
  p.depth_max = 15;
  p.steps = 300;
  p.compliance = {10, 1e5, 1000};
  p.error = {-10, 0.01};  // the tips land centred: ε0 + Lc·sin θ0 ≈ 0
  const InsertionResult w = insert(p);
  check_every_step(p, w);
  CHECK(w.outcome == InsertionOutcome::Wedged);
  CHECK(w.depth < 4.0);
  CHECK_FALSE(w.steps.back().sliding);
  CHECK(w.steps.back().state.mode == Mode::TwoPointInner);

  // With a smaller tilt error the two-point contact forms deeper than 4,
  // where it cannot wedge: the push through a centre 4000 above the tips
  // puts the wrench outside the two-point region — a jam.
  p.compliance = {10, 1e4, 4000};
  p.error = {-20, 0.005};
  const InsertionResult j = insert(p);
  check_every_step(p, j);
  CHECK(j.outcome == InsertionOutcome::Jammed);
  CHECK(j.depth > 4.0);
  REQUIRE(j.steps.back().margin);
  CHECK(*j.steps.back().margin < 0);
}

TEST_CASE("a jam's last step is no equilibrium: pose, touching sites, the springs' Fx and M, no Fz, "
          "no forces, no residual, a reason; the peak is the largest force on the way", "[insertion][jam]") {
  InsertionProblem p = dual_problem();
  p.depth_max = 15;
  p.steps = 300;
  p.compliance = {10, 1e4, 4000};
  p.error = {-20, 0.005};
  const InsertionResult j = insert(p);
  REQUIRE(j.outcome == InsertionOutcome::Jammed);
  const InsertionStep& end = j.steps.back();
  REQUIRE_FALSE(end.sliding);
  CHECK(std::isnan(end.wrench[1]));
  CHECK_FALSE(end.balance_residual);
  // Its diagram point: the limit as the push grows, (0, Lc·sin θ / r).
  REQUIRE(end.diagram_point);
  CHECK(end.diagram_point->x() == 0);
  CHECK(end.diagram_point->y() == Approx(p.compliance.lc * std::sin(end.pose.theta) / p.parts.r()).epsilon(1e-12));
  REQUIRE_FALSE(end.forces.empty());
  for (const SiteForce& f : end.forces) CHECK(f.normal == 0);
  CHECK(end.reason.find("unbounded") != std::string::npos);
  CHECK(end.reason == j.reason);
  // Fx and M of the springs at the stuck pose, by hand: S − O = (−Lc sin θ,
  // −Lc cos θ), Fx = −Kx·(S_x − ε0), M = −Kθ·(θ − θ0) + (S − O)_z·Fx.
  const double th = end.pose.theta, lc = p.compliance.lc;
  const double fx = -p.compliance.kx * (end.pose.x0 - lc * std::sin(th) - p.error.eps0);
  CHECK(end.wrench[0] == Approx(fx).epsilon(1e-9));
  // M is small here (θ − θ0 ~ 1e-10): compared within the round-off of the
  // deflections formed from the pose (as check_every_step does; the solver
  // keeps the deflections themselves).
  const double spring = -p.compliance.ktheta * (th - p.error.theta0), arm = -lc * std::cos(th) * fx;
  const double fx_round = 1e-13 * p.compliance.kx * (std::abs(end.pose.x0) + lc + std::abs(p.error.eps0));
  CHECK(std::abs(end.wrench[2] - (spring + arm)) <=
        lc * fx_round + 1e-13 * p.compliance.ktheta * std::abs(th) + 1e-12 * (std::abs(spring) + std::abs(arm)));
  // The peak: the largest Fz of the sliding steps, recounted here.
  double peak = 0;
  for (const InsertionStep& s : j.steps)
    if (s.sliding) peak = std::max(peak, s.wrench[1]);
  CHECK(j.peak_fz == peak);
  CHECK(peak > 0);

  // The command line: "fz": null, no forces, no residual, said in text and JSON.
  const std::string args = "insert --D 10.05 --chamfer 0.5 --compliance 10,1e4,4000 --error -20,0.005 "
                           "--depth-max 15 --steps 300";
  const auto js = cli_test::run(args + " --json -");
  REQUIRE(js.status == 0);
  const auto doc = nlohmann::json::parse(js.out);
  const auto& last = doc["steps"].back();
  CHECK(last["wrench"]["fz"].is_null());
  CHECK(last["wrench"]["fx"].is_number());
  CHECK(last["balance_residual"].is_null());
  for (const auto& f : last["forces"]) CHECK(f["normal"].is_null());
  CHECK(last["reason"].get<std::string>().find("unbounded") != std::string::npos);
  CHECK(doc["summary"]["fz_unbounded_at_end"] == true);
  CHECK(doc["steps"][0]["balance_residual"].is_number());
  const auto text = cli_test::run(args);
  CHECK(text.out.find("unbounded") != std::string::npos);
}

TEST_CASE("absurd stiffness is refused naming the field, by the scales rule of the geometry",
          "[insertion][jam]") {
  // Kθ/(Kx·r²) outside 1e-12 .. 1e12 (geometry.cpp's bounds): 1e4/(1e20·5.0²) = 4e-18.
  InsertionProblem p = dual_problem();
  p.compliance = {1e20, 1e4, 50};
  CHECK_THROWS_WITH(validate(p), Catch::Contains("KTHETA/(KX*r^2)"));
  p.compliance = {1e-3, 1e20, 50};
  CHECK_THROWS_WITH(validate(p), Catch::Contains("KTHETA/(KX*r^2)"));
  p.compliance = {10, 1e4, 1e14};
  CHECK_THROWS_WITH(validate(p), Catch::Contains("LC/r"));
  const auto r = cli_test::run(
      "insert --compliance 1e20,1e4,50 --error 0.3,0.002 --chamfer 0.5 --D 10.05 --depth-max 12 --json -");
  CHECK(r.status == 2);
  CHECK(r.out.empty());
  CHECK(r.err.find("KTHETA/(KX*r^2)") != std::string::npos);
}

// The depth's scale (scales.hpp's rule, as the compliance's): depth_max/r
// within 1e-12 .. 1e12. 1e-300 (accepted by the command line before) and a
// subnormal 1e-320 (through Python) are refused naming depth_max; 5e-11 with
// r = 5 is 1e-11, inside.
TEST_CASE("a depth out of scale with the pegs is refused naming depth_max", "[insertion]") {
  InsertionProblem p = dual_problem();
  for (const double bad : {1e-300, 1e-320, 5e-12 * 0.9, 1e13 * 5}) {
    p.depth_max = bad;
    INFO(bad);
    CHECK_THROWS_WITH(validate(p), Catch::Contains("depth_max = ") && Catch::Contains("is out of scale with the pegs"));
  }
  p.depth_max = 12;
  CHECK_NOTHROW(validate(p));
}

TEST_CASE("insertion input is validated, naming the field", "[insertion]") {
  InsertionProblem p = dual_problem();
  p.compliance.kx = 0;
  CHECK_THROWS_WITH(validate(p), Catch::Contains("KX"));
  p = dual_problem();
  p.compliance.ktheta = -1;
  CHECK_THROWS_WITH(validate(p), Catch::Contains("KTHETA"));
  p = dual_problem();
  p.steps = 0;
  CHECK_THROWS_WITH(validate(p), Catch::Contains("steps"));
  p = dual_problem();
  p.error.eps0 = std::nan("");
  CHECK_THROWS_WITH(validate(p), Catch::Contains("EPS0"));
  p = dual_problem();
  p.error = {1.2, 0.0};
  CHECK_THROWS_WITH(validate(p), Catch::Contains("does not enter: lateral error 1.2 > chamfer 0.5"));
}

TEST_CASE("dualpeg insert: JSON contract on a clean stdout, bad input exit 2", "[insertion][cli]") {
  const std::string base =
      "insert --D 10.05 --chamfer 0.5 --compliance 10,1e4,50 --error 0.3,0.002 --depth-max 10 "
      "--steps 50";
  const auto ok = cli_test::run(base + " --json -");
  REQUIRE(ok.status == 0);
  const auto j = nlohmann::json::parse(ok.out);  // the whole stdout: no Ipopt banner
  // The grid's 51 steps, and both sides of each located event.
  std::size_t grid = 0;
  for (const auto& s : j["steps"]) grid += s["event"].is_null() ? 1 : 0;
  REQUIRE(grid == 51);
  REQUIRE((j["steps"].size() - grid) % 2 == 0);
  for (const char* key : {"depth", "offset", "theta", "state", "forces", "wrench", "diagram_point", "margin"})
    CHECK(j["steps"][10].contains(key));
  CHECK(j["steps"][10]["state"].contains("active"));
  CHECK(j["steps"][10]["state"].contains("mode"));
  CHECK(j["steps"][10]["wrench"].contains("fz"));
  for (const char* key : {"outcome", "depth", "peak_fz", "phases"}) CHECK(j["summary"].contains(key));
  CHECK(j["summary"]["outcome"] == "inserted");
  CHECK(j["summary"]["phases"][0].contains("from"));

  // One flag replaced at a time.
  struct Bad {
    std::string flag, value, says;
  };
  for (const Bad& b : {Bad{"--compliance", "0,1e4,50", "KX"}, Bad{"--compliance", "10,-5,50", "KTHETA"},
                       Bad{"--compliance", "10,1e4", "KX,KTHETA,LC"}, Bad{"--steps", "0", "steps"},
                       Bad{"--steps", "2.5", "steps"}, Bad{"--error", "nan,0", "EPS0"},
                       Bad{"--error", "1.2,0", "does not enter: lateral error 1.2 > chamfer 0.5 + clearance"},
                       Bad{"--chamfer", "0.5,95", "ANGLE"}, Bad{"--depth-max", "-1", "depth-max"}}) {
    std::map<std::string, std::string> flags = {{"--D", "10.05"},          {"--chamfer", "0.5"},
                                                {"--compliance", "10,1e4,50"}, {"--error", "0.3,0.002"},
                                                {"--depth-max", "10"},     {"--steps", "50"}};
    flags[b.flag] = b.value;
    std::string args = "insert --json -";
    for (const auto& [f, v] : flags) args += " " + f + " " + v;
    INFO(args);
    const auto r = cli_test::run(args);
    CHECK(r.status == 2);
    CHECK(r.out.empty());
    CHECK(r.err.find(b.says) != std::string::npos);
  }
  const auto no_holes = cli_test::run("insert --compliance 10,1e4,50 --depth-max 10");
  CHECK(no_holes.status == 2);
  CHECK(no_holes.err.find("holes") != std::string::npos);
}

TEST_CASE("dualpeg insert: an Ipopt iteration limit hit is exit 3 naming the depth where it failed",
          "[insertion][cli]") {
  const std::string base =
      "insert --D 10.05 --chamfer 0.5 --compliance 10,1e3,0 --error 0.3,0.002 --depth-max 10 --steps 50 "
      "--solver ipopt";
  // The run without a limit, and the records around the first that says
  // Ipopt ran (the RCC example: the worked example's events are all found by
  // the active-set event search and continuation, without Ipopt).
  const auto ok = cli_test::run(base + " --json -");
  REQUIRE(ok.status == 0);
  const auto j = nlohmann::json::parse(ok.out);
  double before = -1;  // the support depth of the record before it
  for (std::size_t k = 1; k < j["steps"].size() && before < 0; ++k)
    if (j["steps"][k]["ipopt"].get<bool>()) before = j["steps"][k - 1]["support_depth"].get<double>();
  REQUIRE(before >= 0);
  // Two iterations cannot meet Ipopt's tolerance at one of the solves: a
  // solver failure, nothing on stdout, the depth in the message.
  const auto failed = cli_test::run(base + " --ipopt-max-iterations 2 --json -");
  CHECK(failed.status == 3);
  CHECK(failed.out.empty());
  const std::string says = "did not converge at depth ";
  const auto at = failed.err.find(says);
  REQUIRE(at != std::string::npos);
  const double depth = std::stod(failed.err.substr(at + says.size()));
  // The message gives the pegs' depth moved down with the support from the
  // previous pose: with Lc = 0, l = z_S, the support depth of that solve.
  // The run is the same up to its first Ipopt solve. A record's "ipopt"
  // covers the solves since the record before it, up to the step that found
  // the record's event: after that record's depth and not more than one grid
  // step (10/50) past it (the event search's bracket lies within one step).
  // Ipopt's first solve (from a start moved down: not met in two
  // iterations) fails there.
  CHECK(depth > before);
  CHECK(depth <= before + 10.0 / 50 + 1e-9);
}

TEST_CASE("force ratios of a three-/four-point step from its normal forces, by hand", "[insertion]") {
  // The paper's ties (§2.5, eq. 16–18: three-point inner, f3 = k·f1 with f1
  // the left outer mouth and f3 the right inner mouth; §2.6, eq. 20–22:
  // four-point, also f4 = q·f2 with f2 the left inner tip and f4 the right
  // outer tip). Tilt "−" mirrors the sites (left ↔ right).
  const auto site = [](Peg p, Side s, Level l) { return Site{p, s, l}; };
  const auto force = [](Site s, double n) {
    SiteForce f;
    f.site = s;
    f.normal = n;
    return f;
  };
  InsertionStep s;
  s.pose = {0.0, 5.0, 0.003};  // tilt "+"
  s.state.mode = Mode::ThreePointInner;
  s.forces = {force(site(Peg::Left, Side::Outer, Level::Mouth), 2.0),
              force(site(Peg::Left, Side::Inner, Level::Tip), 5.0),
              force(site(Peg::Right, Side::Inner, Level::Mouth), 3.0)};
  ForceRatios kq = force_ratios(s);
  CHECK(kq.k == Approx(3.0 / 2.0).epsilon(1e-15));
  CHECK(kq.q == 1.0);

  s.state.mode = Mode::FourPoint;
  s.forces.push_back(force(site(Peg::Right, Side::Outer, Level::Tip), 0.5));
  kq = force_ratios(s);
  CHECK(kq.k == Approx(1.5).epsilon(1e-15));
  CHECK(kq.q == Approx(0.5 / 5.0).epsilon(1e-15));

  // Tilt "−": f1 is the right outer mouth, f3 the left inner mouth (the
  // state's tilt: a step's state is named with it, insertion.hpp).
  s.pose.theta = -0.003;
  s.state.tilt = Tilt::Minus;
  s.state.mode = Mode::ThreePointInner;
  s.forces = {force(site(Peg::Right, Side::Outer, Level::Mouth), 4.0),
              force(site(Peg::Right, Side::Inner, Level::Tip), 1.0),
              force(site(Peg::Left, Side::Inner, Level::Mouth), 1.0)};
  CHECK(force_ratios(s).k == Approx(0.25).epsilon(1e-15));
  // Only the tied contact loaded: k = ∞; a two-point mode has no ratio.
  s.forces[0].normal = 0;
  CHECK(std::isinf(force_ratios(s).k));
  s.state.mode = Mode::TwoPointInner;
  CHECK(force_ratios(s).k == 1.0);
}

TEST_CASE("dualpeg insert --solver: both step solvers give the worked example's summary; an unknown "
          "solver or an Ipopt flag with the active-set solver is exit 2 naming the flag", "[insertion][cli]") {
  const std::string base =
      "insert --D 10.05 --chamfer 0.5 --compliance 10,1e4,50 --error 0.3,0.002 --depth-max 12 --steps 240";
  // The printed summary of docs/insertion.md (its six significant digits).
  const auto ipopt = cli_test::run(base + " --solver ipopt");
  const auto active_set = cli_test::run(base + " --solver active-set");
  REQUIRE(ipopt.status == 0);
  REQUIRE(active_set.status == 0);
  CHECK(active_set.out == ipopt.out);
  // The peak located at the chamfer's lower edge (2.57172 sampled at 240 steps before).
  CHECK(active_set.out.rfind("inserted at depth 11.9999; peak insertion force 2.72652\n", 0) == 0);
  // The active-set run calls no Ipopt: its JSON says stage 1 ran, Ipopt never
  // (the RCC example: it needs stage 1 where the tips leave the faces).
  const auto j = nlohmann::json::parse(
      cli_test::run("insert --D 10.05 --chamfer 0.5 --compliance 10,1e3,0 --error 0.3,0.002 --depth-max 12 "
                    "--steps 240 --solver active-set --json -").out);
  CHECK(j["summary"]["ipopt_solves"] == 0);
  CHECK(j["summary"]["stage1_solves"].get<int>() > 0);
  for (const auto& [args, names] : {std::pair{" --solver newton", "--solver"},
                                    std::pair{" --solver active-set --ipopt-max-iterations 5", "--ipopt-max-iterations"},
                                    std::pair{" --solver active-set --ipopt-every-step", "--ipopt-every-step"}}) {
    INFO(args);
    const auto bad = cli_test::run(base + args + " --json -");
    CHECK(bad.status == 2);
    CHECK(bad.out.empty());
    CHECK(bad.err.find(names) != std::string::npos);
  }
}

TEST_CASE("events located: the README example's peak and phase boundaries do not depend on --steps, the "
          "first contact's depth by hand", "[insertion][events]") {
  InsertionProblem p = dual_problem();  // --compliance 10,1e4,50 --error 0.3,0.002 --chamfer 0.5 --D 10.05
  p.depth_max = 12;
  std::vector<InsertionResult> runs;
  for (int steps : {1, 5, 60, 240, 1000}) {
    p.steps = steps;
    runs.push_back(insert(p));
  }
  const InsertionResult& ref = runs.back();
  REQUIRE(ref.outcome == InsertionOutcome::Inserted);
  for (const InsertionResult& r : runs) {
    CHECK(std::abs(r.peak_fz / ref.peak_fz - 1) <= 1e-6);
    REQUIRE(r.phases.size() == ref.phases.size());
    for (std::size_t i = 0; i < r.phases.size(); ++i) {
      CHECK(r.phases[i].state == ref.phases[i].state);
      CHECK(std::abs(r.phases[i].from - ref.phases[i].from) <= 1e-6 * ref.phases[i].from + 1e-12);
      CHECK(std::abs(r.phases[i].to - ref.phases[i].to) <= 1e-6 * ref.phases[i].to + 1e-12);
    }
  }
  // The first contact, by hand: the pegs hang free at the rest pose, O at
  // x0 = ε0 + Lc·sin θ0, θ = θ0, l = the support's nominal depth. The left
  // peg's inner tip corner, at px = −Sp/2 + r1 in P, is at
  // (x0 + cos θ0·px, l − sin θ0·px) in H; the left hole's inner chamfer face
  // runs from (xw + W, 0) to (xw, h_c), xw = −Sh/2 + R1, so the corner meets
  // it where x_c = xw + W − (W/h_c)·z_c.
  const double th = p.error.theta0, px = -p.parts.sp / 2 + p.parts.r1, xw = -p.parts.sh / 2 + p.holes.R1;
  const double W = p.chamfer.width, hc = p.chamfer.height();
  const double xc = p.error.eps0 + p.compliance.lc * std::sin(th) + std::cos(th) * px;
  const double l_contact = (xw + W - xc) * hc / W + std::sin(th) * px;
  for (const InsertionResult& r : runs) {
    const auto first = std::find_if(r.steps.begin(), r.steps.end(),
                                    [](const InsertionStep& s) { return !s.event.empty(); });
    REQUIRE(first != r.steps.end());
    CHECK(first->event == "before: contact closes: left.inner.tip");
    CHECK(std::abs(first->pose.l - l_contact) <= 1e-9);
    CHECK(std::abs(std::next(first)->pose.l - l_contact) <= 1e-9);
    CHECK(std::next(first)->event == "contact closes: left.inner.tip");
  }
  // The centre at the tips (README: LC = 0, Kθ = 1e3) slides in at any grid:
  // the points where a contact closes or opens are not jams.
  InsertionProblem rcc = dual_problem();
  rcc.compliance = {10, 1e3, 0};
  rcc.depth_max = 12;
  std::vector<double> peaks;
  for (int steps : {1, 5, 240}) {
    rcc.steps = steps;
    const InsertionResult r = insert(rcc);
    CHECK(r.outcome == InsertionOutcome::Inserted);
    peaks.push_back(r.peak_fz);
  }
  for (double pk : peaks) CHECK(std::abs(pk / peaks.back() - 1) <= 1e-6);

  // The other step solver (a different algorithm) locates the same peak.
  p.steps = 5;
  InsertionOptions ipopt;
  ipopt.solver = StepSolver::Ipopt;
  InsertionOptions active_set;
  active_set.solver = StepSolver::ActiveSet;
  CHECK(std::abs(insert(p, ipopt).peak_fz / insert(p, active_set).peak_fz - 1) <= 1e-6);
}
