// Checks of the compliance design (design.hpp): the solvers' answers against a
// grid over the compliance box written here (objective and margins computed
// per grid point from insert() runs by this file's own code), an infeasible
// box, and bad input of `dualpeg design`.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <nlohmann/json.hpp>

#include "../cli/run.hpp"
#include "dualpeg/design.hpp"
#include "dualpeg/errors.hpp"
#include "../common/worked_insertion.hpp"

using namespace dualpeg;

namespace {

// The wedge reserve of a run, written here from the step forces: for each
// pair of contacts pushed from opposite sides, the larger of the angles
// between each normal and the chord to the other (atan2 of cross and dot),
// less the friction angle; jams and wedges count minus the depth fraction not
// reached (design.hpp's definition).
double margin_here(const InsertionProblem& p, const InsertionResult& r) {
  if (r.outcome != InsertionOutcome::Inserted) return -std::max(1 - r.depth / p.depth_max, 1.0 / p.steps);
  const double cone = std::atan(p.friction.mu);
  double m = std::numbers::pi / 2 - cone;
  for (const auto& s : r.steps) {
    if (!s.sliding) continue;
    for (const auto& a : s.forces)
      for (const auto& b : s.forces) {
        if (&a == &b || a.n_H.x() * b.n_H.x() >= 0) continue;
        const auto angle = [](const Eigen::Vector2d& n, const Eigen::Vector2d& d) {
          return std::atan2(std::abs(n.x() * d.y() - n.y() * d.x()), n.dot(d));
        };
        m = std::min(m, std::max(angle(a.n_H, b.p_H - a.p_H), angle(b.n_H, a.p_H - b.p_H)) - cone);
      }
  }
  return m;
}

struct GridPoint {
  double kx, peak, margin;
};

// F and G at Kx over the four corners of the error box, from insert() runs.
GridPoint evaluate_here(const DesignProblem& d, double kx) {
  GridPoint g{kx, 0, 1e9};
  for (double e : {d.errors.eps0.lo, d.errors.eps0.hi})
    for (double t : {d.errors.theta0.lo, d.errors.theta0.hi}) {
      InsertionProblem p;
      p.parts = d.parts;
      p.friction.mu = d.mu.lo;
      p.holes = d.holes;
      p.chamfer = d.chamfer;
      p.compliance = {kx, d.bounds.ktheta.lo, d.bounds.lc.lo};
      p.error = {e, t};
      p.depth_max = d.depth_max;
      p.steps = d.steps;
      const InsertionResult r = insert(p);
      g.peak = std::max(g.peak, r.peak_fz);
      g.margin = std::min(g.margin, margin_here(p, r));
    }
  return g;
}

}  // namespace

TEST_CASE("design: the margin of a run is the wedge reserve written here", "[design]") {
  const DesignProblem d = test::small_design();
  for (double kx : {1.0, 30.0}) {
    const InsertionProblem p = insertion_problem(d, {kx, 1e3, 0}, {0.3, 0.002, 0.2});
    const InsertionResult r = insert(p);
    CHECK(scenario_margin(p, r) == Approx(margin_here(p, r)).margin(1e-12));
  }
  // A wedged run (tests/insertion/test_insertion.cpp: wedged shallow) counts
  // minus the fraction of the depth it did not reach.
  DesignProblem w = test::small_design();
  w.depth_max = 15;
  w.steps = 300;
  const InsertionProblem p = insertion_problem(w, {10, 1e5, 1000}, {-10, 0.01, 0.2});
  const InsertionResult r = insert(p);
  REQUIRE(r.outcome == InsertionOutcome::Wedged);
  CHECK(scenario_margin(p, r) == Approx(-(1 - r.depth / 15)).epsilon(1e-12));
}

