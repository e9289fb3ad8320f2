// Checks of the active-set step solver (insertion_step.hpp): its gap model
// against chamfer.hpp's gaps (a different code path) and central differences,
// a one-contact step solved by hand, and the cross-check against Ipopt on a
// fixed list of random insertions (issue 22).
#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "dualpeg/chamfer.hpp"
#include "dualpeg/errors.hpp"
#include "dualpeg/insertion.hpp"
#include "dualpeg/insertion_step.hpp"

using namespace dualpeg;

// Every allocation of this test program is counted (the step solver must make
// none): every form of the global new and delete is replaced, so that an
// allocation and its release always meet (AddressSanitizer checks the pairs).
// GCC cannot see that the replaced new is malloc (-Wmismatched-new-delete).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#include "../common/counting_new.hpp"
#pragma GCC diagnostic pop
#include "../common/random_insertion.hpp"
#include "../common/worked_insertion.hpp"
using dualpeg_test::allocations;
using dualpeg_test::Draw;
using dualpeg_test::random_parts_and_wrist;
using dualpeg_test::random_problem;

namespace {

// The ranges: μ 0.1–0.4, Kx 0.1–1e4, Kθ 10–1e6, Lc 0–4000, errors of
// both signs and both tilt signs, unequal pegs and clearances, chamfers 0–1.

// An input of the cross-check's report, as listed there (the chamfer angle in
// degrees), run at `steps` steps.
InsertionProblem listed_problem(int steps, double mu, double r1, double r2, double sp, double sh, double R1,
                                double R2, double w, double angle_deg, Compliance k, SupportError e, double depth) {
  InsertionProblem p;
  p.parts = {r1, r2, sp, sh};
  p.friction = {mu};
  p.holes = {R1, R2};
  p.chamfer = {w, angle_deg * std::numbers::pi / 180};
  p.compliance = k;
  p.error = e;
  p.depth_max = depth;
  p.steps = steps;
  return p;
}

// The run as `dualpeg insert` arguments.
std::string describe(const InsertionProblem& p) {
  std::ostringstream s;
  s.precision(17);
  s << "--mu " << p.friction.mu << " --r1 " << p.parts.r1 << " --r2 " << p.parts.r2 << " --sp " << p.parts.sp << " --sh " << p.parts.sh
    << " --R1 " << p.holes.R1 << " --R2 " << p.holes.R2 << " --chamfer " << p.chamfer.width << ","
    << p.chamfer.angle * 180 / std::numbers::pi << " --compliance " << p.compliance.kx << "," << p.compliance.ktheta
    << "," << p.compliance.lc << " --error " << p.error.eps0 << "," << p.error.theta0 << " --depth-max "
    << p.depth_max << " --steps " << p.steps;
  return s.str();
}

struct Run {
  bool failed = false;
  bool outside = false;  // failed by leaving the model (errors.hpp: ModelLimitError), not a solver
  std::string error;
  InsertionResult r;
};
Run run(const InsertionProblem& p, InsertionOptions o) {
  Run out;
  try {
    out.r = insert(p, o);
  } catch (const SolverError& e) {
    out.failed = true;
    out.outside = dynamic_cast<const ModelLimitError*>(&e) != nullptr;
    out.error = e.what();
  }
  return out;
}

// How two runs of the same input compare, step by step: the first step at
// which the active set, the sliding flag or the pose differs beyond 1e-9
// (lengths relative to the parts' extent L), or −1; and whether that is only
// the final stuck step of a jam or wedge with the same verdict (its pose is no
// equilibrium, issue 22 item 4: stage 1's pose projected on the touching
// contacts, so Ipopt's 1e-8 tolerance shows in it, and its touching set is
// the sites stage 1 names, where Ipopt leaves multipliers of 1e-6 on sites
// the exact minimum does not load).
struct Comparison {
  int first = -1;
  bool only_stuck_step = false;
};
Comparison compare(const InsertionProblem& p, const InsertionResult& a, const InsertionResult& b) {
  const double L = p.parts.sh + p.holes.R1 + p.holes.R2;
  const std::size_t n = std::min(a.steps.size(), b.steps.size());
  Comparison c;
  for (std::size_t i = 0; i < n && c.first < 0; ++i) {
    const Pose &x = a.steps[i].pose, &y = b.steps[i].pose;
    if (a.steps[i].active != b.steps[i].active || a.steps[i].sliding != b.steps[i].sliding ||
        !(std::abs(x.x0 - y.x0) <= 1e-9 * L) || !(std::abs(x.l - y.l) <= 1e-9 * L) ||
        !(std::abs(x.theta - y.theta) <= 1e-9))
      c.first = static_cast<int>(i);
  }
  if (c.first < 0 && a.steps.size() != b.steps.size()) c.first = static_cast<int>(n);
  c.only_stuck_step = c.first >= 0 && a.steps.size() == b.steps.size() &&
                      static_cast<std::size_t>(c.first) + 1 == a.steps.size() && a.outcome == b.outcome &&
                      !a.steps.back().sliding && !b.steps.back().sliding;
  return c;
}

struct Tally {
  int runs = 0;
  // [0]: the minimiser at every step; [1]: the default continuation.
  int ipopt_failed[2] = {0, 0}, active_set_failed[2] = {0, 0}, only_active_set_failed[2] = {0, 0};
  int stuck_step_differs[2] = {0, 0}, differ[2] = {0, 0};
  int unstable_steps[2] = {0, 0};  // the active-set runs' recorded steps that fail the second-order condition
  std::string report;
};

// Each run with the step minimiser at every step (so that every step is
// stage 1's) and in the default continuation, by both solvers.
Tally cross_check(int runs, int steps, std::uint64_t seed, bool every_step = true, bool continuation = true) {
  Draw d(seed);
  Tally t;
  while (t.runs < runs) {
    const InsertionProblem p = random_problem(d, steps);
    try {
      validate(p);
    } catch (const InputError&) {
      continue;  // drawn outside the valid inputs (e.g. a sharp mouth too shallow)
    }
    ++t.runs;
    for (const int mode : {0, 1}) {
      if ((mode == 0 && !every_step) || (mode == 1 && !continuation)) continue;
      const Run a = run(p, {mode == 0, 500, StepSolver::ActiveSet, false});
      const Run b = run(p, {mode == 0, 500, StepSolver::Ipopt});
      const std::string what = describe(p) + (mode == 0 ? " (every step)" : " (continuation)");
      t.ipopt_failed[mode] += b.failed;
      if (!a.failed) {
        t.unstable_steps[mode] += a.r.stats.unstable_steps;
        if (a.r.stats.unstable_steps > 0)
          t.report += std::to_string(a.r.stats.unstable_steps) + " unstable steps: " + what + "\n";
      }
      t.active_set_failed[mode] += a.failed;
      if (a.failed || b.failed) {
        t.only_active_set_failed[mode] += a.failed && !b.failed;
        t.report += std::string(a.failed ? "active-set failed: " + a.error + "; " : "") +
                    (b.failed ? "Ipopt failed: " + b.error + "; " : "") + what + "\n";
        continue;
      }
      const Comparison c = compare(p, a.r, b.r);
      if (c.first < 0) continue;
      ++(c.only_stuck_step ? t.stuck_step_differs : t.differ)[mode];
      const auto at = static_cast<std::size_t>(c.first);
      const auto kind = [&](const InsertionResult& r) {
        return at >= r.steps.size() ? std::string("ended")
               : r.steps[at].sliding ? "sliding on " + site_names(r.steps[at].active)
                                     : "stuck on " + site_names(r.steps[at].active);
      };
      t.report += "differ at step " + std::to_string(c.first) + " (active-set: " + kind(a.r) + ", " +
                  std::string(outcome_name(a.r.outcome)) + "; ipopt: " + kind(b.r) + ", " +
                  std::string(outcome_name(b.r.outcome)) + "): " + what + "\n";
    }
  }
  return t;
}

std::string summary(const Tally& t) {
  std::string s = std::to_string(t.runs) + " runs.";
  for (const int mode : {0, 1})
    s += std::string(mode == 0 ? " Every step:" : " Continuation:") + " Ipopt failed " +
         std::to_string(t.ipopt_failed[mode]) + ", active-set failed " + std::to_string(t.active_set_failed[mode]) +
         " (where Ipopt did not: " + std::to_string(t.only_active_set_failed[mode]) + "), unstable steps " +
         std::to_string(t.unstable_steps[mode]) + ", differ only at the stuck step " +
         std::to_string(t.stuck_step_differs[mode]) + ", differ otherwise " + std::to_string(t.differ[mode]) + ".";
  return s + "\n" + t.report;
}

}  // namespace

