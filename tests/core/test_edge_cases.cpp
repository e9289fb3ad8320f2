// Numeric edge cases: each gives a correct answer (checked against the hand
// model and the band-area formula 4c/μ) or a clear refusal.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "dualpeg/diagram.hpp"
#include "dualpeg/errors.hpp"
#include "hand_model.hpp"

using namespace dualpeg;
using Catch::Matchers::Contains;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// Model vs hand for every mode, and the region's area vs 4c/μ (parallel band).
void check_geometry(const Geometry& g, double k, double q, double rel) {
  const Mode modes[] = {Mode::TwoPointInner, Mode::TwoPointOuter, Mode::ThreePointOuter,
                        Mode::ThreePointInner, Mode::FourPoint};
  for (Mode m : modes) {
    INFO(mode_name(m) << " mu=" << g.friction.mu << " l=" << g.l << " r1=" << g.r1 << " r2=" << g.r2
                      << " sp=" << g.sp << " k=" << k << " q=" << q);
    const SlidingLine line = mode_line(m, Tilt::Plus, g, {k, q});
    const hand::Line h = hand::line(m, g, k, q);
    const double scale = std::abs(h.intercept) + std::abs(h.slope / g.friction.mu) + 1;
    REQUIRE(std::abs(line.slope - h.slope) <= rel * scale * g.friction.mu);
    REQUIRE(std::abs(line.intercept - h.intercept) <= rel * scale);
    if (g.r1 == g.r2) {
      const Region region = jamming_region(m, g, {k, q});
      // c is accurate to rel·scale in absolute terms, so the area to 4·that/μ.
      if (h.intercept > 0)
        REQUIRE(region.area ==
                Approx(4 * h.intercept / g.friction.mu).epsilon(1e-9).margin(4 * rel * scale / g.friction.mu));
      else REQUIRE(region.empty());
    }
  }
}
}  // namespace

TEST_CASE("very small friction: mu = 1e-9") {
  check_geometry({{.r1 = 5, .r2 = 5, .sp = 30, .sh = 30}, {1e-9}, 5}, 2, 0.5, 1e-12);
}

TEST_CASE("large friction: mu = 10") {
  check_geometry({{.r1 = 5, .r2 = 5, .sp = 30, .sh = 30}, {10}, 5}, 2, 0.5, 1e-12);
}

TEST_CASE("insertion depth near zero") {
  // The two-point band has height 2λ = l/(rμ) = 2e-11 here, just above the
  // refusal bound λ >= 1e-12·Sp/r = 6e-12 (geometry.cpp): thin but real.
  const Geometry g{{.r1 = 5, .r2 = 5, .sp = 30, .sh = 30}, {0.2}, 1e-11 * 2};
  check_geometry(g, 2, 0.5, 1e-12);
  const Region thin = jamming_region(Mode::TwoPointInner, g);
  REQUIRE_FALSE(thin.empty());
  // The intercept λ = 1e-11 comes out of terms of size Sp/(4r) ≈ 1.5, so it
  // carries an absolute error of a few 1e-17 (a relative 1e-5 here).
  REQUIRE(thin.area == Approx(4 * g.lambda() / g.friction.mu).epsilon(1e-5));
  Geometry below = g;
  below.l = 1e-11;  // λ = 5e-12 < 6e-12
  REQUIRE_THROWS_WITH(validate(below), Contains("lambda = l/(2 r mu)"));
  Geometry zero = g;
  zero.l = 0;
  REQUIRE_THROWS_WITH(validate(zero), Contains("l (insertion depth) must be > 0"));
}

TEST_CASE("infinite force ratios") {
  const Geometry g{{.r1 = 5, .r2 = 4, .sp = 30, .sh = 30}, {0.3}, 20};
  check_geometry(g, kInf, kInf, 1e-12);
  check_geometry(g, kInf, 0, 1e-12);
  check_geometry(g, 0, kInf, 1e-12);
}

TEST_CASE("radii far apart") {
  check_geometry({{.r1 = 1000, .r2 = 1e-3, .sp = 1000.001, .sh = 1000.001}, {0.2}, 5}, 0.7, 3,
                 1e-12);
  check_geometry({{.r1 = 1e-3, .r2 = 1000, .sp = 2500, .sh = 2500}, {0.2}, 5}, 0.7, 3, 1e-12);
}

TEST_CASE("touching pegs: Sp = r1 + r2") {
  check_geometry({{.r1 = 5, .r2 = 5, .sp = 10, .sh = 10}, {0.25}, 3}, 1.5, 0.5, 1e-12);
  check_geometry({{.r1 = 6, .r2 = 2, .sp = 8, .sh = 8}, {0.25}, 3}, 1.5, 0.5, 1e-12);
}
