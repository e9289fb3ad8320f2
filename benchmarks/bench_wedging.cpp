// The wedging test (wedging.hpp): the two-contact closed form, the LP decision
// alone (no heap) and the full test with witness and reason, for 2, 4 and 8
// contacts. Each benchmark cycles through 64 fixed random contact sets (about
// half of them wedge) so that no single answer is hoisted.
#include <benchmark/benchmark.h>
#include <cmath>
#include <random>
#include <vector>

#include "dualpeg/wedging.hpp"

using namespace dualpeg;

namespace {

std::vector<std::vector<FrictionContact>> pool(std::size_t contacts) {
  std::mt19937_64 rng(42 + contacts);
  std::uniform_real_distribution<double> pos(-20, 20), ang(-M_PI, M_PI), mu(0.1, 0.6);
  std::vector<std::vector<FrictionContact>> sets(64);
  for (auto& s : sets) {
    for (std::size_t i = 0; i < contacts; ++i) {
      const double a = ang(rng);
      s.push_back({"c", {pos(rng), pos(rng)}, {std::cos(a), std::sin(a)}, mu(rng)});
    }
    if (contacts == 2) {  // random pairs hardly ever wedge: aim the normals along the segment
      const Eigen::Vector2d u = (s[1].p - s[0].p).normalized();
      const double base = std::atan2(u.y(), u.x()), jitter = 0.4 * (ang(rng) / M_PI);
      s[0].n = {std::cos(base + jitter), std::sin(base + jitter)};
      s[1].n = {std::cos(base + M_PI - jitter), std::sin(base + M_PI - jitter)};
    }
  }
  return sets;
}

void closed_form_two_contacts(benchmark::State& state) {
  const auto sets = pool(2);
  std::size_t i = 0, yes = 0;
  for (auto _ : state) {
    const auto& s = sets[i++ & 63];
    const bool w = two_contact_wedging(s[0], s[1]);
    yes += w;
    benchmark::DoNotOptimize(w);
  }
  state.counters["wedging_share"] = static_cast<double>(yes) / static_cast<double>(i);
}

void lp_decision(benchmark::State& state) {
  const auto sets = pool(static_cast<std::size_t>(state.range(0)));
  std::size_t i = 0, yes = 0;
  for (auto _ : state) {
    const bool w = wedging_possible(sets[i++ & 63]);
    yes += w;
    benchmark::DoNotOptimize(w);
  }
  state.counters["wedging_share"] = static_cast<double>(yes) / static_cast<double>(i);
}

void lp_with_witness(benchmark::State& state) {
  const auto sets = pool(static_cast<std::size_t>(state.range(0)));
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(wedging_test(sets[i++ & 63]));
}

// A paper mode's small-angle contacts built from the geometry, then the test.
void paper_mode(benchmark::State& state) {
  const Geometry g = default_geometry(Mode::FourPoint);
  for (auto _ : state)
    benchmark::DoNotOptimize(wedging_test(mode_friction_contacts(Mode::FourPoint, Tilt::Plus, g)));
}

}  // namespace

BENCHMARK(closed_form_two_contacts);
BENCHMARK(lp_decision)->Arg(2)->Arg(4)->Arg(8);
BENCHMARK(lp_with_witness)->Arg(2)->Arg(4)->Arg(8);
BENCHMARK(paper_mode);
BENCHMARK_MAIN();
