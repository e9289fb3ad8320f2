// The equilibrium model against an independent hand derivation (hand_model.hpp)
// on many random geometries, its symmetries, and Whitney's single-peg limit.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "dualpeg/diagram.hpp"
#include "dualpeg/errors.hpp"
#include "hand_model.hpp"

using namespace dualpeg;
using Catch::Matchers::Contains;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool close(double a, double b, double rel = 1e-12) {
  return std::abs(a - b) <= rel * std::max({1.0, std::abs(a), std::abs(b)});
}

struct Sampler {
  std::mt19937_64 rng{20261214};
  double uniform(double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(rng); }
  Geometry geometry(bool equal_pegs) {
    Geometry g;
    g.friction.mu = uniform(0.01, 1.5);
    g.l = uniform(0.01, 50);
    g.r1 = uniform(0.5, 20);
    g.r2 = equal_pegs ? g.r1 : uniform(0.5, 20);
    g.sp = g.r1 + g.r2 + uniform(0, 80);
    g.sh = g.sp;
    return g;
  }
  // k, q: mostly continuous, sometimes the ends 0 and ∞.
  double ratio() {
    const double u = uniform(0, 1);
    if (u < 0.05) return 0;
    if (u < 0.10) return kInf;
    return std::exp(uniform(-4, 4));
  }
};

}  // namespace

TEST_CASE("every mode's line matches the hand derivation on random geometries") {
  Sampler s;
  const Mode modes[] = {Mode::TwoPointInner, Mode::TwoPointOuter, Mode::ThreePointOuter,
                        Mode::ThreePointInner, Mode::FourPoint};
  for (Mode m : modes) {
    INFO("mode " << mode_name(m));
    for (int i = 0; i < 3000; ++i) {
      const Geometry g = s.geometry(/*equal_pegs=*/i % 2 == 0);
      const double k = s.ratio(), q = s.ratio();
      const SlidingLine model = mode_line(m, Tilt::Plus, g, {k, q});
      const hand::Line expected = hand::line(m, g, k, q);
      INFO("mu=" << g.friction.mu << " l=" << g.l << " r1=" << g.r1 << " r2=" << g.r2 << " sp=" << g.sp
                 << " k=" << k << " q=" << q);
      REQUIRE_FALSE(model.vertical);
      // Scale for the relative test: the size of the terms that make up Y.
      const double scale = std::abs(expected.intercept) + std::abs(expected.slope / g.friction.mu) + 1;
      REQUIRE(std::abs(model.slope - expected.slope) <= 1e-12 * scale * g.friction.mu);
      REQUIRE(std::abs(model.intercept - expected.intercept) <= 1e-12 * scale);
      // The valid range is |X| <= 1/μ: there both group forces stay >= 0
      // (f ∝ Fz ± μFx for every mode, §2.2–2.6).
      REQUIRE(close(model.x_min, -1 / g.friction.mu));
      REQUIRE(close(model.x_max, 1 / g.friction.mu));
    }
  }
}

TEST_CASE("one-point contact gives the vertical boundary X = -1/mu and its mirror") {
  Sampler s;
  for (int i = 0; i < 200; ++i) {
    const Geometry g = s.geometry(false);
    // Eq. (1)-(3) derived by hand: Fx = -f1, Fz = mu f1, so X = -1/mu.
    const SlidingLine plus = mode_line(Mode::OnePoint, Tilt::Plus, g);
    const SlidingLine minus = mode_line(Mode::OnePoint, Tilt::Minus, g);
    REQUIRE(plus.vertical);
    REQUIRE(close(plus.x, -1 / g.friction.mu));
    REQUIRE(close(minus.x, 1 / g.friction.mu));
    // Friction below its limit holds a wrench further out: X < -1/mu jams.
    REQUIRE(plus.jam_side == -1);
    REQUIRE(minus.jam_side == +1);
  }
  const Region strip = jamming_region(Mode::OnePoint, default_geometry(Mode::OnePoint));
  REQUIRE_FALSE(strip.bounded);
  REQUIRE(std::isinf(strip.area));
}

