// Tolerance studies (tolerance.hpp): samples per second of a geometry-only
// study (draw, entry, forming depth, wedging; no insertion) on 1 and 2
// threads — target ≥ 10^6 samples/s on 2 threads (issue 14) — and the parts of
// one sample: the draw, the evaluation, the two-contact closed form against the
// LP it replaces on the hot path; and a study with a compliance (each sample
// also runs insertion.hpp's quasi-static insertion): samples per second on 1
// and 2 threads (the insertions run at once, their Ipopt solves one at a time:
// tolerance_insertion.hpp).
#include <benchmark/benchmark.h>

#include "dualpeg/tolerance.hpp"
#include "dualpeg/tolerance_insertion.hpp"
#include "dualpeg/wedging.hpp"

using namespace dualpeg;

namespace {

// examples/tolerance/dowel-pins-h7h6.toml, built here (the benchmarks link the
// model only, not the CLI's TOML reader).
Study dowel_study() {
  Study st;
  st.input(Input::Sp) = Distribution::band_normal(30.0, -0.01, 0.01, false);
  st.input(Input::Sh) = Distribution::band_normal(30.0, -0.01, 0.01, false);
  st.input(Input::R1Peg) = Distribution::band_uniform(10.0, -0.009, 0.0).scaled(0.5);
  st.input(Input::R2Peg) = st.input(Input::R1Peg);
  st.input(Input::R1Hole) = Distribution::band_uniform(10.0, 0.0, 0.015).scaled(0.5);
  st.input(Input::R2Hole) = st.input(Input::R1Hole);
  st.input(Input::Mu) = Distribution::truncated_normal(0.15, 0.03, 0.05, 0.3);
  st.input(Input::Eps0) = Distribution::band_normal(0.0, -0.02, 0.02, false);
  st.input(Input::Theta0) = Distribution::band_normal(0.0, -0.001745, 0.001745, false);
  st.input(Input::Depth) = Distribution::fixed(8.0);
  st.input(Input::WrenchX) = Distribution::fixed(0.0);
  st.input(Input::WrenchY) = Distribution::fixed(0.0);
  st.capture = 0.3;
  st.depth_bins = 160;
  return st;
}

// A whole run of 2^20 samples on state.range(0) threads; items = samples.
void tolerance_run(benchmark::State& state) {
  const Study st = dowel_study();
  const int threads = static_cast<int>(state.range(0));
  const std::uint64_t n = 1u << 20;
  std::uint64_t seed = 1;
  for (auto _ : state) benchmark::DoNotOptimize(run(st, seed++, 0, n, threads));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
  state.SetLabel(threads == 1 ? "geometry-only study, 1 thread" : "geometry-only study, 2 threads");
}

// The dowel study through the wrist of examples/tolerance/dowel-pins-h7h6-wrist.toml
// (Kx = 10 N/mm, Kθ = 10^4 N·mm/rad, Lc = 50 mm, 0.3 mm chamfers, 100 steps),
// on state.range(0) threads (the insertions run at once, their Ipopt solves
// taking turns: lib/src/ipopt_lock.hpp), state.range(1) samples a run: 32
// (as before) and 512, where the two threads' last samples (one may run 5×
// as long as the mean) weigh less, as in a study of thousands.
void tolerance_insertion_run(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  Study st = dowel_study();
  StudyCompliance c;
  c.kx = 10;
  c.ktheta = 1e4;
  c.lc = 50;
  c.chamfer_width = 0.3;
  c.steps = 100;
  c.force_max = 2;
  st.compliance = c;
  const auto n = static_cast<std::uint64_t>(state.range(1));
  // The same samples every iteration (seed 1): the samples' costs differ
  // several-fold, so a new seed an iteration made the time depend on how
  // many iterations ran.
  for (auto _ : state) benchmark::DoNotOptimize(run(st, 1, 0, n, threads, {}, {}, insertion_model()));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
  state.SetLabel(threads == 1 ? "study with insertion (100 steps), 1 thread"
                              : "study with insertion (100 steps), 2 threads");
}

void draw_one(benchmark::State& state) {
  const Study st = dowel_study();
  std::uint64_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(draw(st, 1, i++));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

void evaluate_one(benchmark::State& state) {
  const Study st = dowel_study();
  std::vector<SampleInputs> in;
  for (std::uint64_t i = 0; i < 4096; ++i) in.push_back(draw(st, 1, i));
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(evaluate(st, in[k++ & 4095]));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

// The two contacts of a two-point outer state: closed form vs the LP.
std::vector<FrictionContact> outer_pair() {
  Geometry g = default_geometry(Mode::TwoPointOuter);
  return mode_friction_contacts(Mode::TwoPointOuter, Tilt::Plus, g);
}
void wedging_closed_form(benchmark::State& state) {
  const auto cs = outer_pair();
  for (auto _ : state) benchmark::DoNotOptimize(two_contact_wedging(cs[0], cs[1]));
}
void wedging_lp(benchmark::State& state) {
  const auto cs = outer_pair();
  for (auto _ : state) benchmark::DoNotOptimize(wedging_possible(cs));
}

}  // namespace

BENCHMARK(tolerance_run)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(tolerance_insertion_run)
    ->Args({1, 32})
    ->Args({2, 32})
    ->Args({1, 512})
    ->Args({2, 512})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(draw_one);
BENCHMARK(evaluate_one);
BENCHMARK(wedging_closed_form);
BENCHMARK(wedging_lp);
BENCHMARK_MAIN();
