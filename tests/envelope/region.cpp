// Guaranteed region, worst case and fan against hand derivations
// (docs/paper-reading.md) and brute-force membership over a parameter grid.
#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <cmath>
#include <random>
#include <vector>

#include "dualpeg/diagram.hpp"
#include "dualpeg/errors.hpp"
#include "helpers.hpp"

using namespace dualpeg;

TEST_CASE("guaranteed region of three-point outer with fixed mu is the region at k_hi") {
  // ∂Y⁺/∂k < 0 for X > −1/μ (eq. 15), the "−" line is its point reflection:
  // the intersection is the region at k_hi, a parallelogram with vertical sides
  // and area 4c/μ, c = (2/(1+k))·Sp/(4r) + λ.
  const Geometry g = default_geometry(Mode::ThreePointOuter);
  const double k_hi = 3, r = g.r(), lambda = g.l / (2 * r * g.friction.mu), d = 2 * r;
  const EnvelopeProblem p(Mode::ThreePointOuter, g, envtest::box({0.5, k_hi}));
  for (Solver s : {Solver::NLopt, Solver::Ipopt}) {
    const GuaranteedRegion gr = guaranteed_region(p, compute_envelope(p, 101, envtest::opts(s)));
    const double c = (2 / (1 + k_hi)) * g.sp / (4 * r) + lambda;
    CHECK(gr.region.area == Approx(4 * c / g.friction.mu).epsilon(1e-10));
    CHECK(gr.outer_area == Approx(4 * c / g.friction.mu).epsilon(1e-10));
    REQUIRE(gr.region.vertices.size() == 4);
    const double alpha = g.sp / d + 2 * lambda + 1;
    const double y_right = ((1 - k_hi) / (1 + k_hi)) * g.sp / d - 1;
    const std::vector<Eigen::Vector2d> expected = {
        {-1 / g.friction.mu, alpha}, {1 / g.friction.mu, y_right}, {1 / g.friction.mu, -alpha}, {-1 / g.friction.mu, -y_right}};
    for (const auto& v : expected) {
      double nearest = INFINITY;
      for (const auto& w : gr.region.vertices) nearest = std::min(nearest, (v - w).norm());
      CHECK(nearest < 1e-9);
    }
    // classify works on it: the origin slides with margin, a point above jams.
    const Verdict in = classify(gr.region, r, {0, 1, 0});
    CHECK(in.status == Status::Slide);
    const Verdict out = classify(gr.region, r, {0, 1, r * (c + 0.1)});
    CHECK(out.status == Status::Jam);
    CHECK(*out.margin == Approx(-0.1 / std::sqrt(1 + std::pow(mode_line(Mode::ThreePointOuter, Tilt::Plus, g, {k_hi, 1}).slope, 2))).epsilon(1e-9));
  }
}

TEST_CASE("guaranteed region: inside for every configuration of a parameter grid") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 9; ++trial) {
    const Mode m = envtest::kRatioModes[trial % 3];
    Geometry g = default_geometry(m);
    const ParameterBox box = envtest::random_box(rng, m, g, trial >= 3);
    INFO(fmt::format("{} k=[{},{}] mu range {}", mode_name(m), box.k.lo, box.k.hi, trial >= 3));
    const EnvelopeProblem p(m, g, box);
    const GuaranteedRegion gr =
        guaranteed_region(p, compute_envelope(p, 201, envtest::opts(Solver::NLopt)));
    CHECK(gr.outer_area >= gr.region.area - 1e-9);
    if (gr.region.empty()) continue;
    // Regions of a 7×7(×7) grid of configurations, ends included.
    std::vector<Region> regions;
    const auto sb = p.share_box();
    for (int a = 0; a < 7; ++a)
      for (int b = 0; b < (p.uses_q() ? 7 : 1); ++b)
        for (int c = 0; c < 7; ++c) {
          const LineModel::Vec3 s{sb[0].lo + (sb[0].hi - sb[0].lo) * a / 6,
                                  sb[1].lo + (sb[1].hi - sb[1].lo) * b / 6,
                                  sb[2].lo + (sb[2].hi - sb[2].lo) * c / 6};
          const Parameters par = p.parameters(s);
          Geometry gm = g;
          gm.friction.mu = par.mu;
          regions.push_back(jamming_region(m, gm, {par.k, p.uses_q() ? par.q : 1.0}));
        }
    int inside = 0;
    for (int i = 0; i < 400; ++i) {
      const Eigen::Vector2d pt((2 * u(rng) - 1) / p.mu_hi(), 12 * (2 * u(rng) - 1));
      if (signed_margin(gr.region, pt) <= 1e-9) continue;
      ++inside;
      for (const auto& r : regions) CHECK(signed_margin(r, pt) >= -1e-9);
    }
    CHECK(inside > 0);
  }
}

