// Ranges: parsing, validation, the share parametrisation t = k/(1+k).
#include <catch2/catch.hpp>
#include <cmath>

#include "dualpeg/envelope.hpp"
#include "dualpeg/errors.hpp"
#include "helpers.hpp"

using namespace dualpeg;
using Catch::Matchers::Contains;

TEST_CASE("parse_range reads LO:HI, inf and degenerate ranges") {
  auto r = parse_range("0.5:2", "--k-range", RangeKind::ForceRatio);
  CHECK(r.lo == 0.5);
  CHECK(r.hi == 2);
  r = parse_range("0:inf", "--k-range", RangeKind::ForceRatio);
  CHECK(r.lo == 0);
  CHECK(std::isinf(r.hi));
  r = parse_range("inf:inf", "--k-range", RangeKind::ForceRatio);
  CHECK(r.degenerate());
  r = parse_range("1:1", "--q-range", RangeKind::ForceRatio);
  CHECK(r.degenerate());
  r = parse_range("0.1:0.3", "--mu-range", RangeKind::Friction);
  CHECK(r.hi == 0.3);
}

TEST_CASE("parse_range refuses invalid ranges with a clear message") {
  CHECK_THROWS_WITH(parse_range("2:1", "--k-range", RangeKind::ForceRatio),
                    Contains("--k-range") && Contains("greater than the upper end"));
  CHECK_THROWS_WITH(parse_range("-1:1", "--k-range", RangeKind::ForceRatio),
                    Contains(">= 0"));
  // "nan" is not in the number grammar (dualpeg/parse.hpp).
  CHECK_THROWS_WITH(parse_range("nan:1", "--q-range", RangeKind::ForceRatio),
                    Contains("--q-range") && Contains("'nan:1'"));
  CHECK_THROWS_WITH(parse_range("1:nan", "--k-range", RangeKind::ForceRatio), Contains("LO:HI"));
  CHECK_THROWS_WITH(parse_range("1", "--k-range", RangeKind::ForceRatio), Contains("LO:HI"));
  CHECK_THROWS_WITH(parse_range("1:2:3", "--k-range", RangeKind::ForceRatio), Contains("LO:HI"));
  CHECK_THROWS_WITH(parse_range("a:2", "--k-range", RangeKind::ForceRatio), Contains("'a:2'"));
  CHECK_THROWS_WITH(parse_range(":2", "--k-range", RangeKind::ForceRatio), Contains("LO:HI"));
  CHECK_THROWS_WITH(parse_range("0:0.3", "--mu-range", RangeKind::Friction), Contains("> 0"));
  CHECK_THROWS_WITH(parse_range("0.1:inf", "--mu-range", RangeKind::Friction),
                    Contains("finite"));
  CHECK_THROWS_AS(parse_range("0.3:0.1", "--mu-range", RangeKind::Friction), InputError);
}

TEST_CASE("the envelope problem refuses ranges and modes it cannot use") {
  const Geometry g = default_geometry(Mode::ThreePointOuter);
  CHECK_THROWS_WITH(EnvelopeProblem(Mode::ThreePointOuter, g, envtest::box({3, 1})),
                    Contains("k range"));
  CHECK_THROWS_WITH(EnvelopeProblem(Mode::ThreePointOuter, g, envtest::box({NAN, 1})),
                    Contains("must be numbers"));
  CHECK_THROWS_WITH(EnvelopeProblem(Mode::ThreePointOuter, g, envtest::box({0, 1}, Range{0, 1})),
                    Contains("no force ratio q"));
  CHECK_THROWS_WITH(EnvelopeProblem(Mode::TwoPointInner, default_geometry(Mode::TwoPointInner),
                                    envtest::box({0, 1})),
                    Contains("no force ratio"));
  CHECK_THROWS_WITH(
      EnvelopeProblem(Mode::ThreePointOuter, g, envtest::box({0, 1}, {}, Range{-0.1, 0.2})),
      Contains("mu range"));
  CHECK_THROWS_AS(EnvelopeProblem(Mode::ThreePointOuter, g, envtest::box({0, 1})).x_samples(1),
                  InputError);
}

TEST_CASE("the share t = k/(1+k) maps [0, inf] onto [0, 1]") {
  CHECK(ratio_to_share(0) == 0);
  CHECK(ratio_to_share(1) == 0.5);
  CHECK(ratio_to_share(INFINITY) == 1);
  CHECK(std::isinf(share_to_ratio(1)));
  CHECK(share_to_ratio(0.75) == Approx(3.0));
  // Range ends come back exactly, whatever the rounding of k/(1+k).
  const Geometry g = default_geometry(Mode::FourPoint);
  EnvelopeProblem p(Mode::FourPoint, g, envtest::box({0.3, INFINITY}, Range{0.7, 0.7}));
  const auto b = p.share_box();
  const Parameters lo = p.parameters({b[0].lo, b[1].lo, b[2].lo});
  const Parameters hi = p.parameters({b[0].hi, b[1].hi, b[2].hi});
  CHECK(lo.k == 0.3);
  CHECK(std::isinf(hi.k));
  CHECK(lo.q == 0.7);
  CHECK(hi.mu == g.friction.mu);
}
