// Issue 9 item 7: tiny or huge scales must not flip verdicts. Every geometry
// validate() accepts over a grid of μ, l/r and Sp/r spanning the bounds must
// classify wrenches just inside and just outside the two-point band exactly as
// the closed form does: eq. (7) by hand, Y = μ(Sp/d − λ − 1)·X ± λ, evaluated
// in long double (an independent route from the lib's equilibrium solve).
// Measured before the bounds (same check, no validation): verdicts flipped at
// λ ≈ 5e-15·Sp/r (l/r = 3e-15 at Sp/r = 6, l/r = 1e-9 at Sp/r = 1e7), and the
// moment row degenerated at μ = 1e±14, l/r = 1e14, μ·Sp/r = 1e18; the bounds
// (geometry.cpp) keep a factor of at least 100 from there.
#include <catch2/catch.hpp>
#include <cmath>

#include "dualpeg/diagram.hpp"
#include "dualpeg/errors.hpp"

using namespace dualpeg;
using Catch::Matchers::Contains;

namespace {

// Wrong verdicts of the lib's two-point-inner region on 12 wrenches at
// 0.5λ (slide) and 1.5λ (jam) off the centre line, at three X.
int wrong_verdicts(const Geometry& g) {
  const long double r = g.r(), lam = static_cast<long double>(g.l) / (2.0L * r * g.friction.mu);
  const long double m = g.friction.mu * (static_cast<long double>(g.sp) / (2 * r) - lam - 1);
  const Region region = jamming_region(Mode::TwoPointInner, g);
  int bad = 0;
  for (double fx : {-0.9, 0.0, 0.5})
    for (double f : {-0.5, 0.5, -1.5, 1.5}) {
      const long double X = fx / g.friction.mu, Y = m * X + f * lam;
      const Verdict v = classify(region, g.r(), {static_cast<double>(X), 1.0, static_cast<double>(Y * r)}, 0);
      if ((v.status == Status::Slide) != (std::abs(f) < 1)) ++bad;
    }
  return bad;
}

}  // namespace

TEST_CASE("every accepted geometry keeps the verdicts of eq. (7) near the band's edges") {
  int accepted = 0, refused = 0;
  for (double em = -13; em <= 13; em += 0.5)
    for (double el = -16; el <= 16; el += 0.5)
      for (double es : {0.31, 0.8, 3.0, 9.0, 12.0, 13.0}) {
        const double r = 5;
        const Geometry g{{.r1 = r, .r2 = r, .sp = r * std::pow(10.0, es), .sh = r * std::pow(10.0, es) * 1.001}, {std::pow(10.0, em)}, r * std::pow(10.0, el)};
        try {
          validate(g);
        } catch (const InputError& e) {
          ++refused;
          REQUIRE_THAT(e.what(), Contains("too far apart"));
          continue;
        }
        ++accepted;
        INFO("mu=" << g.friction.mu << " l/r=" << g.l / r << " sp/r=" << g.sp / r);
        REQUIRE(wrong_verdicts(g) == 0);
      }
  REQUIRE(accepted > 1000);
  REQUIRE(refused > 1000);
}

TEST_CASE("the scale bounds, both sides, naming the fields") {
  // Each pair: just inside a bound (accepted), just outside (refused, naming it).
  using G = Geometry;
  struct Side {
    G inside, outside;
    const char* names;
  };
  const Side sides[] = {
      {G{{.r1 = 5, .r2 = 5, .sp = 30, .sh = 30.02}, {1e-12}, 5},
       G{{.r1 = 5, .r2 = 5, .sp = 30, .sh = 30.02}, {5e-13}, 5}, "mu = 5e-13"},
      {G{{.r1 = 5, .r2 = 5, .sp = 30, .sh = 30.02}, {1e11}, 5e12},
       G{{.r1 = 5, .r2 = 5, .sp = 30, .sh = 30.02}, {2e12}, 5e12}, "mu = 2e+12"},
      {G{{.r1 = 5, .r2 = 5, .sp = 30, .sh = 30.02}, {1}, 5e12},
       G{{.r1 = 5, .r2 = 5, .sp = 30, .sh = 30.02}, {1}, 5e13}, "l/r = 1e+13"},
      {G{{.r1 = 5, .r2 = 5, .sp = 30, .sh = 30.02}, {1e-12}, 5e-12},
       G{{.r1 = 5, .r2 = 5, .sp = 30, .sh = 30.02}, {1e-12}, 5e-13}, "l/r = 1e-13"},
      {G{{.r1 = 5, .r2 = 5, .sp = 5e12, .sh = 4.9e12}, {1e-3}, 5},
       G{{.r1 = 5, .r2 = 5, .sp = 5e13, .sh = 5.1e13}, {1e-3}, 5}, "sp/r = 1e+13"},
      {G{{.r1 = 5, .r2 = 5, .sp = 30, .sh = 5e12}, {1e-3}, 5},
       G{{.r1 = 5, .r2 = 5, .sp = 30, .sh = 5e13}, {1e-3}, 5}, "sh/r = 1e+13"},
      {G{{.r1 = 5, .r2 = 5, .sp = 30, .sh = 5e-12}, {0.2}, 5},
       G{{.r1 = 5, .r2 = 5, .sp = 30, .sh = 5e-13}, {0.2}, 5}, "sh/r = 1e-13"},
      {G{{.r1 = 5, .r2 = 5, .sp = 3e9, .sh = 3.1e9}, {1e3}, 5e5},
       G{{.r1 = 5, .r2 = 5, .sp = 3e10, .sh = 3.1e10}, {1e3}, 5e5}, "mu*sp/r = 6e+12"},
      // The band λ = l/(2rμ) >= 1e-12·Sp/r = 6e-12 (here l = 13e-12 gives 6.5e-12).
      {G{{.r1 = 5, .r2 = 5, .sp = 30, .sh = 30.02}, {0.2}, 1.3e-11},
       G{{.r1 = 5, .r2 = 5, .sp = 30, .sh = 30.02}, {0.2}, 1.1e-11}, "1e-12 * sp/r"},
      {G{{.r1 = 5, .r2 = 5, .sp = 30, .sh = 30.02}, {1e-12}, 5},
       G{{.r1 = 5, .r2 = 5, .sp = 30, .sh = 30.02}, {1e-12}, 50}, "lambda = l/(2 r mu) = 5e+12"},
      {G{{.r1 = 5e-12, .r2 = 5, .sp = 30, .sh = 30.02}, {0.2}, 5},
       G{{.r1 = 5e-13, .r2 = 5, .sp = 30, .sh = 30.02}, {0.2}, 5}, "r1/r2 = 1e-13"},
  };
  for (const auto& s : sides) {
    INFO(s.names);
    REQUIRE_NOTHROW(validate(s.inside));
    REQUIRE_THROWS_WITH(validate(s.outside), Contains(s.names));
  }
}
