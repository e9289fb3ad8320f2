// Every invalid input is refused with a message that names the problem.
#include <catch2/catch.hpp>
#include <cmath>

#include "dualpeg/diagram.hpp"
#include "dualpeg/errors.hpp"

using namespace dualpeg;
using Catch::Matchers::Contains;

namespace {
Geometry valid() { return {{.r1 = 5, .r2 = 5, .sp = 30, .sh = 30.02}, {0.2}, 5}; }
}  // namespace

TEST_CASE("geometry fields are checked one by one") {
  REQUIRE_NOTHROW(validate(valid()));
  struct Bad {
    void (*mutate)(Geometry&);
    const char* says;
  };
  const Bad cases[] = {
      {[](Geometry& g) { g.friction.mu = 0; }, "mu (friction coefficient) must be > 0"},
      {[](Geometry& g) { g.friction.mu = -0.1; }, "mu (friction coefficient) must be > 0"},
      {[](Geometry& g) { g.friction.mu = NAN; }, "mu must be a finite number"},
      {[](Geometry& g) { g.l = 0; }, "l (insertion depth) must be > 0"},
      {[](Geometry& g) { g.l = INFINITY; }, "l must be a finite number"},
      {[](Geometry& g) { g.r1 = -1; }, "r1 (left peg radius) must be > 0"},
      {[](Geometry& g) { g.r2 = 0; }, "r2 (right peg radius) must be > 0"},
      {[](Geometry& g) { g.sh = 0; }, "sh (hole centre distance) must be > 0"},
      {[](Geometry& g) { g.sp = NAN; }, "sp must be a finite number"},
      {[](Geometry& g) { g.sp = 9.99; }, "the pegs overlap"},
  };
  for (const auto& c : cases) {
    Geometry g = valid();
    c.mutate(g);
    REQUIRE_THROWS_WITH(validate(g), Contains(c.says));
  }
  Geometry touching = valid();
  touching.sp = touching.r1 + touching.r2;  // Sp = r1 + r2 is allowed: pegs touch
  REQUIRE_NOTHROW(validate(touching));
}

TEST_CASE("the paper's conditions for a mode to occur") {
  Geometry g = valid();  // Sp < Sh
  REQUIRE_NOTHROW(check_mode_condition(g, Mode::TwoPointInner));
  REQUIRE_NOTHROW(check_mode_condition(g, Mode::ThreePointInner));
  REQUIRE_THROWS_WITH(check_mode_condition(g, Mode::TwoPointOuter), Contains("needs Sp > Sh"));
  REQUIRE_THROWS_WITH(check_mode_condition(g, Mode::ThreePointOuter), Contains("needs Sp > Sh"));
  REQUIRE_THROWS_WITH(check_mode_condition(g, Mode::FourPoint), Contains("needs Sp = Sh"));
  g.sh = g.sp;
  REQUIRE_NOTHROW(check_mode_condition(g, Mode::FourPoint));
  REQUIRE_THROWS_WITH(check_mode_condition(g, Mode::TwoPointInner), Contains("needs Sp < Sh"));
  REQUIRE_NOTHROW(check_mode_condition(g, Mode::OnePoint));
  for (Mode m : kAllModes) REQUIRE_NOTHROW(check_mode_condition(default_geometry(m), m));
}

TEST_CASE("force ratios and mode names") {
  REQUIRE_THROWS_WITH(validate(ForceRatios{-1, 1}), Contains("force ratio k must be >= 0"));
  REQUIRE_THROWS_WITH(validate(ForceRatios{1, NAN}), Contains("force ratio q must be >= 0"));
  REQUIRE_NOTHROW(validate(ForceRatios{0, INFINITY}));
  REQUIRE_THROWS_WITH(parse_mode("five-point"), Contains("unknown mode 'five-point'"));
  for (Mode m : kAllModes) REQUIRE(parse_mode(mode_name(m)) == m);
}

TEST_CASE("contact sets that give no line are refused") {
  REQUIRE_THROWS_WITH(EquilibriumSystem({}, 0.2, {}), Contains("empty"));
  // Three independent contacts: a region of equilibria, not a line.
  const std::vector<PlacedContact> three = {{{1, 0}, -1}, {{-1, -1}, 1}, {{2, 0}, -1}};
  REQUIRE_THROWS_WITH(EquilibriumSystem(three, 0.2, {}).sliding_line(1), Contains("not a line"));
  // A tie to a contact that is itself tied.
  const std::vector<PlacedContact> chained = {
      {{1, 0}, -1}, {{-1, -1}, 1, Ratio::K, 0}, {{2, 0}, -1, Ratio::Q, 1}};
  REQUIRE_THROWS_WITH(EquilibriumSystem(chained, 0.2, {}), Contains("not an untied contact"));
  // Two contacts on the same side, same level: parallel in (Fx, Fz).
  const std::vector<PlacedContact> parallel = {{{1, 0}, -1}, {{2, -1}, -1}};
  REQUIRE_THROWS_AS(EquilibriumSystem(parallel, 0.2, {}).sliding_line(1), InputError);
}

TEST_CASE("scales too far apart to compute with are refused, not turned into NaN") {
  Geometry g = valid();
  g.friction.mu = 1e-310;  // l/(2 r mu) overflows
  REQUIRE_THROWS_WITH(validate(g), Contains("too far apart"));
  g = valid();
  g.l = 1e-320, g.friction.mu = 1e300;  // lambda underflows to 0
  REQUIRE_THROWS_WITH(validate(g), Contains("too far apart"));
}