TEST_CASE("step contacts: gaps equal chamfer.hpp's on every branch and derivatives equal central differences",
          "[insertion][step]") {
  Draw d(7);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const InsertionProblem p = random_problem(d, 1);
    if (p.chamfer.width == 0) continue;
    const double lc = p.compliance.lc;
    StepProblem sp;
    sp.kx = p.compliance.kx;
    sp.ktheta = p.compliance.ktheta;
    sp.eps0 = p.error.eps0;
    sp.theta0 = p.error.theta0;
    sp.z_s = d.in(-0.5, 3) - lc * std::cos(p.error.theta0);
    // A pose of deflections (δx, δθ) and the same pose as (x0, l, θ).
    const auto pose_of = [&](const Eigen::Vector2d& dd) {
      const double th = p.error.theta0 + dd.y();
      return Pose{p.error.eps0 + dd.x() + lc * std::sin(th), sp.z_s + lc * std::cos(th), th};
    };
    const Eigen::Vector2d d0(d.in(-0.05, 0.05), d.in(-0.01, 0.01));
    const Pose at = pose_of(d0);
    for (Site s : kAllSites)
      for (ChamferKind kind : {ChamferKind::Wall, ChamferKind::ChamferFace, ChamferKind::MouthEdge}) {
        if ((kind == ChamferKind::MouthEdge) != (s.level == Level::Mouth)) continue;
        const StepContact c = step_contact(at, chamfered_site_state(p.parts, p.holes, p.chamfer, at, s, kind), kind, lc, 0);
        const auto model_gap = [&](const Eigen::Vector2d& dd) {
          return chamfered_site_state(p.parts, p.holes, p.chamfer, pose_of(dd), s, kind).gap;
        };
        // Another pose on the same branch: the line data are constant there.
        const Eigen::Vector2d d1 = d0 + Eigen::Vector2d(d.in(-0.02, 0.02), d.in(-0.005, 0.005));
        const GapDerivatives g = gap_derivatives(sp, c, d1);
        const double size = 1 + lc + p.parts.sh;
        INFO(describe(p) << " site " << site_name(s) << " kind " << chamfer_kind_name(kind));
        CHECK(std::abs(g.gap - model_gap(d1)) <= 1e-13 * size);
        for (int k = 0; k < 2; ++k) {
          const double h = k == 0 ? 1e-5 : 1e-6;
          Eigen::Vector2d e = Eigen::Vector2d::Zero();
          e[k] = h;
          const double fd = (model_gap(d1 + e) - model_gap(d1 - e)) / (2 * h);
          CHECK(std::abs(g.grad[k] - fd) <= 1e-6 * size);
          const Eigen::Vector2d fd2 = (gap_derivatives(sp, c, d1 + e).grad - gap_derivatives(sp, c, d1 - e).grad) / (2 * h);
          CHECK(std::abs(g.hess(0, k) - fd2[0]) <= 1e-5 * size);
          CHECK(std::abs(g.hess(1, k) - fd2[1]) <= 1e-5 * size);
        }
        ++checked;
      }
  }
  CHECK(checked > 1000);
}

