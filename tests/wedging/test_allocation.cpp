// The LP decision (wedging_possible) allocates nothing on the heap for up to
// kWedgingStackContacts contacts. Counted by replacing the global operator new.
#include <catch2/catch.hpp>

#include "../common/counting_new.hpp"
#include "oracle.hpp"

using dualpeg_test::allocations;

using namespace dualpeg;

TEST_CASE("the wedging LP decision makes no heap allocation up to the stack size") {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> pos(-10, 10), ang(-M_PI, M_PI);
  for (std::size_t m : {std::size_t{2}, std::size_t{8}, kWedgingStackContacts}) {
    std::vector<FrictionContact> cs;
    for (std::size_t i = 0; i < m; ++i) cs.push_back({"", {pos(rng), pos(rng)}, wedge_test::unit(ang(rng)), 0.3});
    const long before = allocations.load();
    const bool possible = wedging_possible(cs);
    const long during = allocations.load() - before;
    INFO(m << " contacts, possible = " << possible);
    CHECK(during == 0);
    CHECK(possible == wedging_test(cs).possible);
  }
}