// The worst scenario of a symmetric pair: the mirror images (ε0, θ0) and
// (−ε0, −θ0) are the same run reflected, so their margins and peaks agree to
// round-off (at 60 steps, not to the bit), and the first of them in the
// scenario list is named, in either order of the list: round-off used to
// pick one.
TEST_CASE("design: mirror-image scenarios tie and the first of them is the worst", "[design]") {
  DesignProblem d = test::small_design();
  d.steps = 60;
  REQUIRE(d.parts.r1 == d.parts.r2);
  REQUIRE(d.holes.R1 == d.holes.R2);
  const Scenario a{-0.3, -0.002, 0.25}, b{0.3, 0.002, 0.25};
  int not_to_the_bit = 0;
  for (const Compliance c : {Compliance{1, 100, 60}, Compliance{1, 1e3, 40}, Compliance{10, 1e4, 50}}) {
    const InsertionResult ra = insert(insertion_problem(d, c, a)), rb = insert(insertion_problem(d, c, b));
    REQUIRE(ra.peak_fz == Approx(rb.peak_fz).epsilon(1e-8));
    not_to_the_bit += ra.peak_fz != rb.peak_fz;
    for (const auto& order : {std::vector<Scenario>{a, b}, std::vector<Scenario>{b, a}}) {
      const DesignEvaluation e = evaluate_design(d, c, order);
      CHECK(e.worst.scenario.eps0 == order[0].eps0);
      CHECK(e.worst.scenario.theta0 == order[0].theta0);
      CHECK(e.peak_fz == std::max(ra.peak_fz, rb.peak_fz));
    }
  }
  CHECK(not_to_the_bit > 0);  // else this test no longer sees a round-off tie
}

TEST_CASE("design: NLopt and Ipopt answers against a grid over Kx computed here", "[design]") {
  const DesignProblem d = test::small_design();
  // The grid here: 9 log-spaced Kx values (the reference's points with 9 per axis).
  std::vector<GridPoint> grid;
  for (int i = 0; i < 9; ++i) grid.push_back(evaluate_here(d, std::pow(100.0, i / 8.0)));
  const GridPoint* best = nullptr;
  for (const auto& g : grid)
    if (g.margin >= 0 && (!best || g.peak < best->peak)) best = &g;
  REQUIRE(best);  // some Kx inserts at every corner

  // The library's grid reference visits the same points: the same best.
  const DesignResult ref = design_reference(d, 9);
  REQUIRE(ref.feasible);
  CHECK(ref.compliance.kx == Approx(best->kx).epsilon(1e-12));
  CHECK(ref.corners.peak_fz == Approx(best->peak).epsilon(1e-12));
  CHECK(ref.corners.margin == Approx(best->margin).epsilon(1e-12));

  for (DesignSolver s : {DesignSolver::NLopt, DesignSolver::Ipopt}) {
    INFO(design_solver_name(s));
    const DesignResult r = design(d, s, {20, 15, 6});
    INFO(r.status);
    REQUIRE(r.feasible);
    // Its own answer, recomputed here: feasible, and no worse than the grid's
    // best (it may lie between grid points; 1% slack for the search's end).
    const GridPoint here = evaluate_here(d, r.compliance.kx);
    CHECK(here.margin >= 0);
    CHECK(here.peak == Approx(r.corners.peak_fz).epsilon(1e-12));
    CHECK(here.peak <= best->peak * 1.01);
    CHECK(r.check.margin >= 0);
    CHECK(r.check.failures == 0);
  }
}

