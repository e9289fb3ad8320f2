// Tolerance studies with a compliance (tolerance_insertion.hpp): the
// deterministic limit equals insertion.hpp's insert() on the same inputs (the
// problem built by hand here, not by the code under test), shards and threads
// give the tally of one run bit for bit, and every sample is counted — a
// solver failure included.
#include <catch2/catch.hpp>
#include <functional>
#include <vector>

#include "dualpeg/insertion.hpp"
#include "dualpeg/tolerance.hpp"
#include "dualpeg/tolerance_insertion.hpp"

using namespace dualpeg;

namespace {

// docs/insertion.md "Inserting with a compliance": the default two-point-inner parts
// (10 mm pegs on a 30 mm pitch, holes 30.02 apart, 10.05 mm holes, μ = 0.2),
// 0.5 mm chamfers, a wrist of Kx = 10, Kθ = 10⁴ at Lc, pushed 12 deep.
struct Case {
  double kx, ktheta, lc, eps0, theta0;
};

Study fixed_study(const Case& c) {
  Study st;
  const auto fixed = [&](Input i, double v) { st.input(i) = Distribution::fixed(v); };
  fixed(Input::Sp, 30.0);
  fixed(Input::Sh, 30.02);
  fixed(Input::R1Peg, 5.0);
  fixed(Input::R2Peg, 5.0);
  fixed(Input::R1Hole, 5.025);
  fixed(Input::R2Hole, 5.025);
  fixed(Input::Mu, 0.2);
  fixed(Input::Eps0, c.eps0);
  fixed(Input::Theta0, c.theta0);
  fixed(Input::Depth, 12.0);
  fixed(Input::WrenchX, 0.0);
  fixed(Input::WrenchY, 0.0);
  st.capture = 0.5;
  StudyCompliance sc;
  sc.kx = c.kx;
  sc.ktheta = c.ktheta;
  sc.lc = c.lc;
  sc.chamfer_width = 0.5;
  sc.steps = 40;
  sc.force_max = 2.0;
  sc.force_bins = 20;
  st.compliance = sc;
  return st;
}

// The same insertion as `dualpeg insert --D 10.05 --chamfer 0.5 --compliance
// KX,KTHETA,LC --error EPS0,THETA0 --depth-max 12 --steps 40`, written out.
InsertionResult insert_by_hand(const Case& c) {
  InsertionProblem p;
  p.friction.mu = 0.2;
  p.parts.r1 = p.parts.r2 = 5.0;
  p.parts.sp = 30.0;
  p.parts.sh = 30.02;
  p.holes = {5.025, 5.025};
  p.chamfer.width = 0.5;
  p.compliance = {c.kx, c.ktheta, c.lc};
  p.error = {c.eps0, c.theta0};
  p.depth_max = 12.0;
  p.steps = 40;
  return insert(p);
}

InsertionVerdict verdict_of(InsertionOutcome o) {
  switch (o) {
    case InsertionOutcome::Inserted: return InsertionVerdict::Inserted;
    case InsertionOutcome::Jammed: return InsertionVerdict::Jammed;
    case InsertionOutcome::Wedged: return InsertionVerdict::Wedged;
  }
  FAIL("unknown outcome");
  return InsertionVerdict::SolverFailed;
}

std::uint64_t count(const Tally& t, InsertionVerdict v) {
  return t.verdicts[static_cast<std::size_t>(index(v))];
}

}  // namespace

