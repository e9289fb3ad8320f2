// The insertion of a row of pegs (insertion.hpp: RowInsertionProblem, issue
// 23): the pair given as a row runs as the dual-peg model does (the same
// physics through row_chamfer.hpp's kinematics instead of chamfer.hpp's),
// Whitney's single peg balances as its free body solved by hand, and three
// pins balance at every step with no site penetrating.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "dualpeg/errors.hpp"
#include "dualpeg/insertion.hpp"
#include "dualpeg/row.hpp"
#include "../common/random_insertion.hpp"

using namespace dualpeg;
using dualpeg_test::Draw;
using dualpeg_test::random_problem;

namespace {

RowInsertionProblem as_row(const InsertionProblem& p) {
  return {row_of(p.parts, p.holes, p.chamfer), p.friction, p.compliance, p.error, p.depth_max, p.steps};
}

}  // namespace

TEST_CASE("the pair as a row inserts as the dual-peg model: same steps, states and forces to round-off",
          "[insertion][rows]") {
  Draw d(2301);
  int runs = 0, jams = 0, steps = 0;
  double worst_pose = 0, worst_force = 0;
  for (int k = 0; k < 60; ++k) {
    const InsertionProblem p = random_problem(d, 40);
    try {
      validate(p);
    } catch (const InputError&) {
      continue;  // drawn outside the valid inputs
    }
    InsertionResult a;
    try {
      a = insert(p);
    } catch (const SolverError&) {
      continue;  // a failure of the pair's run is the cross-check's (test_step_solver.cpp)
    }
    const RowInsertionResult b = insert(as_row(p));
    ++runs;
    jams += a.outcome != InsertionOutcome::Inserted;
    INFO("run " << k << ": " << a.steps.size() << " and " << b.steps.size() << " steps");
    CHECK(a.outcome == b.outcome);
    REQUIRE(a.steps.size() == b.steps.size());
    const double length = p.parts.sh + p.holes.R1 + p.holes.R2 + p.compliance.lc;
    CHECK(std::abs(a.peak_fz - b.peak_fz) <= 1e-7 * std::max(1.0, a.peak_fz));
    for (std::size_t i = 0; i < a.steps.size(); ++i) {
      const InsertionStep& s = a.steps[i];
      const RowInsertionStep& t = b.steps[i];
      INFO("step " << i << " at depth " << s.pose.l << ": " << s.label << " / " << t.label);
      CHECK(pair_sites(t.active) == s.active);
      CHECK(t.sliding == s.sliding);
      CHECK(t.state.mode == s.state.mode);
      CHECK(t.on_chamfer == s.on_chamfer);
      CHECK(t.event.empty() == s.event.empty());
      const double dp = std::max({std::abs(s.pose.x0 - t.pose.x0), std::abs(s.pose.l - t.pose.l),
                                  length * std::abs(s.pose.theta - t.pose.theta)}) / length;
      worst_pose = std::max(worst_pose, dp);
      CHECK(dp <= 1e-8);
      const double scale = std::max(1.0, s.wrench.head<1>().cwiseAbs().maxCoeff() + (s.sliding ? std::abs(s.wrench[1]) : 0));
      for (int c : {0, 2}) worst_force = std::max(worst_force, std::abs(s.wrench[c] - t.wrench[c]) / (c == 2 ? scale * length : scale));
      if (s.sliding) worst_force = std::max(worst_force, std::abs(s.wrench[1] - t.wrench[1]) / scale);
      REQUIRE(s.forces.size() == t.forces.size());
      for (const SiteForce& f : s.forces)  // each list in its own site order
        for (const RowSiteForce& g : t.forces)
          if (pair_site(g.site) == f.site) worst_force = std::max(worst_force, std::abs(f.normal - g.normal) / scale);
      ++steps;
    }
  }
  INFO(runs << " runs, " << jams << " jammed or wedged, " << steps << " steps; worst pose " << worst_pose
            << ", worst force " << worst_force);
  CHECK(runs >= 40);
  CHECK(jams >= 3);
  CHECK(worst_force <= 1e-6);
}