TEST_CASE("step solver: one wall contact without friction, by hand", "[insertion][step]") {
  // A corner w = (a, 0) from S (Lc = 0) against a wall x = b on its right
  // (normal −x in H), no tilt error: θ = 0 is stationary (Kθ·δθ = N·a·sin θ),
  // the corner sits on the wall, δx = b − ε0 − a, and the lateral spring is
  // the normal force: N = Kx·(ε0 + a − b). The axial reaction is 0 (a
  // horizontal normal, no friction).
  StepProblem sp;
  sp.kx = 10;
  sp.ktheta = 1e4;
  sp.eps0 = 0.3;
  sp.z_s = 1;
  const double a = 5, b = 5.1;
  sp.contacts = 1;
  sp.contact[0].line = StepContact::Line::OnHoles;
  sp.contact[0].normal = {-1, 0};
  sp.contact[0].point = {a, 0};
  sp.contact[0].offset = -b;  // n·B = −b
  sp.length_scale = 40;
  sp.force_scale = 10;
  for (const bool warm : {false, true}) {
    StepStart s0;
    if (warm) s0.active = 1, s0.normal[0] = 1;
    const StepAnswer ans = solve_step_problem(sp, s0);
    REQUIRE(ans.ok);
    CHECK(ans.active == 1u);
    CHECK(ans.deflection.x() == Approx(b - sp.eps0 - a).margin(1e-15));
    CHECK(ans.deflection.y() == Approx(0).margin(1e-15));
    CHECK(ans.normal[0] == Approx(sp.kx * (sp.eps0 + a - b)).epsilon(1e-14));
    CHECK(ans.fz == Approx(0).margin(1e-15));
    CHECK(ans.stationarity <= 1e-11);
  }
  // The wall moved out of reach: no contact, the springs at rest.
  sp.contact[0].offset = -6;
  const StepAnswer free = solve_step_problem(sp, {});
  REQUIRE(free.ok);
  CHECK(free.active == 0u);
  CHECK(free.deflection.norm() == 0);
}