TEST_CASE("the two tilts are mirror images") {
  Sampler s;
  for (Mode m : kAllModes) {
    if (m == Mode::OnePoint) continue;
    for (int i = 0; i < 500; ++i) {
      Geometry g = s.geometry(false);
      const ForceRatios kq{s.ratio(), s.ratio()};
      const SlidingLine minus = mode_line(m, Tilt::Minus, g, kq);
      // Mirroring the sites (x -> -x, n -> -n) maps (Fx, Fz, M) to (-Fx, Fz, -M),
      // i.e. Y_-(X) = -Y_+(-X) on the geometry with the peg radii exchanged.
      Geometry swapped = g;
      std::swap(swapped.r1, swapped.r2);
      const SlidingLine plus_swapped = mode_line(m, Tilt::Plus, swapped, kq);
      REQUIRE(close(minus.slope, plus_swapped.slope, 1e-11));
      REQUIRE(close(minus.intercept, -plus_swapped.intercept, 1e-11));
      REQUIRE(minus.jam_side == -plus_swapped.jam_side);
      // Equal pegs: the point reflection of the "+" line through O (docs/design.md).
      g.r2 = g.r1;
      g.sp = std::max(g.sp, 2 * g.r1);
      const SlidingLine p = mode_line(m, Tilt::Plus, g, kq), n = mode_line(m, Tilt::Minus, g, kq);
      REQUIRE(close(n.slope, p.slope, 1e-11));
      REQUIRE(close(n.intercept, -p.intercept, 1e-11));
    }
  }
}

TEST_CASE("the single-peg limit is Whitney's parallelogram") {
  // One peg of radius r at O: right tip corner (x = r, z = 0, n = -x) and left
  // side at the mouth (x = -r, z = -l, n = +x). By hand: f1 - f2 = Fx ... gives
  // Y = -mu (1 + lambda) X + lambda (and the mirror with -lambda).
  Sampler s;
  for (int i = 0; i < 500; ++i) {
    const double mu = s.uniform(0.05, 1), l = s.uniform(0.1, 30), r = s.uniform(0.5, 10);
    const double lambda = l / (2 * r * mu);
    const std::vector<PlacedContact> plus = {{{r, 0}, -1}, {{-r, -l}, +1}};
    const std::vector<PlacedContact> minus = {{{-r, 0}, +1}, {{r, -l}, -1}};
    const SlidingLine lp = EquilibriumSystem(plus, mu, {}).sliding_line(r);
    const SlidingLine lm = EquilibriumSystem(minus, mu, {}).sliding_line(r);
    REQUIRE(close(lp.intercept, lambda));
    REQUIRE(close(lm.intercept, -lambda));
    REQUIRE(close(lp.slope, -mu * (1 + lambda)));
    REQUIRE(close(lm.slope, lp.slope));
    const SlidingLine lines[] = {lp, lm};
    const Region region = region_of_lines(lines, 1 / mu);
    REQUIRE(region.vertices.size() == 4);
    // Vertical sides at X = ±1/mu; corners at 1 + 2 lambda, 1, -1, -1 - 2 lambda.
    std::vector<double> left, right;
    for (const auto& v : region.vertices) {
      if (close(v.x(), -1 / mu)) left.push_back(v.y());
      else if (close(v.x(), 1 / mu)) right.push_back(v.y());
    }
    REQUIRE(left.size() == 2);
    REQUIRE(right.size() == 2);
    std::sort(left.begin(), left.end());
    std::sort(right.begin(), right.end());
    REQUIRE(close(left[0], 1, 1e-10));
    REQUIRE(close(left[1], 1 + 2 * lambda, 1e-10));
    REQUIRE(close(right[0], -1 - 2 * lambda, 1e-10));
    REQUIRE(close(right[1], -1, 1e-10));
    REQUIRE(close(region.area, 4 * lambda / mu, 1e-10));
  }
}

