// Benchmarks of the contact states (issue 10, part A): the state at one pose,
// the largest tilt at one depth, and the depth sweep `dualpeg states
// --depth-range` makes (sweep_depths, 10^4 samples). Targets: 200 ns, 5 µs,
// 50 ms (benchmarks/results/states.md).
#include <benchmark/benchmark.h>

#include "opaque.hpp"

#include "dualpeg/state_wedging.hpp"

namespace {

using namespace dualpeg;

// The README's worked example: the default two-point-outer pegs in 10.05 mm holes.
Geometry pegs() { return default_geometry(Mode::TwoPointOuter); }
constexpr Holes kHoles{5.025, 5.025};

// The touching sites at a pose and the paper mode they form.
void BM_StateAtPose(benchmark::State& state) {
  const Geometry g = pegs();
  const LargestTilt lt = largest_tilt(g, kHoles, 5.0, Tilt::Plus);
  Pose pose{lt.x0, 5.0, lt.theta};
  for (auto _ : state) {
    benchmark::DoNotOptimize(pose);
    const SiteSet s = touching_sites(g, kHoles, pose);
    benchmark::DoNotOptimize(paper_mode(s, Tilt::Plus));
  }
}
BENCHMARK(BM_StateAtPose);

void BM_LargestTilt(benchmark::State& state) {
  const Geometry g = pegs();
  double l = 5.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(largest_tilt(g, kHoles, bench::opaque(l), Tilt::Plus));
  }
}
BENCHMARK(BM_LargestTilt);

// Shallow: the tilt is limited by a peg leaving its hole (the longest search).
void BM_LargestTiltShallow(benchmark::State& state) {
  const Geometry g = pegs();
  double l = 0.5;
  for (auto _ : state) {
    benchmark::DoNotOptimize(largest_tilt(g, kHoles, bench::opaque(l), Tilt::Plus));
  }
}
BENCHMARK(BM_LargestTiltShallow);

void BM_FormingDepth(benchmark::State& state) {
  const Geometry g = pegs();
  double theta = 0.004;
  for (auto _ : state) {
    benchmark::DoNotOptimize(forming_depth(g, kHoles, bench::opaque(theta)));
  }
}
BENCHMARK(BM_FormingDepth);

// What `dualpeg states --depth-range 0.5:20 --samples 10000` computes.
void BM_SweepDepths(benchmark::State& state) {
  const Geometry g = pegs();
  for (auto _ : state) benchmark::DoNotOptimize(sweep_depths(g, kHoles, g.friction, 0.5, 20, 10000));
}
BENCHMARK(BM_SweepDepths)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