// The second-order condition (issue 22, "equilibrium selection"), by hand on
// the one-wall step above: the gap's gradient in (δx, δθ) at θ = 0 is (−1, 0),
// so the tangent direction is δθ alone, and the corner x = S_x + a·cos θ
// gives gap_θθ = a. The Lagrangian's curvature along it is Kθ − N·a with
// N = Kx·(ε0 + a − b): relative to the springs, 1 − N·a/Kθ. A stiff wrist
// holds the pegs upright against the wall; below Kθ = N·a the pushed peg
// rolls over its corner (the equilibrium is a saddle).
TEST_CASE("step solver: the reduced Hessian of a corner against a wall, by hand", "[insertion][step]") {
  StepProblem sp;
  sp.kx = 10;
  sp.eps0 = 0.3;
  sp.z_s = 1;
  const double a = 5, b = 5.1, n = sp.kx * (sp.eps0 + a - b);
  sp.contacts = 1;
  sp.contact[0].line = StepContact::Line::OnHoles;
  sp.contact[0].normal = {-1, 0};
  sp.contact[0].point = {a, 0};
  sp.contact[0].offset = -b;
  sp.length_scale = 40;
  sp.force_scale = 10;
  const Eigen::Vector2d d(b - sp.eps0 - a, 0);
  const std::array<double, kMaxStepSites> normal{n};
  for (const double ktheta : {1e4, 20.0, 5.0}) {
    sp.ktheta = ktheta;
    INFO("Ktheta " << ktheta);
    CHECK(reduced_hessian_min(sp, d, normal) == Approx(1 - n * a / ktheta).epsilon(1e-13));
  }
  // Unloaded, the contact constrains nothing: the springs' own Hessian (I).
  CHECK(reduced_hessian_min(sp, d, {}) == Approx(1).epsilon(1e-15));
  // A second loaded corner (−a, 0) against a wall on the left, normal +x: its
  // gradient (1, 0) is parallel to the first, δθ stays free, and both
  // corners add their curvature: 1 − 2·N·a/Kθ.
  sp.contacts = 2;
  sp.contact[1].line = StepContact::Line::OnHoles;
  sp.contact[1].normal = {1, 0};
  sp.contact[1].point = {-a, 0};
  sp.contact[1].offset = -b;
  CHECK(reduced_hessian_min(sp, d, {n, n}) == Approx(1 - 2 * n * a / sp.ktheta).epsilon(1e-13));
  // The left corner 10 above the tips instead: its gradient (1, 10) is
  // independent of (−1, 0) and no tangent direction is left (a vertex).
  sp.contact[1].point = {-a, 10};
  CHECK(reduced_hessian_min(sp, d, {n, n}) == std::numeric_limits<double>::infinity());
}