TEST_CASE("normal forces balance a wrench on the line and are >= 0 inside the valid range") {
  const Geometry g = default_geometry(Mode::ThreePointOuter);
  const auto placed = place(mode_contacts(Mode::ThreePointOuter, Tilt::Plus), g);
  const EquilibriumSystem sys(placed, g.friction.mu, {2.0, 1.0});
  const SlidingLine line = sys.sliding_line(g.r());
  const double fz = 100;
  // By hand (§2.4): f1 = (Fz - mu Fx)/(2 mu), f2 = (Fz + mu Fx)/(2 mu (1 + k)), f3 = k f2.
  const double X = 2.0, fx = X * fz;
  const auto f = sys.normal_forces({fx, fz, line.at(X) * g.r() * fz});
  REQUIRE(f.residual < 1e-12);
  REQUIRE(f.all_nonnegative);
  REQUIRE(f.f(0) == Approx((fz - g.friction.mu * fx) / (2 * g.friction.mu)).epsilon(1e-12));
  REQUIRE(f.f(1) == Approx((fz + g.friction.mu * fx) / (2 * g.friction.mu * 3)).epsilon(1e-12));
  REQUIRE(f.f(2) == Approx(2 * (fz + g.friction.mu * fx) / (2 * g.friction.mu * 3)).epsilon(1e-12));
  // Beyond X = 1/mu, f1 would have to pull.
  const auto beyond = sys.normal_forces({6.0 * fz, fz, line.at(6.0) * g.r() * fz});
  REQUIRE_FALSE(beyond.all_nonnegative);
  // Off the line the wrench cannot be balanced by sliding contacts.
  const auto off = sys.normal_forces({fx, fz, (line.at(X) + 1) * g.r() * fz});
  REQUIRE(off.residual > 1e-3);
}

TEST_CASE("every paper mode jams above its + line and lets a pure push slide") {
  // Whitney's reading: the origin (Fx = 0, M = 0) slides when the intercepts
  // are positive, so the "+" line bounds from above and the "-" line from below.
  for (Mode m : kAllModes) {
    if (m == Mode::OnePoint) continue;
    const Geometry g = default_geometry(m);
    const SlidingLine plus = mode_line(m, Tilt::Plus, g), minus = mode_line(m, Tilt::Minus, g);
    REQUIRE(plus.jam_side == +1);
    REQUIRE(minus.jam_side == -1);
    const Region region = jamming_region(m, g);
    REQUIRE(classify(region, g.r(), {0, 1, 0}).status == Status::Slide);
  }
}

TEST_CASE("area shrinks as k grows (the bands stay parallel: area = 4c/mu)") {
  const Geometry g = default_geometry(Mode::ThreePointOuter);
  double previous = kInf;
  for (double k : {0.0, 0.5, 1.0, 2.0, 10.0, kInf}) {
    const Region region = jamming_region(Mode::ThreePointOuter, g, {k, 1});
    const hand::Line h = hand::line(Mode::ThreePointOuter, g, k, 1);
    REQUIRE(region.area == Approx(4 * h.intercept / g.friction.mu).epsilon(1e-12));
    REQUIRE(region.area < previous);
    previous = region.area;
  }
}

TEST_CASE("an empty region when the four-point intercept goes negative") {
  // k = q = inf: intercept = lambda - Sp/(2r) (hand: both (1-k)/(1+k) -> -1,
  // the r1, r2 terms cancel). Shallow insertion makes it negative.
  Geometry g{{.r1 = 5, .r2 = 5, .sp = 30, .sh = 30}, {0.2}, 1};
  const hand::Line h = hand::line(Mode::FourPoint, g, kInf, kInf);
  REQUIRE(h.intercept == Approx(g.lambda() - g.sp / (2 * g.r())));
  REQUIRE(h.intercept < 0);
  const Region region = jamming_region(Mode::FourPoint, g, {kInf, kInf});
  REQUIRE(region.empty());
  REQUIRE(region.area == 0);
  const Verdict v = classify(region, g.r(), {0, 1, 0});
  REQUIRE(v.status == Status::Jam);
  REQUIRE_FALSE(v.margin.has_value());
}
