// The paper check: the whole symbolic part of `dualpeg verify` (read the
// derivation files, judge every step with GiNaC) and the numeric cross-check
// of the closed forms on 10^6 random geometries with 1 and 2 threads.
// The cold, first-call time of the symbolic check (what a user waits for) is
// taken by symbolic_check.cpp, one process per run; here it runs warm.
#include <benchmark/benchmark.h>

#include <fstream>
#include <sstream>

#include "dualpeg/verify/checker.hpp"
#include "dualpeg/verify/coverage.hpp"
#include "dualpeg/verify/latex.hpp"
#include "dualpeg/verify/numeric.hpp"
#include "dualpeg/verify/paper.hpp"

using namespace dualpeg;

namespace {

const std::string kDir = std::string(DUALPEG_DATA_DIR) + "/derivations";

void symbolic_load_and_check(benchmark::State& state) {
  std::size_t steps = 0;
  for (auto _ : state) {
    const auto files = verify::load_derivations(kDir);
    steps = verify::check(files).steps.size();
  }
  state.counters["steps"] = static_cast<double>(steps);
}

void symbolic_check_only(benchmark::State& state) {
  const auto files = verify::load_derivations(kDir);
  for (auto _ : state) benchmark::DoNotOptimize(verify::check(files).steps.data());
}

// The print against its transcription: every step's LaTeX read and compared.
void latex_transcriptions(benchmark::State& state) {
  const auto files = verify::load_derivations(kDir);
  verify::CheckReport rep = verify::check(files);
  for (auto _ : state) {
    verify::check_transcriptions(files, rep);
    benchmark::DoNotOptimize(rep.steps.data());
  }
  state.counters["agree"] = rep.latex().agree;
}

// Coverage: the paper's display equations matched to the steps (the copy in
// ../shared/paper/, as the tests use; skipped when absent).
void paper_coverage(benchmark::State& state) {
  // ../shared/paper beside the checkout (main) or beside the worktree folder.
  std::ifstream in;
  for (const char* up : {"/../shared", "/../../shared"}) {
    in.open(std::string(DUALPEG_DATA_DIR) + up + "/paper/000_21d8f96ea123ff6d.txt");
    if (in) break;
  }
  if (!in) {
    state.SkipWithError("paper text not found");
    return;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  const auto d = verify::load_derivation_folder(kDir);
  int covered = 0;
  for (auto _ : state) {
    const auto eqs = verify::display_equations(ss.str(), "paper");
    covered = verify::coverage(eqs, d.files, d.paper.not_checked, verify::inline_math(ss.str())).covered;
  }
  state.counters["covered"] = covered;
}

// Arg: threads. 10^6 geometries per section, as `dualpeg verify --samples 1000000`.
void numeric_cross_check(benchmark::State& state) {
  const auto files = verify::load_derivations(kDir);
  const auto rep = verify::check(files);
  const int threads = static_cast<int>(state.range(0));
  std::size_t forms = 0;
  for (auto _ : state)
    forms = verify::cross_check(files, rep, 1000000, verify::kCrossCheckSeed, threads).size();
  state.counters["closed_forms"] = static_cast<double>(forms);
  state.counters["threads"] = threads;
}

}  // namespace

BENCHMARK(symbolic_load_and_check)->Unit(benchmark::kMillisecond);
BENCHMARK(symbolic_check_only)->Unit(benchmark::kMillisecond);
BENCHMARK(latex_transcriptions)->Unit(benchmark::kMillisecond);
BENCHMARK(paper_coverage)->Unit(benchmark::kMillisecond);
BENCHMARK(numeric_cross_check)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(1)
    ->UseRealTime();
BENCHMARK_MAIN();