// The same condition against a different computation: on random one-contact
// steps solved by solve_step_problem, the curvature of U along the curve
// gap = 0 through the answer (the curve followed by Newton on the gap, U by
// hand with the frozen friction, a second difference) is the reduced
// Hessian of the Lagrangian (on the curve gap = 0, the Lagrangian is U).
TEST_CASE("step solver: the reduced Hessian is U's curvature along the contact", "[insertion][step]") {
  Draw d(11);
  int checked = 0, negative = 0;
  for (int trial = 0; trial < 400 && checked < 100; ++trial) {
    StepProblem sp;
    sp.kx = d.log_in(1, 1e4);
    sp.ktheta = d.log_in(1, 1e5);
    sp.eps0 = d.in(0.05, 0.5);
    sp.theta0 = d.in(-0.01, 0.01);
    sp.z_s = 1;
    sp.length_scale = 40;
    sp.force_scale = sp.kx;
    sp.contacts = 1;
    StepContact& c = sp.contact[0];
    const bool on_pegs = d.unit() < 0.5;
    const double a = d.in(3, 8), h = d.in(0, 60);  // the corner's reach and the height of S above it
    if (on_pegs) {
      // A mouth edge B (in H) against the peg's right side x = a in P, from S.
      c.line = StepContact::Line::OnPegs;
      c.normal = {-1, 0};
      c.offset = -a;
      c.point = {sp.eps0 + a - d.in(0.01, 0.2), sp.z_s + h * d.in(0.1, 0.9)};
    } else {
      // The corner (a, h) from S against a wall or a chamfer face on its right.
      c.line = StepContact::Line::OnHoles;
      const double tilt = d.unit() < 0.5 ? 0.0 : d.in(0.3, 1.0);
      c.normal = Eigen::Vector2d(-std::cos(tilt), -std::sin(tilt));
      c.point = {a, h};
      c.offset = c.normal.dot(Eigen::Vector2d(sp.eps0 + a - d.in(0.01, 0.2), sp.z_s + h));
    }
    sp.frozen = d.unit() < 0.5 ? 1 : 0;
    sp.friction[0] = {Eigen::Vector2d(a, h), Eigen::Vector2d(0, -d.in(0, 2) * sp.kx * 0.1)};
    const StepAnswer ans = solve_step_problem(sp, {});
    if (!ans.ok || ans.active != 1u || !(ans.normal[0] > 1e-6 * sp.force_scale)) continue;
    const double margin = reduced_hessian_min(sp, ans.deflection, ans.normal);
    // U by hand: the springs and the frozen friction's work.
    const auto energy = [&](const Eigen::Vector2d& dd) {
      const double th = sp.theta0 + dd.y(), cs = std::cos(th), sn = std::sin(th);
      double u = 0.5 * (sp.kx * dd.x() * dd.x() + sp.ktheta * dd.y() * dd.y());
      for (int j = 0; j < sp.frozen; ++j) {
        const Eigen::Vector2d w = sp.friction[0].point;
        const Eigen::Vector2d p(sp.eps0 + dd.x() + cs * w.x() + sn * w.y(), sp.z_s - sn * w.x() + cs * w.y());
        u -= sp.friction[0].force.dot(p);
      }
      return u;
    };
    // The curve gap = 0, by arc length s in the scaled variables v.
    const Eigen::Vector2d scale(1 / std::sqrt(sp.kx), 1 / std::sqrt(sp.ktheta));
    const GapDerivatives g0 = gap_derivatives(sp, c, ans.deflection);
    const Eigen::Vector2d gv = scale.cwiseProduct(g0.grad).normalized(), t(-gv.y(), gv.x());
    const auto on_curve = [&](double sarc) {
      Eigen::Vector2d v = ans.deflection.cwiseQuotient(scale) + sarc * t;
      for (int it = 0; it < 50; ++it) {
        const GapDerivatives g = gap_derivatives(sp, c, scale.cwiseProduct(v));
        const Eigen::Vector2d grad_v = scale.cwiseProduct(g.grad);
        v -= g.gap / grad_v.dot(gv) * gv;
        if (std::abs(g.gap) < 1e-15) break;
      }
      return energy(scale.cwiseProduct(v));
    };
    // A second difference, Richardson-extrapolated, over steps of 0.05 and
    // 0.025 in the scaled deflections (U is nearly quadratic there; shorter
    // steps drown in U's round-off: at 1e-3 it is 4e-6 of the result).
    const auto second = [&](double step) { return (on_curve(step) + on_curve(-step) - 2 * on_curve(0)) / (step * step); };
    const double curvature = (4 * second(0.025) - second(0.05)) / 3;
    INFO("trial " << trial << " on_pegs " << on_pegs << " margin " << margin << " curvature " << curvature);
    CHECK(std::abs(curvature - margin) <= 1e-7 * (1 + std::abs(margin)));
    ++checked;
    negative += margin < 0;
  }
  CHECK(checked == 100);
  // A minimiser returns minima: the saddles are the by-hand case above.
  CHECK(negative == 0);
}

