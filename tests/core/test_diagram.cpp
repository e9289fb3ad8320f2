// Classification of wrenches against a region, with margins computed by hand.
#include <catch2/catch.hpp>
#include <cmath>

#include "dualpeg/diagram.hpp"
#include "dualpeg/errors.hpp"

using namespace dualpeg;

namespace {
// Two-point inner on the default geometry: by eq. (7) worked by hand,
// m = mu (Sp/d - lambda - 1) = 0.2 (3 - 2.5 - 1) = -0.1, c = lambda = 2.5.
const Geometry g = default_geometry(Mode::TwoPointInner);
constexpr double m = -0.1, c = 2.5, xl = 5.0;
const double hyp = std::sqrt(1 + m * m);
Eigen::Vector3d wrench(double X, double Y, double fz = 40) { return {X * fz, fz, Y * g.r() * fz}; }
}  // namespace

TEST_CASE("the default two-point inner region is the parallelogram of eq. (7)") {
  const Region region = jamming_region(Mode::TwoPointInner, g);
  REQUIRE(region.vertices.size() == 4);
  REQUIRE(region.area == Approx(2 * c * 2 * xl));
  for (const auto& v : region.vertices) {
    REQUIRE(std::abs(std::abs(v.x()) - xl) < 1e-12);
    const double upper = m * v.x() + c, lower = m * v.x() - c;
    REQUIRE((std::abs(v.y() - upper) < 1e-12 || std::abs(v.y() - lower) < 1e-12));
  }
}

TEST_CASE("inside, outside and on the edge") {
  const Region region = jamming_region(Mode::TwoPointInner, g);
  SECTION("the origin slides; its margin is the distance to the nearer sloped edge") {
    const Verdict v = classify(region, g.r(), wrench(0, 0));
    REQUIRE(v.status == Status::Slide);
    REQUIRE(*v.margin == Approx(c / hyp).epsilon(1e-12));
  }
  SECTION("near the one-point boundary the vertical edge is nearer") {
    const Verdict v = classify(region, g.r(), wrench(4.5, m * 4.5));
    REQUIRE(v.status == Status::Slide);
    REQUIRE(*v.margin == Approx(0.5).epsilon(1e-12));
  }
  SECTION("above the + line it jams, margin minus the perpendicular distance") {
    const Verdict v = classify(region, g.r(), wrench(1, 10));
    REQUIRE(v.status == Status::Jam);
    REQUIRE(*v.margin == Approx(-(10 - (m * 1 + c)) / hyp).epsilon(1e-12));
  }
  SECTION("beyond X = 1/mu it jams; nearest point is the right edge") {
    const Verdict v = classify(region, g.r(), wrench(7, 0));
    REQUIRE(v.status == Status::Jam);
    REQUIRE(*v.margin == Approx(-2).epsilon(1e-12));
  }
  SECTION("outside past a corner: distance to the corner") {
    const double X = 6, Y = m * 5 + c + 3;  // up and right of the corner (5, m·5 + c)
    const Verdict v = classify(region, g.r(), wrench(X, Y));
    REQUIRE(v.status == Status::Jam);
    REQUIRE(*v.margin == Approx(-std::hypot(1.0, 3.0)).epsilon(1e-12));
  }
  SECTION("on the edge is the boundary") {
    const Verdict v = classify(region, g.r(), wrench(1.5, m * 1.5 + c), 1e-9);
    REQUIRE(v.status == Status::Boundary);
    REQUIRE(std::abs(*v.margin) < 1e-9);
  }
  SECTION("Fz <= 0 is not classified") {
    REQUIRE(classify(region, g.r(), {1, 0, 0}).status == Status::NoInsertionForce);
    REQUIRE(classify(region, g.r(), {1, -3, 0}).status == Status::NoInsertionForce);
    REQUIRE_FALSE(classify(region, g.r(), {1, 0, 0}).margin.has_value());
  }
  SECTION("a non-finite wrench is refused") {
    REQUIRE_THROWS_AS(classify(region, g.r(), {NAN, 1, 0}), InputError);
    REQUIRE_THROWS_AS(classify(region, g.r(), {0, INFINITY, 0}), InputError);
  }
  SECTION("the verdict does not depend on the size of the wrench") {
    for (double fz : {1e-6, 1.0, 1e6}) {
      const Verdict v = classify(region, g.r(), wrench(0.3, 1.2, fz));
      REQUIRE(v.status == Status::Slide);
      REQUIRE(*v.margin == Approx(classify(region, g.r(), wrench(0.3, 1.2)).margin.value()));
    }
  }
}

TEST_CASE("one-point strip: margin is the distance to X = ±1/mu") {
  const Geometry g1 = default_geometry(Mode::OnePoint);
  const Region strip = jamming_region(Mode::OnePoint, g1);
  const Verdict in = classify(strip, g1.r(), {3 * 10, 10, 1e6});
  REQUIRE(in.status == Status::Slide);
  REQUIRE(*in.margin == Approx(2));
  const Verdict out = classify(strip, g1.r(), {-6 * 10, 10, 0});
  REQUIRE(out.status == Status::Jam);
  REQUIRE(*out.margin == Approx(-1));
}