// Whitney's single peg (N = 1) with the support on its axis: in the two-point
// state the pose is the geometry's alone, and the forces follow from the
// three balance equations, solved here by hand.
//   Pose: the right tip corner (r, 0) of P on the right wall x = R and the
//   left mouth edge B = (−R, 0) on the left flank x_P = −r. With P → H
//   p_H = (x0 + c·p_x + s·p_z, l − s·p_x + c·p_z), c = cos θ, s = sin θ:
//     x0 = R − r·c,  l = (2R·c − r·(1 + c²)) / s   (solved for θ by bisection).
//   Forces on the peg: at the corner N1 along (−1, 0) with friction μ·N1
//   along (0, −1) (up, opposing insertion); at B N2 along R·(1, 0) = (c, −s)
//   with μ·N2 along (−s, −c); the springs' Fx = −Kx·(S_x − ε0) and
//   M = −Kθ·(θ − θ0) with S = O (Lc = 0), and the push Fz at S. The forces'
//   sum and their moment about O vanish: three linear equations in N1, N2, Fz.
TEST_CASE("Whitney's single peg through a row: the two-point steps balance as the free body solved by hand",
          "[insertion][rows]") {
  const double r = 5, R = 5.025, mu = 0.2, kx = 10, kt = 1e5, eps0 = 0.02, theta0 = 0.01;
  RowInsertionProblem p;
  p.row.pegs = {{0.0, r}};
  p.row.holes = {{0.0, R, {}}};
  p.friction = {mu};
  p.compliance = {kx, kt, 0};
  p.error = {eps0, theta0};
  p.depth_max = 8;
  p.steps = 60;
  const RowInsertionResult res = insert(p);
  CHECK(res.outcome == InsertionOutcome::Inserted);
  RowSiteSet two_point;
  two_point.insert({0, Flank::Right, Level::Tip});
  two_point.insert({0, Flank::Left, Level::Mouth});
  int checked = 0;
  for (const RowInsertionStep& st : res.steps) {
    if (!(st.sliding && st.active == two_point)) continue;
    const double l = st.pose.l;
    // θ from the geometry: l(θ) falls as θ grows on (0, 0.2).
    double lo = 1e-6, hi = 0.2;
    const auto depth_at = [&](double th) {
      return (2 * R * std::cos(th) - r * (1 + std::cos(th) * std::cos(th))) / std::sin(th);
    };
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (depth_at(mid) > l ? lo : hi) = mid;
    }
    const double th = 0.5 * (lo + hi), c = std::cos(th), s = std::sin(th);
    const double x0 = R - r * c;
    CHECK(std::abs(st.pose.theta - th) <= 1e-9 * th);
    CHECK(std::abs(st.pose.x0 - x0) <= 1e-9);
    const Eigen::Vector2d O(x0, l), corner(x0 + r * c, l - r * s), edge(-R, 0);
    const Eigen::Vector2d n1(-1, 0), t1(0, -1), n2(c, -s), t2(-s, -c);
    const Eigen::Vector2d f1 = n1 + mu * t1, f2 = n2 + mu * t2;  // per unit normal force
    const auto moment = [&](const Eigen::Vector2d& at, const Eigen::Vector2d& f) {
      const Eigen::Vector2d dd = at - O;
      return dd.y() * f.x() - dd.x() * f.y();
    };
    const double fx = -kx * (x0 - eps0), m = -kt * (th - theta0);
    Eigen::Matrix3d a;
    a << f1.x(), f2.x(), 0, f1.y(), f2.y(), 1, moment(corner, f1), moment(edge, f2), 0;
    const Eigen::Vector3d u = a.lu().solve(Eigen::Vector3d(-fx, 0, -m));  // N1, N2, Fz
    INFO("depth " << l << ": N1 " << u[0] << ", N2 " << u[1] << ", Fz " << u[2] << " against " << st.wrench[1]);
    CHECK(std::abs(st.wrench[0] - fx) <= 1e-9 * std::abs(fx));
    CHECK(std::abs(st.wrench[1] - u[2]) <= 1e-7 * std::abs(u[2]));
    REQUIRE(st.forces.size() == 2);
    for (const RowSiteForce& f : st.forces) {  // relative to the larger (one may be just closing)
      const double want = f.site.level == Level::Tip ? u[0] : u[1];
      CHECK(std::abs(f.normal - want) <= 1e-7 * std::max(std::abs(u[0]), std::abs(u[1])));
    }
    ++checked;
  }
  CHECK(checked >= 20);
}

TEST_CASE("three pins, one hole chamfered: every step balances and no site penetrates", "[insertion][rows]") {
  RowInsertionProblem p;
  p.row.pegs = {{-12, 3.0}, {0, 2.5}, {9, 2.0}};
  p.row.holes = {{-12, 3.02, {}}, {0.01, 2.53, {0.2}}, {9, 2.03, {}}};
  p.friction = {0.2};
  p.compliance = {10, 1e5, 20};
  p.error = {-0.09, 0.005};
  p.depth_max = 8;
  p.steps = 50;
  const RowInsertionResult res = insert(p);
  int touching = 0;
  for (const RowInsertionStep& st : res.steps) {
    if (!st.sliding) continue;
    REQUIRE(st.balance_residual);
    CHECK(*st.balance_residual <= 1e-10);
    // The sharp holes' sites by row.hpp's kinematics (not row_chamfer.hpp's):
    // no penetration beyond round-off, the active ones closed.
    const auto g = gaps(p.row, st.pose);
    for (int i = 0; i < 12; ++i) {
      const RowSite site = row_site_at(i);
      if (site.peg == 1) continue;
      CHECK(g[static_cast<std::size_t>(i)] >= -1e-11);
      if (st.active.contains(site)) CHECK(std::abs(g[static_cast<std::size_t>(i)]) <= 1e-11);
    }
    touching += !st.active.empty();
  }
  CHECK(touching >= 5);
}

