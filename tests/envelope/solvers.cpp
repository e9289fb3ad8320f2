// Both solvers against the two references that use no optimiser: the grid
// (exact when μ is fixed: its corners are on the grid) and the structure
// reference (t-vertices × {μ ends, μ*}), on random geometries and ranges.
#include <catch2/catch.hpp>
#include <fmt/format.h>

#include "dualpeg/errors.hpp"
#include "helpers.hpp"

using namespace dualpeg;

namespace {

constexpr double kTol = 1e-8;

void check_against(const Envelope& e, const Envelope& ref, double tol) {
  REQUIRE(e.samples.size() == ref.samples.size());
  for (std::size_t i = 0; i < e.samples.size(); ++i) {
    const auto &s = e.samples[i], &r = ref.samples[i];
    CHECK(s.x == r.x);
    CHECK(std::abs(s.upper_min.value - r.upper_min.value) <= tol);
    CHECK(std::abs(s.upper_max.value - r.upper_max.value) <= tol);
    CHECK(std::abs(s.lower_guard.value - r.lower_guard.value) <= tol);
  }
}

// The solver's answer is attained: the lib's line at the reported arguments.
void check_arguments(const EnvelopeProblem& p, const Envelope& e) {
  for (std::size_t i = 0; i < e.samples.size(); i += 7) {
    const auto& s = e.samples[i];
    for (const auto* ex : {&s.upper_min, &s.upper_max}) {
      Geometry g = p.geometry();
      g.friction.mu = ex->at.mu;
      const double y = mode_line(p.mode(), Tilt::Plus, g, {ex->at.k, p.uses_q() ? ex->at.q : 1.0}).at(s.x);
      CHECK(std::abs(y - ex->value) <= 1e-9 * (1 + std::abs(y)));
      CHECK(ex->at.k >= p.box().k.lo);
      CHECK(ex->at.k <= p.box().k.hi);
      CHECK(ex->at.mu >= p.mu_lo());
      CHECK(ex->at.mu <= p.mu_hi());
    }
  }
}

}  // namespace

TEST_CASE("optimiser envelopes equal the references on random geometries and ranges") {
  std::mt19937 rng(2024);
  int cases = 0;
  for (int trial = 0; trial < 48; ++trial) {
    const Mode m = envtest::kRatioModes[trial % 3];
    const bool vary_mu = trial % 2 == 1;
    const Geometry g = envtest::random_geometry(rng, m != Mode::FourPoint);
    const ParameterBox box = envtest::random_box(rng, m, g, vary_mu);
    INFO(fmt::format("{} mu={} l={} r1={} r2={} sp={} k=[{},{}] q=[{},{}] mu range {}",
                     mode_name(m), g.friction.mu, g.l, g.r1, g.r2, g.sp, box.k.lo, box.k.hi,
                     box.q ? box.q->lo : -1, box.q ? box.q->hi : -1, vary_mu));
    const EnvelopeProblem p(m, g, box);
    const int samples = 41;
    const Envelope structure = reference_envelope(p, samples, Reference::Structure);
    const Envelope grid = reference_envelope(p, samples, Reference::Grid, vary_mu ? 41 : 9);
    if (!vary_mu) check_against(grid, structure, 1e-12);  // two references agree exactly
    for (Solver s : {Solver::NLopt, Solver::Ipopt}) {
      INFO(solver_name(s));
      const Envelope e = compute_envelope(p, samples, envtest::opts(s));
      check_against(e, structure, kTol);
      if (!vary_mu) {
        check_against(e, grid, kTol);
      } else {
        // μ interior: the optimiser is never worse than any grid point.
        for (std::size_t i = 0; i < e.samples.size(); ++i) {
          CHECK(e.samples[i].upper_min.value <= grid.samples[i].upper_min.value + 1e-12);
          CHECK(e.samples[i].upper_max.value >= grid.samples[i].upper_max.value - 1e-12);
        }
      }
      check_arguments(p, e);
      ++cases;
    }
  }
  CHECK(cases == 96);
}

TEST_CASE("NLopt's MLSL-LDS global stage gives the same envelope") {
  const Geometry g = default_geometry(Mode::FourPoint);
  const EnvelopeProblem p(Mode::FourPoint, g,
                          envtest::box({0.2, 5}, Range{0.5, 2}, Range{0.15, 0.3}));
  const Envelope ref = reference_envelope(p, 31, Reference::Structure);
  const Envelope e =
      compute_envelope(p, 31, envtest::opts(Solver::NLopt, 200, NloptGlobal::MlslLds));
  check_against(e, ref, kTol);
}

TEST_CASE("degenerate ranges: lo = hi, hi = inf, lo = hi = inf") {
  const Geometry g = default_geometry(Mode::ThreePointOuter);
  for (Range k : {Range{1, 1}, Range{0, envtest::kInf}, Range{envtest::kInf, envtest::kInf},
                  Range{0, 0}}) {
    const EnvelopeProblem p(Mode::ThreePointOuter, g, envtest::box(k));
    const Envelope ref = reference_envelope(p, 21, Reference::Grid);
    for (Solver s : {Solver::NLopt, Solver::Ipopt}) {
      const Envelope e = compute_envelope(p, 21, envtest::opts(s));
      check_against(e, ref, kTol);
    }
    if (k.degenerate()) {
      // One line: min = max = the lib's line at that k.
      const SlidingLine line = mode_line(Mode::ThreePointOuter, Tilt::Plus, g, {k.lo, 1});
      for (const auto& s : ref.samples) {
        CHECK(s.upper_min.value == Approx(line.at(s.x)).margin(1e-12));
        CHECK(s.upper_max.value == Approx(line.at(s.x)).margin(1e-12));
      }
    }
  }
  // Hand derivation (paper-reading.md, eq. 15): the line at k = ∞ is
  // Y = −μ(Sp/(2r) + λ + 1)X + λ; it bounds the fan from below for X > −1/μ.
  const EnvelopeProblem p(Mode::ThreePointOuter, g, envtest::box({0, envtest::kInf}));
  const Envelope e = compute_envelope(p, 11, envtest::opts(Solver::Ipopt));
  const double r = g.r(), lambda = g.l / (2 * r * g.friction.mu);
  for (const auto& s : e.samples) {
    CHECK(s.upper_min.value ==
          Approx(-g.friction.mu * (g.sp / (2 * r) + lambda + 1) * s.x + lambda).margin(1e-9));
    // k = 0: Y = −μ(λ + 1)X + Sp/(2r) + λ.
    CHECK(s.upper_max.value == Approx(-g.friction.mu * (lambda + 1) * s.x + g.sp / (2 * r) + lambda).margin(1e-9));
    if (s.x > -e.x_limit) CHECK(std::isinf(s.upper_min.at.k));
  }
}

TEST_CASE("a solver that fails to converge is an error, never a number") {
  const Geometry g = default_geometry(Mode::ThreePointInner);
  const EnvelopeProblem p(Mode::ThreePointInner, g, envtest::box({0.1, 10}, {}, Range{0.1, 0.4}));
  CHECK_THROWS_AS(compute_envelope(p, 11, envtest::opts(Solver::Ipopt, 0)),
                  SolverError);
  CHECK_THROWS_AS(compute_envelope(p, 11, envtest::opts(Solver::Ipopt, 1)),
                  SolverError);
  CHECK_THROWS_AS(compute_envelope(p, 11, envtest::opts(Solver::NLopt, 1)),
                  SolverError);
  CHECK_THROWS_AS(compute_envelope(p, 11, envtest::opts(Solver::NLopt, -1)),
                  InputError);
}
