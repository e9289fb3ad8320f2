// Classifier (classifier.hpp) against classify() (diagram.hpp) — a different
// algorithm for the margin (precomputed unit edges, squared distances, one
// square root) — on random wrenches for every mode, the one-point strip, a
// guaranteed region of many vertices, and an empty region.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "dualpeg/classifier.hpp"
#include "dualpeg/envelope.hpp"
#include "dualpeg/errors.hpp"

using namespace dualpeg;

namespace {

void agree(const Region& region, double r, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> fx(-60, 60), fz(-2, 20), m(-400, 400);
  const Classifier judge(region, r);
  std::vector<double> w(3 * static_cast<std::size_t>(n)), x(n), y(n), margin(n);
  std::vector<std::int8_t> status(n);
  for (auto& v : w) v = 0;
  for (int i = 0; i < n; ++i) w[3 * i] = fx(rng), w[3 * i + 1] = i % 50 == 0 ? 0 : fz(rng), w[3 * i + 2] = m(rng);
  REQUIRE(judge.classify_all(n, w.data(), status.data(), x.data(), y.data(), margin.data()) ==
          static_cast<std::size_t>(n));
  int slide = 0, jam = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d wi(w[3 * i], w[3 * i + 1], w[3 * i + 2]);
    const Verdict a = classify(region, r, wi), b = judge(wi);
    REQUIRE(a.status == b.status);
    REQUIRE(static_cast<int>(a.status) == status[i]);
    REQUIRE(a.margin.has_value() == b.margin.has_value());
    if (a.status == Status::NoInsertionForce) {
      REQUIRE(std::isnan(x[i]));
      continue;
    }
    REQUIRE(a.x == x[i]);
    REQUIRE(a.y == y[i]);
    if (a.margin) {
      REQUIRE(std::abs(*a.margin - margin[i]) <= 1e-12 * (1 + std::abs(*a.margin)));
      REQUIRE(*b.margin == margin[i]);
    }
    slide += a.status == Status::Slide;
    jam += a.status == Status::Jam;
  }
  if (!region.empty()) REQUIRE(slide > 0);
  REQUIRE(jam > 0);
}

}  // namespace

TEST_CASE("Classifier agrees with classify() for every mode") {
  for (Mode mode : kAllModes) {
    INFO(mode_name(mode));
    const Geometry g = default_geometry(mode);
    agree(jamming_region(mode, g, {2, 0.5}), g.r(), 100000, 11);
  }
}

TEST_CASE("Classifier agrees on a guaranteed region of many vertices") {
  const Geometry g = default_geometry(Mode::ThreePointOuter);
  const GuaranteedRegion gr = guaranteed_region(Mode::ThreePointOuter, g, {{0.5, 3}, {}, Range{0.1, 0.3}});
  REQUIRE(gr.region.vertices.size() > 20);
  agree(gr.region, g.r(), 20000, 3);
}

TEST_CASE("Classifier: empty region, non-finite rows, bad arguments") {
  // lines that cross over the whole strip leave no slide region
  const SlidingLine up{false, 0, -1, 0, -5, 5, +1}, down{false, 0, 1, 0, -5, 5, -1};
  const std::vector<SlidingLine> lines{up, down};
  const Region empty = region_of_lines(lines, 5);
  REQUIRE(empty.empty());
  agree(empty, 5, 1000, 5);
  const Geometry g = default_geometry(Mode::TwoPointInner);
  const Classifier judge(jamming_region(Mode::TwoPointInner, g), g.r());
  const double w[] = {1, 10, 3, 1, NAN, 0};
  std::int8_t s[2];
  double x[2], y[2], m[2];
  REQUIRE(judge.classify_all(2, w, s, x, y, m) == 1);
  REQUIRE_THROWS_AS(judge({1, INFINITY, 0}), InputError);
  REQUIRE_THROWS_AS(Classifier(empty, 0), InputError);
  REQUIRE_THROWS_AS(Classifier(empty, 5, -1), InputError);
}
