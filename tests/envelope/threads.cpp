// Ipopt from several threads at once (issue 22, "Threads"): the envelope, the
// design and the insertion each run Ipopt, whose linear solver (sequential
// MUMPS) is not thread-safe; with their solves serialised
// (lib/src/ipopt_lock.hpp) four threads at once neither crash nor change an
// answer: each equals the same call made alone.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <numbers>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "dualpeg/design.hpp"
#include "dualpeg/envelope.hpp"
#include "dualpeg/insertion.hpp"
#include "../common/worked_insertion.hpp"

using namespace dualpeg;

namespace {

// Every number of an envelope, in order (the wall time left out; q, NaN
// without a q range, as -1 so that == compares it).
std::vector<double> numbers_of(const Envelope& e) {
  std::vector<double> v{e.x_limit, static_cast<double>(e.stats.iterations)};
  for (const auto& s : e.samples)
    for (const Extremum* x : {&s.upper_min, &s.upper_max, &s.lower_guard})
      v.insert(v.end(), {s.x, x->value, x->at.k, std::isnan(x->at.q) ? -1 : x->at.q, x->at.mu});
  return v;
}

std::vector<double> numbers_of(const InsertionResult& r) {
  std::vector<double> v{static_cast<double>(r.outcome), r.depth, r.peak_fz};
  for (const auto& s : r.steps) v.insert(v.end(), {s.pose.x0, s.pose.theta, s.pose.l, s.wrench.x(), s.wrench.y(), s.wrench.z()});
  return v;
}

std::vector<double> numbers_of(const DesignResult& d) {
  return {d.compliance.kx, d.compliance.ktheta, d.compliance.lc, d.corners.peak_fz,
          d.corners.margin, d.check.margin, static_cast<double>(d.evaluations)};
}

// The worked example (docs/insertion.md), pushed 12 deep (Ipopt is insert's default stage 1).
InsertionProblem worked_example() {
  InsertionProblem p = test::worked_insertion();
    p.steps = 400;
  return p;
}
}  // namespace

TEST_CASE("Envelopes and a design and an insertion by Ipopt on four threads at once give the answers of each alone") {
  const EnvelopeProblem four(Mode::FourPoint, default_geometry(Mode::FourPoint),
                             {.k = {0.2, 5}, .q = Range{0.5, 2}, .mu = Range{0.15, 0.3}});
  const EnvelopeProblem outer(Mode::ThreePointOuter, default_geometry(Mode::ThreePointOuter),
                              {.k = {0.5, 3}, .q = std::nullopt, .mu = Range{0.1, 0.3}});
  const EnvelopeOptions ipopt{.solver = Solver::Ipopt};
  const std::vector<std::function<std::vector<double>()>> calls = {
      [&] { return numbers_of(compute_envelope(four, 201, ipopt)); },
      [&] { return numbers_of(compute_envelope(outer, 401, ipopt)); },
      [] { return numbers_of(insert(worked_example())); },
      [] { return numbers_of(design(test::small_design(), DesignSolver::Ipopt)); },
  };
  std::vector<std::vector<double>> alone, together(calls.size());
  for (const auto& call : calls) alone.push_back(call());
  std::vector<std::string> errors(calls.size());
  {
    std::vector<std::jthread> pool;
    for (std::size_t i = 0; i < calls.size(); ++i)
      pool.emplace_back([&, i] {
        try {
          for (int round = 0; round < 2; ++round) together[i] = calls[i]();
        } catch (const std::exception& e) {
          errors[i] = e.what();
        }
      });
  }
  for (std::size_t i = 0; i < calls.size(); ++i) {
    INFO("call " << i << ": " << errors[i]);
    CHECK(errors[i].empty());
    CHECK(together[i] == alone[i]);  // bit for bit
  }
}