TEST_CASE("design: a box where nothing works is feasible = false with the best margin", "[design]") {
  // Centre 1000 above the tips with a 10 mrad tilt: two-point inner contact
  // forms shallow and wedges (test_insertion.cpp) for every Kx of the box.
  DesignProblem d = test::small_design();
  d.errors = {{-10, -10}, {0.01, 0.01}};
  d.bounds = {{5, 20}, {1e5, 1e5}, {1000, 1000}};
  const DesignResult r = design(d, DesignSolver::NLopt, {8, 4, 4});
  CHECK_FALSE(r.feasible);
  CHECK(r.check.margin < 0);
  CHECK(r.best_margin < 0);
  CHECK(r.check.worst.outcome == InsertionOutcome::Wedged);
  // Independently: each Kx of a grid here wedges or jams.
  for (double kx : {5.0, 10.0, 20.0}) CHECK(evaluate_here(d, kx).margin < 0);

  const auto cli = cli_test::run(
      "design --D 10.05 --chamfer 0.5 --error-box=-10:-10,0.01:0.01 --mu-range 0.2:0.2 "
      "--bounds KX=5:20,KTHETA=1e5:1e5,LC=1000:1000 --depth-max 6 --steps 30 --box-points 2 "
      "--global-evaluations 8 --local-evaluations 4 --reference-points 2 --json -");
  REQUIRE(cli.status == 0);
  const auto j = nlohmann::json::parse(cli.out);
  CHECK(j["feasible"] == false);
  CHECK(j["best_margin"].get<double>() < 0);
  for (const char* key : {"compliance", "worst", "margin", "peak_fz", "solvers", "reference"})
    CHECK(j.contains(key));
  CHECK(j["worst"]["outcome"] == "wedged");
}

TEST_CASE("dualpeg design: bad input exits 2 naming the field, no output", "[design][cli]") {
  struct Bad {
    std::string flag, value, says;
  };
  for (const Bad& b : {Bad{"--error-box", "0.3:-0.3,0:0.001", "--error-box EPS: the range is inverted"},
                       Bad{"--error-box", "nan:0.3,0:0.001", "--error-box EPS LO"},
                       Bad{"--error-box", "-0.3:0.3", "EPS:EPS,THETA:THETA"},
                       Bad{"--error-box", "-2:2,0:0.001", "does not enter"},
                       Bad{"--mu-range", "0.3:0.1", "--mu-range"},
                       Bad{"--bounds", "KX=0:10,KTHETA=1e3:1e4,LC=0:10", "--bounds KX"},
                       Bad{"--bounds", "KX=1:10,KTHETA=1e4:1e3,LC=0:10", "--bounds KTHETA"},
                       Bad{"--bounds", "KX=1:10,KTHETA=1e3:1e4", "KX=A:B,KTHETA=A:B,LC=A:B"},
                       // Each end of the box is named with its own quantity, not a force ratio's.
                       Bad{"--bounds", "KX=1:100,KTHETA=1e2:1e5,LC=-1:60",
                           "--bounds LC: the height of the compliance centre must be finite and >= 0"},
                       Bad{"--bounds", "KX=1:100,KTHETA=1e2:1e5,LC=0:inf",
                           "--bounds LC: the height of the compliance centre must be finite and >= 0"},
                       Bad{"--bounds", "KX=1:inf,KTHETA=1e2:1e5,LC=0:60", "--bounds KX: a stiffness must be finite and > 0"},
                       Bad{"--bounds", "KX=1:100,KTHETA=0:1e5,LC=0:60", "--bounds KTHETA: a stiffness must be finite and > 0"},
                       Bad{"--bounds", "KX=1:10,KX=1:10,LC=0:10", "KX=A:B,KTHETA=A:B,LC=A:B"},
                       Bad{"--objective", "mean-fz", "--objective"},
                       Bad{"--steps", "0", "--steps"}}) {
    std::map<std::string, std::string> flags = {
        {"--D", "10.05"},          {"--chamfer", "0.5"},
        {"--error-box", "-0.3:0.3,-0.002:0.002"}, {"--mu-range", "0.15:0.25"},
        {"--bounds", "KX=1:100,KTHETA=1e2:1e5,LC=0:60"}, {"--depth-max", "6"}};
    flags[b.flag] = b.value;
    std::string args = "design --json -";
    for (const auto& [f, v] : flags) args += " " + f + "=" + v;
    INFO(args);
    const auto r = cli_test::run(args);
    CHECK(r.status == 2);
    CHECK(r.out.empty());
    CHECK(r.err.find(b.says) != std::string::npos);
  }
}