TEST_CASE("A study with a compliance and no spread gives dualpeg insert's answer with probability 1") {
  // Three cases of docs/insertion.md: inserted, wedged, jammed.
  const Case cases[] = {{10, 1e4, 50, 0.3, 0.002}, {10, 1e5, 1000, -10, 0.01}, {10, 1e4, 4000, -20, 0.005}};
  std::array<bool, kInsertionVerdicts> seen{};
  for (const Case& c : cases) {
    const InsertionResult expected = insert_by_hand(c);
    const Study st = fixed_study(c);
    const std::uint64_t n = 3;
    const Tally t = run(st, 7, 0, n, 2, {}, {}, insertion_model());
    const InsertionVerdict v = verdict_of(expected.outcome);
    seen[static_cast<std::size_t>(index(v))] = true;
    INFO("case eps0 " << c.eps0 << " theta0 " << c.theta0 << ": " << verdict_name(v));
    CHECK(count(t, v) == n);
    CHECK(t.forces == n);
    CHECK(t.peak_force_min == expected.peak_fz);
    CHECK(t.peak_force_max == expected.peak_fz);
    const Summary s = summarise(st, t);
    CHECK(s.verdicts[static_cast<std::size_t>(index(v))].probability == 1.0);
    // One sample in detail.
    const SampleInsertion one = insert_sample(st, draw(st, 7, 0));
    CHECK(one.verdict == v);
    CHECK(one.peak_force == expected.peak_fz);
    CHECK(one.depth == expected.depth);
  }
  // The cases are not all alike: inserted, wedged and jammed all occur.
  CHECK(seen[static_cast<std::size_t>(index(InsertionVerdict::Inserted))]);
  CHECK(seen[static_cast<std::size_t>(index(InsertionVerdict::Wedged))]);
  CHECK(seen[static_cast<std::size_t>(index(InsertionVerdict::Jammed))]);
}

TEST_CASE("A lateral error beyond chamfer + clearance does not enter the insertion") {
  // The tips land at eps0 + Lc·sin θ0 = 0.7 > 0.5 + 0.025 (insertion.hpp: validate).
  const Study st = fixed_study({10, 1e4, 0, 0.7, 0.0});
  const Tally t = run(st, 1, 0, 4, 1, {}, {}, insertion_model());
  CHECK(count(t, InsertionVerdict::DoesNotEnter) == 4);
  CHECK(t.forces == 0);
  CHECK(t.peak_force_over == 0);
}

TEST_CASE("Shards and threads with a compliance give the tally of one run bit for bit") {
  Study st = fixed_study({10, 1e4, 50, 0.0, 0.0});
  st.input(Input::Eps0) = Distribution::uniform(-0.6, 0.6);
  st.input(Input::Theta0) = Distribution::normal(0.0, 0.004);
  st.input(Input::Sh) = Distribution::band_normal(30.02, -0.01, 0.01, false);
  st.input(Input::Mu) = Distribution::uniform(0.1, 0.3);
  st.compliance->steps = 20;
  st.compliance->force_max = 0.5;  // some peaks above: the overflow count merges too
  const std::uint64_t N = 24;
  const Tally one = run(st, 3, 0, N, 1, {}, {}, insertion_model());
  std::uint64_t total = 0;
  int kinds = 0;
  for (auto c : one.verdicts) total += c, kinds += c > 0;
  CHECK(total == N);
  CHECK(kinds >= 2);
  CHECK(one.forces > 0);
  // The insertions run on every thread at once, Ipopt's solves taking turns
  // (ipopt_lock.hpp): any thread count gives the same tally (and, without the
  // lock, several threads crash in MUMPS).
  for (int threads : {2, 3, 4}) {
    INFO(threads << " threads");
    CHECK(run(st, 3, 0, N, threads, {}, {}, insertion_model()) == one);
  }
  Tally merged = Tally::of(st);
  for (std::uint64_t i = 3; i-- > 0;) {
    const IndexRange r = shard_range(N, i, 3);
    merged.merge(run(st, 3, r.first, r.end, 1, {}, {}, insertion_model()));
  }
  CHECK(merged == one);
  // Tally::check (what `tolerance merge` trusts a part with): the run passes,
  // each broken relation of the insertion counts is named.
  CHECK_NOTHROW(one.check(st));
  REQUIRE(one.peak_force_over > 0);
  REQUIRE(one.forces > one.peak_force_over);
  const auto inserted = static_cast<std::size_t>(index(InsertionVerdict::Inserted));
  const std::vector<std::pair<const char*, std::function<void(Tally&)>>> broken = {
      {"tally.verdicts", [&](Tally& t) { ++t.verdicts[inserted]; }},  // no longer the samples
      {"tally.forces", [](Tally& t) { ++t.forces; }},  // not inserted + jammed + wedged
      {"tally.peak_force:", [](Tally& t) { ++t.peak_force[0]; }},  // bins + above != forces
      {"tally.peak_force_over", [&](Tally& t) { t.peak_force_max = st.compliance->force_max; }  /* peaks above, none beyond */},
      {"tally.verdict_by_bin[8] (theta0)", [](Tally& t) { ++t.verdict_by_bin[8][0][0]; }},  // one verdict too many
  };
  for (const auto& [needle, breaks] : broken) {
    Tally t = one;
    breaks(t);
    INFO(needle);
    CHECK_THROWS_WITH(t.check(st), Catch::Contains(needle));
  }
}

