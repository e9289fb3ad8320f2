// Quasi-static insertion (insertion.hpp): a 1000-step run warm-started
// (continuation, Ipopt only when the active set changes) and with Ipopt at
// every step, and how Ipopt's time splits between set-up and its solves.
// Target (issue 13): 1000 steps <= 100 ms warm-started.
#include <benchmark/benchmark.h>

#include <numbers>

#include "dualpeg/insertion.hpp"

namespace {

dualpeg::InsertionProblem problem(int steps) {
  dualpeg::InsertionProblem p;
  p.g = dualpeg::default_geometry(dualpeg::Mode::TwoPointInner);
  p.holes = {5.025, 5.025};
  p.chamfer = {0.5, std::numbers::pi / 4};
  p.compliance = {10, 1e4, 50};
  p.error = {0.3, 0.002};
  p.depth_max = 12;
  p.steps = steps;
  return p;
}

void report(benchmark::State& state, const dualpeg::InsertionResult& r) {
  state.counters["ipopt_solves"] = r.stats.ipopt_solves;
  state.counters["ipopt_setup_ms"] = 1e3 * r.stats.setup_seconds;
  state.counters["ipopt_solve_ms"] = 1e3 * r.stats.ipopt_seconds;
  state.counters["newton_solves"] = r.stats.newton_solves;
  state.counters["searched_steps"] = r.stats.searched_steps;
  state.counters["halved_steps"] = r.stats.halved_steps;
  state.counters["ipopt_iterations"] = static_cast<double>(r.stats.ipopt_iterations);
}

void BM_Insert1000Warm(benchmark::State& state) {
  const auto p = problem(1000);
  dualpeg::InsertionResult r;
  for (auto _ : state) {
    r = dualpeg::insert(p);
    benchmark::DoNotOptimize(r.peak_fz);
  }
  report(state, r);
}
BENCHMARK(BM_Insert1000Warm)->Unit(benchmark::kMillisecond);

void BM_Insert1000IpoptEveryStep(benchmark::State& state) {
  const auto p = problem(1000);
  dualpeg::InsertionResult r;
  for (auto _ : state) {
    r = dualpeg::insert(p, dualpeg::InsertionOptions{true});
    benchmark::DoNotOptimize(r.peak_fz);
  }
  report(state, r);
}
BENCHMARK(BM_Insert1000IpoptEveryStep)->Unit(benchmark::kMillisecond);

void BM_Insert100Warm(benchmark::State& state) {
  const auto p = problem(100);
  dualpeg::InsertionResult r;
  for (auto _ : state) {
    r = dualpeg::insert(p);
    benchmark::DoNotOptimize(r.peak_fz);
  }
  report(state, r);
}
BENCHMARK(BM_Insert100Warm)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
