// Envelopes of 1001 X samples per mode: the optimiser-free references and every
// solver, with the accuracy against the exact structure reference as counters
// (max_dev: the largest |difference| of the three extremum curves); and how the
// envelope's cost grows with the number of samples.
//
// Case per mode: the default geometry (geometries/*.toml), k ∈ [0.2, ∞],
// μ ∈ [0.15, 0.3] and, for four-point, q ∈ [0.5, 2]: two or three free
// coordinates with interior optima in μ (the harder case of README's table).
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <cmath>
#include <map>

#include "dualpeg/envelope.hpp"

using namespace dualpeg;

namespace {

constexpr std::array<Mode, 3> kRatioModes = {Mode::ThreePointOuter, Mode::ThreePointInner,
                                             Mode::FourPoint};

EnvelopeProblem problem(Mode m) {
  ParameterBox box;
  box.k = {0.2, INFINITY};
  box.mu = Range{0.15, 0.3};
  if (m == Mode::FourPoint) box.q = Range{0.5, 2};
  return EnvelopeProblem(m, default_geometry(m), box);
}

// The exact reference of a mode at n samples, computed once.
const Envelope& exact(Mode m, int n) {
  static std::map<std::pair<int, int>, Envelope> cache;
  const auto key = std::pair{static_cast<int>(m), n};
  auto it = cache.find(key);
  if (it == cache.end())
    it = cache.emplace(key, reference_envelope(problem(m), n, Reference::Structure)).first;
  return it->second;
}

// The solver variants, by benchmark argument.
struct Variant {
  const char* name;
  EnvelopeOptions options;
};
const std::array<Variant, 5> kVariants = {{
    {"nlopt SLSQP + DIRECT-L", {.solver = Solver::NLopt, .nlopt_global = NloptGlobal::DirectL}},
    {"nlopt SLSQP + MLSL-LDS", {.solver = Solver::NLopt, .nlopt_global = NloptGlobal::MlslLds}},
    {"nlopt CCSAQ + DIRECT-L",
     {.solver = Solver::NLopt, .nlopt_local = NloptLocalSolver::Ccsaq}},
    {"nlopt L-BFGS + DIRECT-L",
     {.solver = Solver::NLopt, .nlopt_local = NloptLocalSolver::Lbfgs}},
    {"ipopt (MUMPS, exact Hessian)", {.solver = Solver::Ipopt}},
}};

void label(benchmark::State& state, Mode m, const char* what) {
  state.SetLabel(fmt::format("{}, {}", mode_name(m), what));
}

// Args: mode index (0..2), variant index.
void envelope_solver(benchmark::State& state) {
  const Mode m = kRatioModes[static_cast<std::size_t>(state.range(0))];
  const Variant& v = kVariants[static_cast<std::size_t>(state.range(1))];
  const EnvelopeProblem p = problem(m);
  Envelope e;
  try {
    for (auto _ : state) {
      e = compute_envelope(p, 1001, v.options);
      benchmark::DoNotOptimize(e.samples.data());
    }
  } catch (const std::exception& ex) {
    state.SkipWithError(ex.what());
    return;
  }
  state.counters["max_dev"] = max_deviation(e, exact(m, 1001));
  state.counters["evaluations"] = static_cast<double>(e.stats.evaluations);
  state.counters["local_solves"] = e.stats.local_solves;
  label(state, m, v.name);
}

// Args: mode index, reference (0: structure, 1: grid with ~20000 points per X).
void envelope_reference(benchmark::State& state) {
  const Mode m = kRatioModes[static_cast<std::size_t>(state.range(0))];
  const Reference kind = state.range(1) == 0 ? Reference::Structure : Reference::Grid;
  const EnvelopeProblem p = problem(m);
  Envelope e;
  for (auto _ : state) {
    e = reference_envelope(p, 1001, kind);
    benchmark::DoNotOptimize(e.samples.data());
  }
  state.counters["max_dev"] = max_deviation(e, exact(m, 1001));
  label(state, m, kind == Reference::Structure ? "reference: structure" : "reference: grid");
}

// Cost against the number of samples (three-point outer, arg: samples).
void envelope_samples(benchmark::State& state, Solver solver) {
  const int n = static_cast<int>(state.range(0));
  const EnvelopeProblem p = problem(Mode::ThreePointOuter);
  EnvelopeOptions o;
  o.solver = solver;
  for (auto _ : state) benchmark::DoNotOptimize(compute_envelope(p, n, o).samples.data());
  state.SetComplexityN(n);
  state.SetLabel(solver == Solver::Ipopt ? "ipopt" : "nlopt SLSQP + DIRECT-L");
}
void envelope_samples_nlopt(benchmark::State& state) { envelope_samples(state, Solver::NLopt); }
void envelope_samples_ipopt(benchmark::State& state) { envelope_samples(state, Solver::Ipopt); }

void samples_args(benchmark::internal::Benchmark* b) {
  for (int n : {101, 201, 401, 1001, 2001, 4001}) b->Arg(n);
}

}  // namespace

BENCHMARK(envelope_reference)->ArgsProduct({{0, 1, 2}, {0}})->Unit(benchmark::kMillisecond);
BENCHMARK(envelope_reference)->ArgsProduct({{0, 1, 2}, {1}})->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK(envelope_solver)->ArgsProduct({{0, 1, 2}, {0, 1, 2, 3, 4}})->Unit(benchmark::kMillisecond);
BENCHMARK(envelope_samples_nlopt)->Apply(samples_args)->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oN);
BENCHMARK(envelope_samples_ipopt)->Apply(samples_args)->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oN)->Iterations(2);
BENCHMARK_MAIN();