TEST_CASE("Every sample is counted: solver failures are an outcome of their own") {
  Study st = fixed_study({10, 1e4, 50, 0.3, 0.002});
  st.input(Input::Eps0) = Distribution::uniform(0.0, 0.4);
  // An insertion model that fails on the samples whose ε0 is in the top
  // half of its range, and otherwise inserts with a force of 10·ε0.
  const InsertionModel flaky = [](const Study&, const SampleInputs& in) {
    SampleInsertion s;
    if (in[Input::Eps0] > 0.2) {
      s.verdict = InsertionVerdict::SolverFailed;
    } else {
      s.verdict = InsertionVerdict::Inserted;
      s.peak_force = 10 * in[Input::Eps0];
    }
    return s;
  };
  const std::uint64_t N = 2000;
  const Tally t = run(st, 5, 0, N, 2, {}, {}, flaky);
  std::uint64_t failed = 0;
  for (std::uint64_t i = 0; i < N; ++i) failed += draw(st, 5, i)[Input::Eps0] > 0.2;
  CHECK(failed > 0);
  CHECK(count(t, InsertionVerdict::SolverFailed) == failed);
  CHECK(count(t, InsertionVerdict::Inserted) == N - failed);
  // Peaks 10·ε0 ≤ 2 = force_max: all in the histogram, none above.
  std::uint64_t in_bins = 0;
  for (auto c : t.peak_force) in_bins += c;
  CHECK(in_bins == N - failed);
  CHECK(t.peak_force_over == 0);
  const Summary s = summarise(st, t);
  CHECK(s.verdicts[static_cast<std::size_t>(index(InsertionVerdict::SolverFailed))].count == failed);
  CHECK(s.insertion_failure.count == 0);
  // The sensitivity sees ε0 deciding the solver failures.
  REQUIRE(s.sensitivity.size() == 1);
  CHECK(s.sensitivity[0].by_verdict[static_cast<std::size_t>(index(InsertionVerdict::SolverFailed))] > 0.9);
  // Without a model a study with a compliance is refused.
  CHECK_THROWS_WITH(run(st, 5, 0, 10), Catch::Contains("compliance"));
}

TEST_CASE("The [compliance] fields are validated, naming the field") {
  const auto refused = [](auto change, const std::string& needle) {
    Study st = fixed_study({10, 1e4, 50, 0.3, 0.002});
    change(*st.compliance, st);
    CHECK_THROWS_WITH(validate(st), Catch::Contains(needle));
  };
  refused([](StudyCompliance& c, Study&) { c.kx = 0; }, "compliance.kx: must be a finite number > 0");
  refused([](StudyCompliance& c, Study&) { c.ktheta = -1; }, "compliance.ktheta");
  refused([](StudyCompliance& c, Study&) { c.lc = -1; }, "compliance.lc");
  refused([](StudyCompliance& c, Study&) { c.chamfer_width = -0.1; }, "compliance.chamfer");
  refused([](StudyCompliance& c, Study&) { c.chamfer_width = 10; }, "compliance.chamfer: width 10 leaves no wall");
  refused([](StudyCompliance& c, Study&) { c.steps = 0; }, "compliance.steps");
  refused([](StudyCompliance& c, Study&) { c.force_max = 0; }, "compliance.force_max");
  refused([](StudyCompliance& c, Study&) { c.force_bins = 0; }, "compliance.force_bins");
  refused([](StudyCompliance&, Study& st) { st.input(Input::Theta0) = Distribution::normal(0, 0.05); },
          "theta0: the tilt can reach");
}