TEST_CASE("worst case is the least area over the box (grid reference, hand value)") {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 6; ++trial) {
    const Mode m = envtest::kRatioModes[trial % 3];
    const Geometry g = default_geometry(m);
    const ParameterBox box = envtest::random_box(rng, m, g, trial >= 3);
    const EnvelopeProblem p(m, g, box);
    const WorstCase w = worst_case(p);
    double grid_min = INFINITY;
    const auto sb = p.share_box();
    for (int a = 0; a <= 10; ++a)
      for (int b = 0; b <= 10; ++b)
        for (int c = 0; c <= 10; ++c) {
          const Parameters par = p.parameters({sb[0].lo + (sb[0].hi - sb[0].lo) * a / 10,
                                               sb[1].lo + (sb[1].hi - sb[1].lo) * b / 10,
                                               sb[2].lo + (sb[2].hi - sb[2].lo) * c / 10});
          Geometry gm = g;
          gm.friction.mu = par.mu;
          grid_min = std::min(grid_min, jamming_region(m, gm, {par.k, p.uses_q() ? par.q : 1.0}).area);
        }
    CHECK(w.area <= grid_min + 1e-9);
    Geometry gw = g;
    gw.friction.mu = w.at.mu;
    CHECK(w.area == Approx(jamming_region(m, gw, {w.at.k, p.uses_q() ? w.at.q : 1.0}).area));
  }
  // Three-point outer: area 4c/μ with c = (2/(1+k))Sp/(4r) + l/(2rμ) falls with k and μ.
  const Geometry g = default_geometry(Mode::ThreePointOuter);
  const EnvelopeProblem p(Mode::ThreePointOuter, g, envtest::box({0.5, 4}, {}, Range{0.1, 0.3}));
  const WorstCase w = worst_case(p);
  const double r = g.r(), c = (2 / 5.0) * g.sp / (4 * r) + g.l / (2 * r * 0.3);
  CHECK(w.at.k == Approx(4));
  CHECK(w.at.mu == Approx(0.3));
  CHECK(w.area == Approx(4 * c / 0.3).epsilon(1e-9));
}

TEST_CASE("fan apex where the hand derivation puts it (paper §3, claims 4.1–4.3)") {
  const std::vector<ForceRatios> ks = {{0, 1}, {0.5, 1}, {1, 1}, {2, 1}, {envtest::kInf, 1}};
  {
    const Geometry g = default_geometry(Mode::ThreePointOuter);
    const double d = 2 * g.r(), lambda = g.l / (d * g.friction.mu);
    const Fan f = fan(Mode::ThreePointOuter, g, ks);
    REQUIRE(f.apex);
    CHECK(f.apex->x() == Approx(-1 / g.friction.mu).epsilon(1e-10));
    CHECK(f.apex->y() == Approx(g.sp / d + 2 * lambda + 1).epsilon(1e-10));  // α
  }
  {
    const Geometry g = default_geometry(Mode::ThreePointInner);
    const Fan f = fan(Mode::ThreePointInner, g, ks);
    REQUIRE(f.apex);
    CHECK(f.apex->x() == Approx(1 / g.friction.mu).epsilon(1e-10));
    CHECK(f.apex->y() == Approx(g.sp / (2 * g.r()) - 1).epsilon(1e-10));  // +Y(1/μ), not −γ
  }
  {
    const Geometry g = default_geometry(Mode::FourPoint);  // r1 = 5, r2 = 4
    const double r = g.r(), lambda = g.l / (2 * r * g.friction.mu);
    for (double q : {0.5, 1.0, 2.0}) {
      std::vector<ForceRatios> fan_k;
      for (const auto& kq : ks) fan_k.push_back({kq.k, q});
      const Fan f = fan(Mode::FourPoint, g, fan_k);
      REQUIRE(f.apex);
      CHECK(f.apex->x() == Approx(1 / g.friction.mu).epsilon(1e-10));
      CHECK(f.apex->y() == Approx(2 * ((1 - q) / (1 + q)) * g.sp / (4 * r) -
                                  (g.r1 + q * g.r2) / (r * (1 + q)))
                               .epsilon(1e-10));
    }
    const double k = 2;
    std::vector<ForceRatios> fan_q = {{k, 0}, {k, 0.5}, {k, 1}, {k, 3}};
    const Fan f = fan(Mode::FourPoint, g, fan_q);
    REQUIRE(f.apex);
    CHECK(f.apex->x() == Approx(-1 / g.friction.mu).epsilon(1e-10));
    CHECK(f.apex->y() == Approx(2 * lambda + 2 * ((1 - k) / (1 + k)) * g.sp / (4 * r) +
                                (g.r1 + k * g.r2) / (r * (1 + k)))
                             .epsilon(1e-10));
    // A fan in k and q together has no common point.
    CHECK_FALSE(fan(Mode::FourPoint, g, {{0, 0}, {1, 3}, {4, 0.5}}).apex);
  }
}

// signed_margin over lines (diagram.hpp) skips the polygon where the point is
// inside; checked against the polygon's own distance (signed_margin of
// region_of_lines: edges from the clipped vertices, a different computation)
// on random one- and two-line regions, bounded and not, points inside and out.
TEST_CASE("signed margin over lines equals the region's inside and outside") {
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> u(-1, 1);
  int inside = 0, outside = 0, strips = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const int n = 1 + trial % 2;
    std::vector<SlidingLine> lines(static_cast<std::size_t>(n));
    for (SlidingLine& l : lines) {
      l.vertical = u(rng) > 0.9;
      l.slope = 5 * u(rng);
      l.intercept = 3 * u(rng);
      l.x = 2 * u(rng);
      l.jam_side = u(rng) > 0 ? 1 : -1;
    }
    const double x_limit = 1 / (0.1 + 0.3 * (u(rng) + 1) / 2);
    const Eigen::Vector2d p(x_limit * 1.2 * u(rng), 6 * u(rng));
    const Region region = region_of_lines(lines, x_limit);
    const double expected = signed_margin(region, p), got = signed_margin(lines, x_limit, p);
    INFO("trial " << trial << ": expected " << expected << ", got " << got);
    if (std::isinf(expected)) {
      CHECK(got == expected);
      continue;
    }
    CHECK(got == Approx(expected).margin(1e-12));
    if (!region.bounded)
      ++strips;
    else if (expected > 0)
      ++inside;
    else
      ++outside;
  }
  CHECK(inside > 100);
  CHECK(outside > 200);
  CHECK(strips > 200);
}