TEST_CASE("a row insertion refuses more than eight pegs and a landing outside the chamfers, naming the field",
          "[insertion][rows]") {
  RowInsertionProblem p;
  for (int i = 0; i < 9; ++i) {
    p.row.pegs.push_back({12.0 * i, 2.0});
    p.row.holes.push_back({12.0 * i, 2.02, {}});
  }
  p.friction = {0.2};
  p.compliance = {10, 1e4, 0};
  p.depth_max = 5;
  p.steps = 10;
  CHECK_THROWS_WITH(validate(p), Catch::Contains("peg") && Catch::Contains("at most 8 pegs"));
  p.row.pegs.resize(2);
  p.row.holes.resize(2);
  p.error = {0.05, 0};  // clearance 0.02, no chamfer
  CHECK_THROWS_WITH(validate(p), Catch::Contains("does not enter") && Catch::Contains("error.eps0"));
  p.row.holes[0].chamfer.width = p.row.holes[1].chamfer.width = 0.1;
  CHECK_NOTHROW(validate(p));
}

// A single peg 5.4 mm off P's origin held by a very soft angular spring: the
// support's push turns it about its left corner, which rides its chamfer face
// up to the mouths' plane and on along the face's line above it, where the
// hole has no face. The run stops there as outside the model, not as a solver
// failure; before the guard it took the 1e7 shortest steps the continuation
// allows (the campaign's case 274).
TEST_CASE("a corner that would touch above the mouths' plane ends the run as outside the model",
          "[insertion][rows]") {
  RowInsertionProblem p;
  p.row.pegs = {{-5.40690746384092, 3.33003447885769}};
  p.row.holes = {{-5.41065681078335, 3.3546856461892225, {0.21300192210351374}}};
  p.friction = {0.11584336228630783};
  p.compliance = {120.42466284704413, 32.60503897049686, 0};
  p.error = {-0.1546287567594095, 0.0027538320852007014};
  p.depth_max = 6.929149189482665;
  p.steps = 5;
  CHECK_THROWS_AS(insert(p), ModelLimitError);
  CHECK_THROWS_WITH(insert(p), Catch::Contains("outside the model") && Catch::Contains("peg1.left.tip"));
  // The limit is located, not sampled: the same depth (to the message's 6
  // digits) for any number of steps (it was 2.706, 2.710, 2.654 and 2.668 for
  // 3, 5, 20 and 200 steps before).
  const auto limit_at = [&](int steps) {
    RowInsertionProblem q = p;
    q.steps = steps;
    try {
      insert(q);
    } catch (const ModelLimitError& e) {
      return std::string(e.what());
    }
    return std::string("no model limit");
  };
  const std::string at5 = limit_at(5);
  CHECK_THAT(at5, Catch::Contains("at depth 2.65356"));
  for (int steps : {3, 20, 200, 2000}) CHECK(limit_at(steps) == at5);
  // Up to depth 2 the corner stays below the plane: the run goes on (the face's real part).
  p.depth_max = 2;
  const RowInsertionResult r = insert(p);
  CHECK(r.outcome == InsertionOutcome::Inserted);
  for (const RowInsertionStep& st : r.steps)
    for (const RowSiteForce& f : st.forces)
      if (f.site.level == Level::Tip) CHECK(f.p_H.y() >= -1e-9);
}

// InsertionOptions::record_steps = false (what a tolerance study runs): the
// sliding steps are not recorded, and the answer is the recorded run's to the
// bit (the same solves; the record only reads the model), for the pair and
// for its row. Random problems of the cross-check's ranges, 100 steps each.
TEST_CASE("an insertion without step records ends as the recorded run: outcome, depth, peak force, reason",
          "[insertion][rows]") {
  Draw d(2412);
  InsertionOptions summary;
  summary.record_steps = false;
  int runs = 0, stuck = 0;
  for (int k = 0; k < 60; ++k) {
    const InsertionProblem p = random_problem(d, 100);
    try {
      validate(p);
    } catch (const InputError&) {
      continue;
    }
    InsertionResult full;
    try {
      full = insert(p);
    } catch (const SolverError&) {
      continue;
    }
    const InsertionResult brief = insert(p, summary);
    const RowInsertionResult row_full = insert(as_row(p)), row_brief = insert(as_row(p), summary);
    ++runs;
    stuck += full.outcome != InsertionOutcome::Inserted;
    INFO("run " << k << ": " << full.reason);
    CHECK(brief.outcome == full.outcome);
    CHECK(brief.depth == full.depth);
    CHECK(brief.peak_fz == full.peak_fz);
    CHECK(brief.reason == full.reason);
    CHECK(brief.steps.size() == 1);
    CHECK(brief.phases.empty());
    CHECK(brief.stats.newton_solves == full.stats.newton_solves);
    CHECK(row_brief.outcome == row_full.outcome);
    CHECK(row_brief.depth == row_full.depth);
    CHECK(row_brief.peak_fz == row_full.peak_fz);
    CHECK(row_brief.reason == row_full.reason);
  }
  CHECK(runs >= 40);
  CHECK(stuck >= 3);  // jams and wedges among them: the last step's verdict is compared too
}
