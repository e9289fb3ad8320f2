// The model's hot paths: the paper's closed-form line against the numeric
// equilibrium model per mode, classification of one wrench, and how the model's
// cost grows with the number of contacts.
#include <benchmark/benchmark.h>
#include <random>

#include "dualpeg/diagram.hpp"
#include "dualpeg/paper.hpp"

using namespace dualpeg;

namespace {

// Per mode: the printed closed form (eq. 7, 11, 15, 19, 23) for one (k, q).
void closed_form_line(benchmark::State& state) {
  const Mode m = kAllModes[static_cast<std::size_t>(state.range(0))];
  const Geometry g = default_geometry(m);
  double k = 0.5;
  for (auto _ : state) {
    k = k < 8 ? k * 1.01 : 0.5;  // vary k so nothing is hoisted
    benchmark::DoNotOptimize(paper::printed_line(m, g, {k, 2.0}));
  }
  state.SetLabel(std::string(mode_name(m)));
}

// Per mode: build the equilibrium system from placed contacts and solve its
// sliding line (cross product, valid range, jam side).
void model_line(benchmark::State& state) {
  const Mode m = kAllModes[static_cast<std::size_t>(state.range(0))];
  const Geometry g = default_geometry(m);
  const auto placed = place(mode_contacts(m, Tilt::Plus), g);
  double k = 0.5;
  for (auto _ : state) {
    k = k < 8 ? k * 1.01 : 0.5;
    const EquilibriumSystem sys(placed, g.friction.mu, {k, 2.0});
    benchmark::DoNotOptimize(sys.sliding_line(g.r()));
  }
  state.SetLabel(std::string(mode_name(m)));
}

// The whole public route, geometry to line (places the contacts each time).
void mode_line_from_geometry(benchmark::State& state) {
  const Mode m = kAllModes[static_cast<std::size_t>(state.range(0))];
  const Geometry g = default_geometry(m);
  for (auto _ : state) benchmark::DoNotOptimize(mode_line(m, Tilt::Plus, g, {1.5, 2.0}));
  state.SetLabel(std::string(mode_name(m)));
}

// One wrench against a precomputed region (the force-control loop's call).
void classify_wrench(benchmark::State& state) {
  const Mode m = kAllModes[static_cast<std::size_t>(state.range(0))];
  const Geometry g = default_geometry(m);
  const Region region = jamming_region(m, g);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Eigen::Vector3d> wrenches(1024);
  for (auto& w : wrenches) w = {50 * u(rng), 10 + 5 * u(rng), 300 * u(rng)};
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(classify(region, g.r(), wrenches[i++ & 1023]));
  }
  state.SetLabel(std::string(mode_name(m)));
}

// Model cost against the number of contacts: n contacts split into two tied
// groups alternating sides (a generated contact set, e.g. many pegs).
void model_contacts(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::vector<PlacedContact> cs;
  for (int i = 0; i < n; ++i) {
    const bool left = i % 2 == 0;
    const int base = left ? 0 : 1;
    cs.push_back({{(left ? -1.0 : 1.0) * (5 + i), left ? -5.0 : 0.0}, left ? 1.0 : -1.0,
                  i < 2 ? Ratio::None : (left ? Ratio::K : Ratio::Q), i < 2 ? -1 : base});
  }
  for (auto _ : state) {
    const EquilibriumSystem sys(cs, 0.2, {1.5, 0.5});
    benchmark::DoNotOptimize(sys.sliding_line(5.0));
  }
  state.SetComplexityN(n);
}

}  // namespace

BENCHMARK(closed_form_line)->DenseRange(1, 5);
BENCHMARK(model_line)->DenseRange(1, 5);
BENCHMARK(mode_line_from_geometry)->DenseRange(1, 5);
BENCHMARK(classify_wrench)->DenseRange(0, 5);
BENCHMARK(model_contacts)->RangeMultiplier(2)->Range(2, 64)->Complexity(benchmark::oN);
BENCHMARK_MAIN();