TEST_CASE("the active-set step solver and Ipopt agree on 200 random insertions (issue 22)",
          "[insertion][step]") {
  // 200 valid inputs, 4 steps each, both solvers in the default continuation
  // (the active-set run without its Ipopt fallback).
  const Tally t = cross_check(200, 4, 20261220, false);
  INFO(summary(t));
  CHECK(t.runs == 200);
  // The new solver never fails where Ipopt succeeds.
  CHECK(t.only_active_set_failed[1] == 0);
  // Every accepted step is a stable equilibrium (the second-order condition).
  CHECK(t.unstable_steps[1] == 0);
  // The final stuck steps agree (pose, touching set, verdict): the stuck pose
  // is where the sliding branch ends, whichever solver looked past it.
  CHECK(t.stuck_step_differs[1] == 0);
  // Every step of every run agrees (benchmarks/results/insertion.md: the two
  // that differed before stage 2's Newton stopped at round-off of the step,
  // a wedge's onset and a corner's hand-over at a chamfer's lower edge, now
  // agree; Ipopt's run fails on one input where the active-set run does not:
  // "the stuck pose on right.inner.mouth could not be found").
  CHECK(t.differ[1] == 0);
}

// The minimiser at every step on the first 40 of those inputs (the 200 are
// the hidden "[step-every]" below: 6 minutes). Under AddressSanitizer the 40
// took 667 s, two thirds of that suite: there the first 10 are run (memory
// errors are what that build looks for; the release build runs all 40), as
// the probe runs every third case there.
#ifdef __SANITIZE_ADDRESS__
constexpr int kEveryStepRuns = 10;
#else
constexpr int kEveryStepRuns = 40;
#endif
TEST_CASE("the active-set step solver and Ipopt agree at every step on 40 random insertions (issue 22)",
          "[insertion][step]") {
  const Tally t = cross_check(kEveryStepRuns, 4, 20261220, true, false);
  INFO(summary(t));
  CHECK(t.runs == kEveryStepRuns);
  CHECK(t.only_active_set_failed[0] == 0);
  CHECK(t.unstable_steps[0] == 0);
  CHECK(t.stuck_step_differs[0] == 0);
  // Every step agrees, as on all 200 of the hidden "[step-every]"
  // (benchmarks/results/insertion.md). Before the coincident events at a
  // chamfer's lower edge were decided by the physics, 6 of the 200 differed
  // and 1 of these 40; then 1 of the 200, a tip -> tip hand-over whose shared
  // phase, 4.3e-10 long, one run resolved and the other crossed in one event
  // (events within 1e-9 in depth are now one).
  CHECK(t.differ[0] == 0);
}

// Two inputs of the 300 × 20-step cross-check on which the active-set solver
// failed before its fallbacks, while Ipopt succeeded: (1) from a start deep in
// the holes the linearised gaps admitted no step ("no QP step": the
// restoration QP); (2) the SQP stalled at a local minimum of the violation,
// the left peg caught diagonally at θ = −0.042 where Ipopt snaps the pegs
// upright to θ = −0.0048 ("iteration limit": the restart from the springs at
// rest). Both solvers must now give the same run.
TEST_CASE("step solver: a start deep in the holes and a diagonally caught peg are solved as Ipopt solves them",
          "[insertion][step]") {
  const InsertionProblem cases[] = {
      listed_problem(20, 0.25757780945465164, 4.3425443931377243, 5.5936915171133572, 26.720095183017563, 26.717450631580927,
              4.3683799941226509, 5.6019281311617108, 0.38656392012665042, 31.246613157045768,
              {3430.6933584615485, 3196.7198802381622, 0}, {0.17101165737155261, 0.0025106557449787134},
              2.1900502573581844),
      listed_problem(20, 0.15854484079092351, 5.332844999085161, 4.5473173082259599, 38.771908698060081, 38.754795184466751,
              5.3390633385301856, 4.589623170273561, 0.64209903528912238, 55.389576997487126,
              {1012.7327297777622, 255070.00102715005, 0}, {-0.26279180576566258, -0.00054263455721492476},
              3.6592404930060405)};
  for (const InsertionProblem& p : cases) {
    INFO(describe(p));
    // The default run (the active-set solver, Ipopt for a step it cannot
    // solve). Since the events are located the second input no longer starts
    // deep in the holes: the run follows the diagonally caught peg
    // continuously to the end of that branch near depth 1.52 (θ grows to
    // −0.043), where the active-set solver alone fails and Ipopt does not
    // (benchmarks/results/insertion.md).
    const Run a = run(p, {false, 500, StepSolver::ActiveSet});
    const Run b = run(p, {false, 500, StepSolver::Ipopt});
    REQUIRE_FALSE(b.failed);
    REQUIRE_FALSE(a.failed);
    CHECK(a.r.stats.stage1_solves > 0);
    CHECK(a.r.outcome == b.r.outcome);
    CHECK(compare(p, a.r, b.r).first < 0);
  }
}

