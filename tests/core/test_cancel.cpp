// Cooperative cancellation (cancel.hpp): without a scope nothing happens; a
// check that says stop makes the next poll throw Cancelled; worker threads
// that join a scope stop on its flag and never call its check; and the long
// loops of lib (insertion steps, envelope samples, depth sweeps) poll it, so a
// stop asked at the first poll ends them (before, they ran to the end).
#include <catch2/catch.hpp>

#include "../common/worked_insertion.hpp"

#include <numbers>
#include <thread>

#include "dualpeg/cancel.hpp"
#include "dualpeg/envelope.hpp"
#include "dualpeg/insertion.hpp"
#include "dualpeg/state_wedging.hpp"

using namespace dualpeg;

TEST_CASE("poll_cancel: no-op without a scope, throws once the check says stop", "[cancel]") {
  REQUIRE_NOTHROW(poll_cancel());
  int calls = 0;
  {
    const CancelScope scope([&] { return ++calls >= 1; });
    REQUIRE_THROWS_AS(poll_cancel(), Cancelled);
    CHECK(calls == 1);
    REQUIRE_THROWS_AS(poll_cancel(), Cancelled);  // the stop is remembered ...
    CHECK(calls == 1);                             // ... without asking again
  }
  REQUIRE_NOTHROW(poll_cancel());  // the scope is gone with its check
  const CancelScope keep_going([] { return false; });
  REQUIRE_NOTHROW(poll_cancel());
}

TEST_CASE("a worker that joins a scope reads its flag, never its check", "[cancel]") {
  const auto owner = std::this_thread::get_id();
  bool checked_elsewhere = false;
  const CancelScope scope([&] {
    checked_elsewhere = checked_elsewhere || std::this_thread::get_id() != owner;
    return true;
  });
  CancelState* state = CancelScope::current();
  // Whether a worker joined to the scope is told to stop when it polls.
  const auto worker_stops = [&] {
    bool stopped = false;
    std::thread([&] {
      const CancelJoin join(state);
      try {
        poll_cancel();
      } catch (const Cancelled&) {
        stopped = true;
      }
    }).join();
    return stopped;
  };
  const bool worker_before = worker_stops();
  REQUIRE_THROWS_AS(poll_cancel(), Cancelled);  // the owner asks and stops
  const bool worker_after = worker_stops();
  CHECK_FALSE(worker_before);  // nothing asked yet: the worker does not ask itself
  CHECK(worker_after);
  CHECK_FALSE(checked_elsewhere);
}

TEST_CASE("the long loops of lib stop at a cancellation", "[cancel]") {
  const CancelScope scope([] { return true; });
  CHECK_THROWS_AS(insert(dualpeg::test::worked_insertion()), Cancelled);

  const EnvelopeProblem e(Mode::ThreePointOuter, default_geometry(Mode::ThreePointOuter),
                          ParameterBox{Range{0.5, 3}, std::nullopt, Range{0.1, 0.3}});
  for (Solver s : {Solver::NLopt, Solver::Ipopt}) {
    EnvelopeOptions o;
    o.solver = s;
    CHECK_THROWS_AS(compute_envelope(e, 21, o), Cancelled);
  }

  const Geometry g = default_geometry(Mode::TwoPointOuter);
  CHECK_THROWS_AS(sweep_depths(g, {5.02, 5.02}, g.friction, 1, 20, 10), Cancelled);
}
