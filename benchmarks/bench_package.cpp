// Classifying many wrenches against one region: lib's Classifier (classifier.hpp,
// what the Python module's classify() loops over) next to the scalar classify()
// of diagram.hpp on the same wrenches (bench_model.cpp's distribution), and the
// sensor transform of one 6-axis sample (sensor.hpp).
#include <benchmark/benchmark.h>
#include <random>

#include "dualpeg/classifier.hpp"
#include "dualpeg/sensor.hpp"

using namespace dualpeg;

namespace {

std::vector<double> wrenches(std::size_t n) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> w(3 * n);
  for (std::size_t i = 0; i < n; ++i) w[3 * i] = 50 * u(rng), w[3 * i + 1] = 10 + 5 * u(rng), w[3 * i + 2] = 300 * u(rng);
  return w;
}

// Per wrench, in batches of 4096 (status, X, Y, margin written to arrays).
void classifier_batch(benchmark::State& state) {
  const Mode m = kAllModes[static_cast<std::size_t>(state.range(0))];
  const Geometry g = default_geometry(m);
  const Classifier judge(jamming_region(m, g), g.r());
  constexpr std::size_t n = 4096;
  const auto w = wrenches(n);
  std::vector<double> x(n), y(n), margin(n);
  std::vector<std::int8_t> status(n);
  for (auto _ : state) {
    judge.classify_all(n, w.data(), status.data(), x.data(), y.data(), margin.data());
    benchmark::DoNotOptimize(margin.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * n));
  state.SetLabel(std::string(mode_name(m)));
}

void sensor_sample(benchmark::State& state) {
  SensorModel model;
  model.pose.x_axis = SensorAxis::MinusY;
  model.pose.rotation = 0.3;
  model.pose.origin = {0, 0, -120};
  model.torque_scale = 1000;
  model.gravity.mass = 0.65;
  const SensorTransform to_o(model);
  SensorSample s;
  s << 0.8, -1.6, 7.1, 0.2, -0.001, 0.004;
  for (auto _ : state) {
    s(2) += 1e-9;
    benchmark::DoNotOptimize(to_o(s));
  }
}

}  // namespace

BENCHMARK(classifier_batch)->DenseRange(0, 5);
BENCHMARK(sensor_sample);
BENCHMARK_MAIN();
