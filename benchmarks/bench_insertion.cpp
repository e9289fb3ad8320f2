// Quasi-static insertion (insertion.hpp): a 1000-step run warm-started
// (continuation, stage 1 only when the active set changes) and with stage 1
// at every step, by the active-set step solver and by Ipopt, and how Ipopt's
// time splits between set-up and its solves. Targets: 1000 steps <= 100 ms
// warm-started (issue 13), <= 2 ms with the new step solver (issue 22). And
// `design` over a 5 x 5 error box (the check grid; the solvers work on its
// corners) <= 10 s.
#include <benchmark/benchmark.h>

#include <fmt/format.h>
#include <bit>
#include <numbers>

#include "dualpeg/design.hpp"
#include "dualpeg/insertion.hpp"
#include "dualpeg/insertion_step.hpp"

namespace {

dualpeg::InsertionProblem problem(int steps) {
  dualpeg::InsertionProblem p;
  const dualpeg::Geometry g = dualpeg::default_geometry(dualpeg::Mode::TwoPointInner);
  p.parts = g;
  p.friction = g.friction;
  p.holes = {5.025, 5.025};
  p.chamfer = {0.5, std::numbers::pi / 4};
  p.compliance = {10, 1e4, 50};
  p.error = {0.3, 0.002};
  p.depth_max = 12;
  p.steps = steps;
  return p;
}

void report(benchmark::State& state, const dualpeg::InsertionResult& r) {
  state.counters["stage1_solves"] = r.stats.stage1_solves;
  state.counters["sqp_iterations"] = static_cast<double>(r.stats.sqp_iterations);
  state.counters["ipopt_solves"] = r.stats.ipopt_solves;
  state.counters["ipopt_setup_ms"] = 1e3 * r.stats.setup_seconds;
  state.counters["ipopt_solve_ms"] = 1e3 * r.stats.ipopt_seconds;
  state.counters["newton_solves"] = r.stats.newton_solves;
  state.counters["searched_steps"] = r.stats.searched_steps;
  state.counters["halved_steps"] = r.stats.halved_steps;
  state.counters["ipopt_iterations"] = static_cast<double>(r.stats.ipopt_iterations);
}

// range(0): depth steps; range(1): 1 = the step minimiser at every step
// (always_stage1); range(2): 0 = the active-set solver, 1 = Ipopt. The README
// worked example, both solvers side by side in one run (issue 22).
void BM_Insert(benchmark::State& state) {
  const auto p = problem(static_cast<int>(state.range(0)));
  const dualpeg::InsertionOptions o{state.range(1) == 1, 500,
                                    state.range(2) == 0 ? dualpeg::StepSolver::ActiveSet : dualpeg::StepSolver::Ipopt};
  dualpeg::InsertionResult r;
  for (auto _ : state) {
    r = dualpeg::insert(p, o);
    benchmark::DoNotOptimize(r.steps.data());
  }
  report(state, r);
}
BENCHMARK(BM_Insert)
    ->ArgNames({"steps", "every_step", "ipopt"})
    ->Args({1000, 0, 0})
    ->Args({1000, 0, 1})
    ->Args({100, 0, 0})
    ->Args({100, 0, 1})
    ->Args({1000, 1, 0})
    ->Args({100, 1, 1})
    ->Unit(benchmark::kMillisecond);

// The same run without step records (InsertionOptions::record_steps = false,
// what a tolerance sample runs): the solver's share of BM_Insert, the rest
// being the record (forces, labels, regions, stability margins).
void BM_InsertUnrecorded(benchmark::State& state) {
  const auto p = problem(static_cast<int>(state.range(0)));
  dualpeg::InsertionOptions o;
  o.record_steps = false;
  dualpeg::InsertionResult r;
  for (auto _ : state) {
    r = dualpeg::insert(p, o);
    benchmark::DoNotOptimize(r.steps.data());
  }
  report(state, r);
}
BENCHMARK(BM_InsertUnrecorded)->ArgName("steps")->Arg(1000)->Arg(100)->Unit(benchmark::kMillisecond);

// A row's insertion (issue 23), 1000 steps: range(0) = 0 the README worked
// example's pair given as a row (row_of: the same run through row_chamfer.hpp's
// kinematics), 1 the README's three chamfered pins (--compliance 10,1e4,20
// --error 0.25,-0.003 --depth-max 10).
void BM_InsertRow(benchmark::State& state) {
  dualpeg::RowInsertionProblem p;
  if (state.range(0) == 0) {
    const auto pair = problem(1000);
    p = {dualpeg::row_of(pair.parts, pair.holes, pair.chamfer), pair.friction, pair.compliance, pair.error,
         pair.depth_max, pair.steps};
  } else {
    const dualpeg::Chamfer ch{0.3, std::numbers::pi / 4};
    p.row.pegs = {{-12, 3.0}, {0, 2.5}, {9, 2.0}};
    p.row.holes = {{-12, 3.02, ch}, {0.01, 2.53, ch}, {9, 2.03, ch}};
    p.friction = {0.2};
    p.compliance = {10, 1e4, 20};
    p.error = {0.25, -0.003};
    p.depth_max = 10;
    p.steps = 1000;
  }
  dualpeg::RowInsertionResult r;
  for (auto _ : state) {
    r = dualpeg::insert(p);
    benchmark::DoNotOptimize(r.steps.data());
  }
  state.counters["newton_solves"] = r.stats.newton_solves;
  state.counters["stage1_solves"] = r.stats.stage1_solves;
}
BENCHMARK(BM_InsertRow)->ArgNames({"three_pins"})->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// One stage-1 solve alone: a tilted support, a tip corner pressed on a wall and
// an edge on the peg's side, frozen friction, from the springs at rest (cold)
// or warm-started from the answer 0.01 mm above (pose, set, normal forces).
void BM_StepSolve(benchmark::State& state) {
  dualpeg::StepProblem sp;
  sp.kx = 10;
  sp.ktheta = 1e4;
  sp.eps0 = 0.3;
  sp.theta0 = 0.002;
  sp.z_s = -40;  // the tips 10 mm deep, the mouth edge 0.5 mm below the top
  sp.contacts = 2;
  sp.contact[0] = {dualpeg::StepContact::Line::OnHoles, {-1, 0}, {5, 50}, -5.05, 0};
  sp.contact[1] = {dualpeg::StepContact::Line::OnPegs, {-1, 0}, {5.05, 0.5}, -5, 1};
  sp.frozen = 1;
  sp.friction[0] = {{5, 50}, {0, -0.2}};
  sp.length_scale = 90;
  sp.force_scale = 10;
  dualpeg::StepStart start;
  if (state.range(0) == 1) {  // from the answer 0.01 mm above, as a continuation step
    dualpeg::StepProblem above = sp;
    above.z_s -= 0.01;
    const auto a = dualpeg::solve_step_problem(above, start);
    start.deflection = a.deflection;
    start.active = a.active;
    start.normal = a.normal;
  }
  dualpeg::StepAnswer a;
  for (auto _ : state) {
    a = dualpeg::solve_step_problem(sp, start);
    benchmark::DoNotOptimize(a);
  }
  state.counters["sqp_iterations"] = a.iterations;
  state.counters["newton_iterations"] = a.newton_iterations;
  state.counters["active_sites"] = std::popcount(a.active);
}
BENCHMARK(BM_StepSolve)->ArgName("warm")->Arg(0)->Arg(1);

// The README's design run: Kx 1..100, Kθ 1e2..1e5, Lc 0..60, ε0 ±0.3,
// θ0 ±2 mrad, μ 0.15..0.25, 60 steps to 12 mm; the answer checked on the
// 5 x 5 error grid x 2 μ (50 runs).
dualpeg::DesignProblem design_problem() {
  dualpeg::DesignProblem d;
  d.parts = dualpeg::default_geometry(dualpeg::Mode::TwoPointInner);
  d.holes = {5.025, 5.025};
  d.chamfer = {0.5, std::numbers::pi / 4};
  d.errors = {{-0.3, 0.3}, {-0.002, 0.002}};
  d.mu = {0.15, 0.25};
  d.bounds = {{1, 100}, {1e2, 1e5}, {0, 60}};
  d.depth_max = 12;
  d.steps = 60;
  d.box_points = 5;
  return d;
}

void label(benchmark::State& state, const std::string& method, const dualpeg::DesignResult& r) {
  state.SetLabel(fmt::format("{}: Kx {:.4g}, Ktheta {:.4g}, Lc {:.4g}, peak {:.4g}, margin {:.4g}, {}", method,
                             r.compliance.kx, r.compliance.ktheta, r.compliance.lc, r.check.peak_fz,
                             r.check.margin, r.feasible ? "feasible" : "infeasible"));
  state.counters["evaluations"] = r.evaluations;
}

void BM_Design5x5(benchmark::State& state) {
  const auto d = design_problem();
  const auto solver = state.range(0) == 0 ? dualpeg::DesignSolver::NLopt : dualpeg::DesignSolver::Ipopt;
  dualpeg::DesignResult r;
  for (auto _ : state) {
    r = dualpeg::design(d, solver);
    benchmark::ClobberMemory();
  }
  label(state, std::string(dualpeg::design_solver_name(solver)), r);
}
BENCHMARK(BM_Design5x5)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond);

void BM_DesignReference5x5(benchmark::State& state) {
  const auto d = design_problem();
  dualpeg::DesignResult r;
  for (auto _ : state) {
    r = dualpeg::design_reference(d, 3);
    benchmark::ClobberMemory();
  }
  label(state, "grid 3x3x3", r);
}
BENCHMARK(BM_DesignReference5x5)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