// Two inputs of the 200-run cross-check on which the active-set solver alone
// stalled ("iteration limit") while Ipopt succeeded: (1) at a wedge's onset,
// a peg caught diagonally against a third contact (three gaps leaving no pose
// between them: the pegs cannot go deeper); (2) a corner at a chamfer's lower
// edge, where the wall and the mouth edge on the peg's side are nearly the
// same constraint. The expected runs are Ipopt's (a different algorithm).
TEST_CASE("step solver: a wedge's onset on three contacts and a corner at a chamfer's edge, without Ipopt",
          "[insertion][step]") {
  const InsertionProblem cases[] = {
      listed_problem(4, 0.36606002164751628, 4.7683386397388485, 5.0402329739246401, 21.999167477913751, 21.941016168407334,
              4.8116497963450664, 5.0662205317540723, 0.41239519718086792, 55.572270292573492,
              {1994.2602003229131, 479538.97842056019, 0}, {-0.21666475042758518, -0.0007394217534267808},
              6.146043824209551),
      listed_problem(4, 0.13087868695992375, 4.8681002750159417, 4.421748488139233, 26.437555320588377, 26.409116084385897,
              4.8892808869162527, 4.4462032922742862, 0.67112910952433946, 37.633280373614824,
              {553.68333386084839, 322.67556322603372, 2523.1976130547073}, {-5.3021580941363231, 0.0020205317356410484},
              8.8699939097176195)};
  for (const InsertionProblem& p : cases)
    for (const bool every_step : {false, true}) {
      INFO(describe(p) << (every_step ? " (every step)" : ""));
      const Run a = run(p, {every_step, 500, StepSolver::ActiveSet, false});
      const Run b = run(p, {every_step, 500, StepSolver::Ipopt});
      REQUIRE_FALSE(b.failed);
      REQUIRE_FALSE(a.failed);
      CHECK(a.r.outcome == b.r.outcome);
      CHECK(std::abs(a.r.depth - b.r.depth) <= 1e-8 * (1 + b.r.depth));
      CHECK(std::abs(a.r.peak_fz - b.r.peak_fz) <= 1e-6 * b.r.peak_fz);
    }
}

// The continuation half of the 200-run cross-check alone (hidden: run by name).
TEST_CASE("step solver cross-check: continuation of the 200 runs", "[.][step-continuation]") {
  const Tally t = cross_check(200, 4, 20261220, false);
  WARN(summary(t));
  if (const char* path = std::getenv("DUALPEG_CROSSCHECK_REPORT")) std::ofstream(path) << summary(t);
}

// The every-step half of the 200-run cross-check alone (hidden: run by name).
TEST_CASE("step solver cross-check: every step of the 200 runs", "[.][step-every]") {
  const Tally t = cross_check(200, 4, 20261220, true, false);
  WARN(summary(t));
  if (const char* path = std::getenv("DUALPEG_CROSSCHECK_REPORT")) std::ofstream(path) << summary(t);
  CHECK(t.runs == 200);
  CHECK(t.only_active_set_failed[0] == 0);
  CHECK(t.unstable_steps[0] == 0);
  CHECK(t.stuck_step_differs[0] == 0);
  CHECK(t.differ[0] == 0);
}

// The measurement behind the report (hidden: run by name).
TEST_CASE("step solver cross-check: 300 runs of 20 steps", "[.][step-large]") {
  const Tally t = cross_check(300, 20, 42);
  WARN(summary(t));
  if (const char* path = std::getenv("DUALPEG_CROSSCHECK_REPORT")) std::ofstream(path) << summary(t);
  CHECK(t.only_active_set_failed[0] == 0);
  CHECK(t.only_active_set_failed[1] == 0);
}

// The failure count (hidden): 200 runs of the default 200 steps, the
// continuation only (Ipopt at every step would take 10 minutes).
TEST_CASE("step solver failures: 200 runs of 200 steps", "[.][step-failures]") {
  const Tally t = cross_check(200, 200, 60, false);
  WARN(summary(t));
  if (const char* path = std::getenv("DUALPEG_CROSSCHECK_REPORT_200")) std::ofstream(path) << summary(t);
  CHECK(t.only_active_set_failed[1] == 0);
}