TEST_CASE("design: InputError names the library's field, never a front end's flag", "[design]") {
  // Each bad input of the problem, with the field (design.hpp's kDesignFields)
  // its message must carry and the message after the field.
  struct Bad {
    std::function<void(DesignProblem&)> make;
    std::string field, rest;
  };
  for (const Bad& b :
       {Bad{[](DesignProblem& d) { d.errors.eps0 = {0.3, -0.3}; }, "error_box.eps", ": the range is inverted (0.3 > -0.3)"},
        Bad{[](DesignProblem& d) { d.errors.theta0 = {0, NAN}; }, "error_box.theta",
            ": the ends must be finite numbers (got 0:nan)"},
        Bad{[](DesignProblem& d) { d.mu = {0, 0.2}; }, "mu_range", ": mu must be > 0 (got 0)"},
        Bad{[](DesignProblem& d) { d.bounds.kx = {0, 10}; }, "bounds.kx",
            ": a stiffness must be finite and > 0, got 0:10"},
        Bad{[](DesignProblem& d) { d.bounds.lc = {-1, 0}; }, "bounds.lc",
            ": the height of the compliance centre must be finite and >= 0, got -1:0"},
        Bad{[](DesignProblem& d) { d.box_points = 1; }, "box_points", " must be between 2 and 50 (got 1)"},
        Bad{[](DesignProblem& d) { d.mu_points = 21; }, "mu_points", " must be between 1 and 20 (got 21)"},
        // Lateral error 2 at the first corner against chamfer 0.5 + clearance 0.015 (test::small_design's
        // pegs r = 5 at pitch 30 in holes R = 5.025 at pitch 30.02: each has 0.025 - 0.01 of play).
        Bad{[](DesignProblem& d) { d.errors.eps0 = {-2, 2}; }, "error_box",
            " corner EPS = -2, THETA = -0.002 with LC = 0: does not enter: lateral error 2 > chamfer 0.5 + "
            "clearance 0.015 (EPS)"}}) {
    DesignProblem d = test::small_design();
    b.make(d);
    INFO(b.field);
    try {
      validate(d);
      FAIL("validate accepted it");
    } catch (const InputError& e) {
      CHECK(e.field() == b.field);
      CHECK(std::string(e.what()) == b.field + b.rest);
      CHECK(std::string(e.what()).find("--") == std::string::npos);
    }
  }
  const auto field_of = [](const std::function<void()>& run) -> std::string {
    try {
      run();
    } catch (const InputError& e) {
      CHECK(std::string(e.what()).find("--") == std::string::npos);
      return e.field();
    }
    return "(accepted)";
  };
  CHECK(field_of([] { design_reference(test::small_design(), 1); }) == "reference_points");
  CHECK(field_of([] { design(test::small_design(), DesignSolver::NLopt, {0, 4, 4}); }) == "global_evaluations");
  CHECK(field_of([] { design(test::small_design(), DesignSolver::Ipopt, {8, 4, 0}); }) == "ipopt_iterations");
  CHECK(field_of([] { parse_objective("mean-fz"); }) == "objective");
  CHECK(field_of([] { parse_design_solvers("all", "solver"); }) == "solver");
}

TEST_CASE("design: the solver choices and the objective come from one table each", "[design]") {
  CHECK(word_list(kDesignSolverChoices) == "nlopt, ipopt or both");
  CHECK(parse_design_solvers("both", "solver") == DesignSolvers::Both);
  CHECK(solvers_of(DesignSolvers::Both) == std::vector<DesignSolver>{DesignSolver::NLopt, DesignSolver::Ipopt});
  CHECK(solvers_of(DesignSolvers::Ipopt) == std::vector<DesignSolver>{DesignSolver::Ipopt});
  CHECK(design_solver_name(DesignSolver::Ipopt) == "ipopt");
  CHECK(objective_name(parse_objective("peak-fz")) == "peak-fz");
  ComplianceBounds b{{1, 2}, {3, 4}, {5, 6}};
  CHECK(b[ComplianceAxis::Ktheta].hi == 4);
  CHECK(range_kind(ComplianceAxis::Lc) == RangeKind::Height);
}
