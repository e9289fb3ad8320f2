// Benchmarks of a row of pegs (issue 23, row.hpp): the state at one pose and
// the largest tilt at one depth for N = 1, 2, 4, 8 pegs. Targets (the issue):
// ≤ 200 ns and ≤ 5 µs at N = 8 (benchmarks/results/rows.md). The two-peg
// code's figures for the same parts are bench_states' BM_StateAtPose and
// BM_LargestTilt. A tolerance study of four pins (tolerance_rows.hpp,
// geometry only): samples per second on 1 and 2 threads, target ≥ 10^6/s on 2,
// with one sample's draw and evaluation apart. The largest tilt's certified
// steps alone (the direct search's fallback and reference) beside it. The chamfered sites' gaps and
// branches at one pose (row_chamfer.hpp) for N = 2, 4, 8, beside the pair's
// (chamfer.hpp).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <numbers>
#include <string>

#include "opaque.hpp"

#include "dualpeg/row.hpp"
#include "dualpeg/row_chamfer.hpp"
#include "dualpeg/tolerance_rows.hpp"

namespace {

using namespace dualpeg;

// N pins of radius 5 on a 30 mm pitch in 10.05 mm holes (bench_states' pegs
// and holes), the outermost holes 0.02 mm closer than their pins (for two,
// bench_states' two-point-outer default Sh = Sp − 0.02), so the outermost
// pins bound the tilt.
Row pins(int n) {
  Row row;
  for (int i = 0; i < n; ++i) {
    const double x = 30.0 * (i - (n - 1) / 2.0);
    row.pegs.push_back({x, 5.0});
    row.holes.push_back({x * (1 - 0.02 / (30.0 * std::max(1, n - 1))), 5.025, {}});
  }
  return row;
}

// The touching sites at the pose where the largest tilt ends (contacts close).
void BM_RowStateAtPose(benchmark::State& state) {
  const Row row = pins(static_cast<int>(state.range(0)));
  const RowLargestTilt lt = largest_tilt(row, 5.0, Tilt::Plus);
  const Pose at{lt.x0, 5.0, lt.theta};
  for (auto _ : state) {
    const Pose pose{bench::opaque(at.x0), at.l, bench::opaque(at.theta)};
    benchmark::DoNotOptimize(touching_sites(row, pose));
  }
  state.counters["touching"] = static_cast<double>(touching_sites(row, at).size());
}
BENCHMARK(BM_RowStateAtPose)->Arg(1)->Arg(2)->Arg(4)->Arg(8);

// The largest tilt at l = 5 (a contact ends it), with validate(row).
void BM_RowLargestTilt(benchmark::State& state) {
  const Row row = pins(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(largest_tilt(row, bench::opaque(5.0), Tilt::Plus));
}
BENCHMARK(BM_RowLargestTilt)->Arg(1)->Arg(2)->Arg(4)->Arg(8);

// Shallow (l = 0.5): a tip corner leaves its hole first, the longest search.
void BM_RowLargestTiltShallow(benchmark::State& state) {
  const Row row = pins(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(largest_tilt(row, bench::opaque(0.5), Tilt::Plus));
}
BENCHMARK(BM_RowLargestTiltShallow)->Arg(1)->Arg(2)->Arg(4)->Arg(8);

// The certified steps alone (largest_tilt_stepped, the reference the direct
// search falls back on), without validate: at l = 5 and shallow.
void BM_RowLargestTiltStepped(benchmark::State& state) {
  const Row row = pins(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(largest_tilt_stepped(row, bench::opaque(5.0), Tilt::Plus));
}
BENCHMARK(BM_RowLargestTiltStepped)->Arg(1)->Arg(2)->Arg(4)->Arg(8);
void BM_RowLargestTiltSteppedShallow(benchmark::State& state) {
  const Row row = pins(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(largest_tilt_stepped(row, bench::opaque(0.5), Tilt::Plus));
}
BENCHMARK(BM_RowLargestTiltSteppedShallow)->Arg(1)->Arg(2)->Arg(4)->Arg(8);

// The state reached with its wedging decision (no witness): what a depth sweep
// computes per depth and tilt sign.
void BM_RowStateWedging(benchmark::State& state) {
  const Row row = pins(static_cast<int>(state.range(0)));
  const Friction mu{0.2};
  for (auto _ : state) {
    const double l = bench::opaque(5.0);
    const RowLargestTilt lt = largest_tilt(row, l, Tilt::Plus);
    benchmark::DoNotOptimize(state_wedging(row, mu, {lt.x0, l, lt.theta}, lt.active, false));
  }
}
BENCHMARK(BM_RowStateWedging)->Arg(1)->Arg(2)->Arg(4)->Arg(8);

// examples/tolerance/four-pins.toml, built here (the benchmarks link the model
// only, not the study file's reader): 18 inputs, 17 with spread.
RowStudy four_pins() {
  RowStudy st = row_study(4);
  for (int i = 0; i < 4; ++i) {
    const double x = 30.0 * (i - 1.5);
    st.inputs[st.peg_x(i)] = Distribution::band_normal(x, -0.006, 0.006, false);
    st.inputs[st.peg_r(i)] = Distribution::band_uniform(5.0, -0.0045, 0.0);
    st.inputs[st.hole_x(i)] = Distribution::band_normal(x, -0.006, 0.006, false);
    st.inputs[st.hole_R(i)] = Distribution::band_uniform(5.01, 0.0, 0.0075);
  }
  st.inputs[st.mu()] = Distribution::truncated_normal(0.15, 0.03, 0.05, 0.3);
  st.inputs[st.depth()] = Distribution::fixed(4.0);
  return st;
}

// A whole run of 2^16 samples on state.range(0) threads; items = samples.
void BM_RowToleranceRun(benchmark::State& state) {
  const RowStudy st = four_pins();
  const int threads = static_cast<int>(state.range(0));
  const std::uint64_t n = 1u << 16;
  std::uint64_t seed = 1;
  for (auto _ : state) benchmark::DoNotOptimize(run(st, seed++, 0, n, threads));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
}
BENCHMARK(BM_RowToleranceRun)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_RowToleranceDraw(benchmark::State& state) {
  const RowStudy st = four_pins();
  std::uint64_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(draw(st, 1, i++));
}
BENCHMARK(BM_RowToleranceDraw);

// One sample's parts judged: validate, then both tilt signs' largest tilt
// (largest_tilt_of_valid), state and wedging decision.
void BM_RowToleranceEvaluate(benchmark::State& state) {
  const RowStudy st = four_pins();
  std::vector<Row> rows(1024);
  std::vector<double> mu(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const RowSample in = draw(st, 1, i);
    sample_row(st, in, rows[i]);
    mu[i] = in.value[st.mu()];
  }
  std::size_t k = 0;
  for (auto _ : state) {
    const std::size_t i = k++ & 1023;
    benchmark::DoNotOptimize(evaluate(rows[i], Friction{mu[i]}, 4.0));
  }
  // The share of the 2048 largest tilts the direct search certifies (the
  // rest take the steps).
  int direct = 0;
  for (const Row& row : rows)
    for (Tilt t : {Tilt::Plus, Tilt::Minus}) direct += largest_tilt_direct(row, 4.0, t).has_value();
  state.counters["direct"] = direct / (2.0 * static_cast<double>(rows.size()));
}
BENCHMARK(BM_RowToleranceEvaluate);
// The pins with a 0.5 mm × 45° chamfer on every hole, at a pose in the
// chamfers: l = 0.3, θ = 0.002, x0 = 0.2 (the tips within h_c = 0.5 of the
// mouths: faces, walls, open mouths and mouth edges, by N).
Row chamfered_pins(int n) {
  Row row = pins(n);
  for (RowHole& h : row.holes) h.chamfer = {0.5, std::numbers::pi / 4};
  return row;
}
constexpr Pose kInChamfer{0.2, 0.3, 0.002};

// The 4N gaps on their natural branches (the kinds found once, outside the loop).
void BM_RowChamferedGaps(benchmark::State& state) {
  const Row row = chamfered_pins(static_cast<int>(state.range(0)));
  const RowChamfers ch(row);
  const auto kinds = natural_kinds(row, ch, kInChamfer);
  for (auto _ : state) {
    const Pose pose{bench::opaque(kInChamfer.x0), kInChamfer.l, bench::opaque(kInChamfer.theta)};
    benchmark::DoNotOptimize(chamfered_gaps(row, ch, pose, kinds));
  }
  for (int i = 0; i < 4 * row.size(); ++i) state.counters[std::string(chamfer_kind_name(kinds[i]))] += 1;
}
BENCHMARK(BM_RowChamferedGaps)->Arg(2)->Arg(4)->Arg(8);

// The 4N natural branches.
void BM_RowNaturalKinds(benchmark::State& state) {
  const Row row = chamfered_pins(static_cast<int>(state.range(0)));
  const RowChamfers ch(row);
  for (auto _ : state) {
    const Pose pose{bench::opaque(kInChamfer.x0), kInChamfer.l, bench::opaque(kInChamfer.theta)};
    benchmark::DoNotOptimize(natural_kinds(row, ch, pose));
  }
}
BENCHMARK(BM_RowNaturalKinds)->Arg(2)->Arg(4)->Arg(8);

// The pair's (chamfer.hpp) for the same two pins: Sp = 30, Sh = 29.98.
struct PairPins {
  Parts g{5.0, 5.0, 30.0, 29.98};
  Holes h{5.025, 5.025};
  Chamfer ch{0.5, std::numbers::pi / 4};
};
void BM_PairChamferedGaps(benchmark::State& state) {
  const PairPins p;
  const double hc = p.ch.height();
  const auto kinds = natural_kinds(p.g, p.h, p.ch, hc, kInChamfer);
  for (auto _ : state) {
    const Pose pose{bench::opaque(kInChamfer.x0), kInChamfer.l, bench::opaque(kInChamfer.theta)};
    benchmark::DoNotOptimize(chamfered_gaps(p.g, p.h, p.ch, hc, pose, kinds));
  }
}
BENCHMARK(BM_PairChamferedGaps);
void BM_PairNaturalKinds(benchmark::State& state) {
  const PairPins p;
  const double hc = p.ch.height();
  for (auto _ : state) {
    const Pose pose{bench::opaque(kInChamfer.x0), kInChamfer.l, bench::opaque(kInChamfer.theta)};
    benchmark::DoNotOptimize(natural_kinds(p.g, p.h, p.ch, hc, pose));
  }
}
BENCHMARK(BM_PairNaturalKinds);

}  // namespace

BENCHMARK_MAIN();