// The issue's benchmark row "fraction of random valid inputs that end in a
// solver failure" (4 s): 1000 inputs of the cross-check's
// ranges, the default run (the active-set solver, Ipopt for a step it cannot
// solve) at the default 200 steps.
TEST_CASE("solver failures of the default run: none in 1000 random inputs (issue 22)", "[insertion][step]") {
  Draw d(1000);
  int runs = 0, failed = 0, outside = 0;
  std::string report;
  while (runs < 1000) {
    const InsertionProblem p = random_problem(d, 200);
    try {
      validate(p);
    } catch (const InputError&) {
      continue;
    }
    ++runs;
    const Run r = run(p, {});
    if (r.failed) (r.outside ? outside : failed) += 1, report += r.error + ": " + describe(p) + "\n";
  }
  // A run that leaves the model (a corner touching above the mouths' plane,
  // insertion_driver.cpp: refuse_above_mouth) is no solver failure; it is rare.
  INFO(runs << " runs, " << failed << " solver failures, " << outside << " outside the model\n" << report);
  CHECK(failed == 0);
  CHECK(outside <= 5);
}

TEST_CASE("step solver: no heap allocation, and the same answers from 4 threads at once", "[insertion][step]") {
  // A two-contact step with frozen friction: a corner pressed on a wall and
  // an edge on the peg's side, the support tilted.
  StepProblem sp;
  sp.kx = 10;
  sp.ktheta = 1e4;
  sp.eps0 = 0.3;
  sp.theta0 = 0.002;
  sp.z_s = -49;
  sp.contacts = 2;
  sp.contact[0] = {StepContact::Line::OnHoles, {-1, 0}, {5, 50}, -5.05, 0};
  sp.contact[1] = {StepContact::Line::OnPegs, {-1, 0}, {5.05, 0.5}, -5 - 0.0, 1};
  sp.frozen = 1;
  sp.friction[0] = {{5, 50}, {0, -0.2}};
  sp.length_scale = 90;
  sp.force_scale = 10;
  std::vector<StepProblem> problems;
  for (int k = 0; k < 64; ++k) {
    StepProblem q = sp;
    q.eps0 = 0.2 + 0.003 * k;
    problems.push_back(q);
  }
  std::vector<StepAnswer> serial(problems.size());
  const long before = allocations.load();
  for (std::size_t k = 0; k < problems.size(); ++k) serial[k] = solve_step_problem(problems[k], {});
  CHECK(allocations.load() == before);
  {
    const std::vector<int> counted(10);  // the counter sees allocations
    CHECK(allocations.load() > before);
  }
  int solved = 0;
  for (const StepAnswer& a : serial) solved += a.ok;
  CHECK(solved == static_cast<int>(problems.size()));
  std::vector<std::vector<StepAnswer>> parallel(4, std::vector<StepAnswer>(problems.size()));
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int rep = 0; rep < 20; ++rep)
        for (std::size_t k = 0; k < problems.size(); ++k) parallel[t][k] = solve_step_problem(problems[k], {});
    });
  for (auto& th : threads) th.join();
  for (const auto& answers : parallel)
    for (std::size_t k = 0; k < problems.size(); ++k) {
      CHECK(answers[k].deflection == serial[k].deflection);
      CHECK(answers[k].normal == serial[k].normal);
    }
}

// The continuation's steps allocate nothing (issue 22: "no heap allocation
// per step"): an unrecorded run (InsertionOptions::record_steps = false, what
// a tolerance sample runs) of the worked example makes as many allocations
// at 4000 grid steps as at 1000 (the model, the result, the located events'
// names: the same events for any step count), where the active-set search's
// vector of visited sets (before 2026-12-24) was allocated at every step.
TEST_CASE("insertion: an unrecorded run allocates nothing a step", "[insertion][step]") {
  InsertionProblem p = dualpeg::test::worked_insertion();
  InsertionOptions o;
  o.record_steps = false;
  const auto count = [&](int steps) {
    p.steps = steps;
    const long before = allocations.load();
    const InsertionResult r = insert(p, o);
    const long made = allocations.load() - before;
    REQUIRE(r.outcome == InsertionOutcome::Inserted);
    return made;
  };
  const long at_1000 = count(1000), at_4000 = count(4000);
  INFO("allocations: " << at_1000 << " at 1000 steps, " << at_4000 << " at 4000");
  CHECK(at_4000 == at_1000);
  CHECK(at_1000 > 0);  // the counter sees the run's own
}
