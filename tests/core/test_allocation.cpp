// The hot paths allocate nothing on the heap: classifying a wrench against a
// precomputed region, and building an equilibrium system and its sliding line
// from placed contacts. Counted by replacing the global operator new.
#include <catch2/catch.hpp>

#include "../common/counting_new.hpp"
#include "dualpeg/diagram.hpp"

using dualpeg_test::allocations;

using namespace dualpeg;

TEST_CASE("classification makes no heap allocation") {
  const Geometry g = default_geometry(Mode::FourPoint);
  const Region region = jamming_region(Mode::FourPoint, g, {0.5, 2});
  const Region strip = jamming_region(Mode::OnePoint, default_geometry(Mode::OnePoint));
  const Eigen::Vector3d wrenches[] = {{0, 10, 0}, {1, 10, 300}, {60, 10, 0}, {1, -1, 0}};
  double sink = 0;
  const long before = allocations.load();
  for (int i = 0; i < 1000; ++i)
    for (const auto& w : wrenches) {
      const Verdict v = classify(region, g.r(), w);
      const Verdict s = classify(strip, g.r(), w);
      sink += v.margin.value_or(0) + s.margin.value_or(0);
    }
  const long during = allocations.load() - before;
  REQUIRE(during == 0);
  REQUIRE(sink != 0);
}

TEST_CASE("the equilibrium system and its line make no heap allocation") {
  const Geometry g = default_geometry(Mode::FourPoint);
  const auto placed = place(mode_contacts(Mode::FourPoint, Tilt::Plus), g);
  double sink = 0;
  const long before = allocations.load();
  for (int i = 0; i < 1000; ++i) {
    const EquilibriumSystem sys(placed, g.friction.mu, {0.1 * i, 2});
    const SlidingLine line = sys.sliding_line(g.r());
    sink += line.slope + sys.normal_forces({1, 10, 3}).f(0);
  }
  REQUIRE(allocations.load() - before == 0);
  REQUIRE(sink != 0);
}
