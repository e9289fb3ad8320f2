// Tolerance studies (tolerance.hpp): the random stream against published
// known answers, the laws against closed forms, the deterministic limit against
// states.hpp, a rate against the normal tail beyond a wedging threshold found
// independently, and the exactness of shards and threads.
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dualpeg/chamfer.hpp"
#include "dualpeg/errors.hpp"
#include "dualpeg/parse.hpp"
#include "dualpeg/state_wedging.hpp"
#include "dualpeg/states.hpp"
#include "dualpeg/tolerance.hpp"
#include "dualpeg/wedging.hpp"

using namespace dualpeg;

namespace {

// The default outer geometry of docs/getting-started.md "Default geometry": 10 mm pins on a
// 30 mm pitch, holes 29.98 apart, 10.04 mm holes (radial clearance 0.02, the states example).
Study outer_study() {
  Study st;
  st.input(Input::Sp) = Distribution::fixed(30.0);
  st.input(Input::Sh) = Distribution::fixed(29.98);
  st.input(Input::R1Peg) = Distribution::fixed(5.0);
  st.input(Input::R2Peg) = Distribution::fixed(5.0);
  st.input(Input::R1Hole) = Distribution::fixed(5.02);
  st.input(Input::R2Hole) = Distribution::fixed(5.02);
  st.input(Input::Mu) = Distribution::fixed(0.2);
  st.input(Input::Eps0) = Distribution::fixed(0.0);
  st.input(Input::Theta0) = Distribution::fixed(0.0);
  st.input(Input::Depth) = Distribution::fixed(40.0);
  st.input(Input::WrenchX) = Distribution::fixed(0.0);
  st.input(Input::WrenchY) = Distribution::fixed(0.0);
  st.capture = 1.0;
  return st;
}

Geometry geometry_of(const Study& st) {
  Geometry g;
  g.sp = st.input(Input::Sp).low();
  g.sh = st.input(Input::Sh).low();
  g.r1 = st.input(Input::R1Peg).low();
  g.r2 = st.input(Input::R2Peg).low();
  g.friction.mu = st.input(Input::Mu).low();
  g.l = st.input(Input::Depth).low();
  return g;
}
Holes holes_of(const Study& st) {
  return {st.input(Input::R1Hole).low(), st.input(Input::R2Hole).low()};
}

// The test's own wedging decision at tilt θ: states' forming depth, the exact
// contacts there, and wedging.hpp's LP (not the two-contact closed form that
// the sampler uses).
bool wedges_by_lp(const Geometry& g, const Holes& h, double theta) {
  const FormingDepth fd = forming_depth(g, h, theta);
  REQUIRE(fd.exists);
  std::vector<FrictionContact> cs;
  for (Site s : kAllSites)
    if (fd.active.contains(s)) {
      const SiteState at = site_state(g, h, Pose{fd.x0, fd.l, theta}, s);
      cs.push_back({std::string(site_name(s)), at.p_OC, at.n, g.friction.mu});
    }
  return wedging_test(cs).possible;
}

// Bisection for the tilt where the decision switches, between a tilt that
// does not wedge and one that does.
double threshold_tilt(const Geometry& g, const Holes& h, double free, double stuck) {
  REQUIRE_FALSE(wedges_by_lp(g, h, free));
  REQUIRE(wedges_by_lp(g, h, stuck));
  for (int it = 0; it < 200 && std::abs(stuck - free) > 1e-15; ++it) {
    const double mid = 0.5 * (free + stuck);
    (wedges_by_lp(g, h, mid) ? stuck : free) = mid;
  }
  return 0.5 * (free + stuck);
}

// Exact coverage of the 95 % Wilson interval for n trials at p (binomial sum).
double wilson_coverage(std::uint64_t n, double p) {
  double c = 0;
  for (std::uint64_t k = 0; k <= n; ++k) {
    const Interval w = wilson(k, n);
    if (w.lo <= p && p <= w.hi) {
      const double nn = static_cast<double>(n), kk = static_cast<double>(k);
      c += std::exp(std::lgamma(nn + 1) - std::lgamma(kk + 1) - std::lgamma(nn - kk + 1) +
                    kk * std::log(p) + (nn - kk) * std::log1p(-p));
    }
  }
  return c;
}

std::uint64_t count(const Tally& t, Outcome o) { return t.outcomes[static_cast<std::size_t>(index(o))]; }

// A study where every outcome occurs (a wrench, spread in most inputs; sh fixed).
Study spread_study() {
  Study st = outer_study();
  st.input(Input::Sp) = Distribution::band_normal(30.0, -0.01, 0.01, false);
  st.input(Input::Sh) = Distribution::fixed(30.0);
  st.input(Input::R1Hole) = Distribution::band_uniform(5.0, 0.0, 0.0075);
  st.input(Input::R2Hole) = Distribution::band_uniform(5.0, 0.0, 0.0075);
  st.input(Input::Theta0) = Distribution::normal(0.0, 0.003);
  st.input(Input::Eps0) = Distribution::uniform(-0.02, 0.02);
  st.input(Input::Mu) = Distribution::truncated_normal(0.2, 0.05, 0.05, 0.4);
  st.input(Input::Depth) = Distribution::uniform(5.0, 40.0);
  st.capture = 0.01;
  st.has_wrench = true;
  st.input(Input::WrenchY) = Distribution::uniform(-2.0, 2.0);
  return st;
}

}  // namespace

TEST_CASE("Philox4x32-10 reproduces Random123's known-answer vectors") {
  // Random123 1.09, kat_vectors: "philox4x32 10 <ctr> <key> <result>".
  using W = std::array<std::uint32_t, 4>;
  CHECK(philox4x32_10({0, 0, 0, 0}, {0, 0}) == W{0x6627e8d5, 0xe169c58d, 0xbc57ac4c, 0x9b00dbd8});
  CHECK(philox4x32_10({0xffffffff, 0xffffffff, 0xffffffff, 0xffffffff}, {0xffffffff, 0xffffffff}) ==
        W{0x408f276d, 0x41c83b0e, 0xa20bc7c6, 0x6d5451fd});
  CHECK(philox4x32_10({0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344}, {0xa4093822, 0x299f31d0}) ==
        W{0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1});
}

TEST_CASE("The stream's uniforms are in (0, 1), depend on seed, index and input only") {
  double lo = 1, hi = 0, sum = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double u = sample_uniform(7, static_cast<std::uint64_t>(i), Input::Theta0);
    lo = std::min(lo, u), hi = std::max(hi, u), sum += u;
  }
  CHECK(lo > 0);
  CHECK(hi < 1);
  CHECK(std::abs(sum / n - 0.5) < 4 * std::sqrt(1.0 / 12 / n));  // mean of U(0,1), 4 sd
  CHECK(sample_uniform(7, 5, Input::Sp) == sample_uniform(7, 5, Input::Sp));
  CHECK(sample_uniform(7, 5, Input::Sp) != sample_uniform(8, 5, Input::Sp));
  CHECK(sample_uniform(7, 5, Input::Sp) != sample_uniform(7, 5, Input::Sh));
  CHECK(sample_uniform(7, 5, Input::Sp) != sample_uniform(7, 6, Input::Sp));
}

TEST_CASE("The normal quantile inverts Phi and matches tabulated values") {
  // Abramowitz & Stegun table 26.5 / standard tables.
  CHECK(normal_quantile(0.975) == Approx(1.959963984540054).epsilon(1e-14));
  CHECK(normal_quantile(0.5) == Approx(0.0).margin(1e-16));
  CHECK(normal_quantile(1e-10) == Approx(-6.361340902404056).epsilon(1e-13));
  CHECK(normal_quantile(0.84134474606854293) == Approx(1.0).epsilon(1e-13));
  for (double p : {1e-15, 1e-6, 0.01, 0.02425, 0.3, 0.7, 0.97575, 0.999, 1 - 1e-12})
    CHECK(normal_cdf(normal_quantile(p)) == Approx(p).epsilon(1e-12));
}

TEST_CASE("Laws: bands, truncation, scaling and refusals") {
  const Distribution t3 = Distribution::band_normal(10.0, -0.009, 0.0, false);
  CHECK(std::get<NormalLaw>(t3.law).mean == Approx(9.9955));
  CHECK(std::get<NormalLaw>(t3.law).sd == Approx(0.0015));  // half-width 0.0045 = 3 sd
  const Distribution u = Distribution::band_uniform(10.0, 0.0, 0.015);
  CHECK(u.quantile(0.5) == Approx(10.0075));
  CHECK(u.scaled(0.5).quantile(1.0) == Approx(5.0075));
  const Distribution tn = Distribution::truncated_normal(0.0, 1.0, -1.0, 2.0);
  // Median of the truncated law: Φ⁻¹((Φ(−1) + Φ(2))/2).
  CHECK(tn.quantile(0.5) == Approx(normal_quantile((normal_cdf(-1) + normal_cdf(2)) / 2)));
  for (double v : {1e-9, 0.3, 0.999999}) {
    CHECK(tn.quantile(v) >= -1.0);
    CHECK(tn.quantile(v) <= 2.0);
  }
  // Far upper tail: still inside, and the median of [8, 9] is near 8 + 1/8.
  const Distribution tail = Distribution::truncated_normal(0.0, 1.0, 8.0, 9.0);
  CHECK(tail.quantile(0.5) > 8.0);
  CHECK(tail.quantile(0.5) < 8.2);
  CHECK_THROWS_AS(Distribution::normal(0, -1).validate(), InputError);
  CHECK_THROWS_AS(Distribution::uniform(1, 0).validate(), InputError);
  CHECK_THROWS_AS(Distribution::truncated_normal(0, 1, 40, 41).validate(), InputError);
  CHECK_NOTHROW(Distribution::truncated_normal(0, 1, -1, 1).validate());
}

TEST_CASE("A study without spread gives the answer of states.hpp with probability 1") {
  Study st = outer_study();
  const Geometry g = geometry_of(st);
  const Holes h = holes_of(st);
  for (double theta : {0.0005, 0.002, -0.002, 0.01}) {
    st.input(Input::Theta0) = Distribution::fixed(theta);
    const FormingDepth fd = forming_depth(g, h, theta);
    REQUIRE(fd.exists);
    REQUIRE(fd.l < g.l);
    const Outcome expected = wedges_by_lp(g, h, theta) ? Outcome::Wedges : Outcome::TwoPoint;
    const Tally t = run(st, 3, 0, 500);
    CHECK(count(t, expected) == 500);
    CHECK(t.two_points == 500);
    CHECK(t.two_point_min == fd.l);
    CHECK(t.two_point_max == fd.l);
    const Summary s = summarise(st, t);
    const auto& rate = s.outcomes[static_cast<std::size_t>(index(expected))];
    CHECK(rate.probability == 1.0);
    CHECK(s.sensitivity.empty());
    // One sample in detail: the sites are forming_depth's.
    const SampleResult r = evaluate(st, draw(st, 3, 0));
    CHECK(r.active == fd.active);
    CHECK(r.depth == fd.l);
  }
  // Both kinds occur among these tilts (the test is not vacuous).
  CHECK(wedges_by_lp(g, h, 0.01));
  CHECK_FALSE(wedges_by_lp(g, h, 0.0005));
  // Untilted: inserted; beyond the capture window: does not enter.
  st.input(Input::Theta0) = Distribution::fixed(0.0);
  CHECK(count(run(st, 3, 0, 100), Outcome::Inserted) == 100);
  st.capture = 0;
  st.input(Input::Eps0) = Distribution::fixed(0.05);
  const Tally t = run(st, 3, 0, 100);
  CHECK(count(t, Outcome::DoesNotEnter) == 100);
  CHECK(t.no_entry[static_cast<std::size_t>(NoEntry::Offset) - 1] == 100);
}

TEST_CASE("A fixed geometry that cannot be inserted is refused naming the field") {
  Study st = outer_study();
  st.input(Input::Sh) = Distribution::fixed(29.9);  // misfit 0.1 > c1 + c2 = 0.02
  try {
    validate(st);
    FAIL("accepted parts that do not fit");
  } catch (const InputError& e) {
    CHECK_THAT(e.what(), Catch::Contains("cannot be inserted") && Catch::Contains("sh"));
  }
  // With spread, such parts are an outcome instead.
  st.input(Input::Sh) = Distribution::uniform(29.9, 29.98);
  const Tally t = run(st, 1, 0, 2000);
  CHECK(t.no_entry[static_cast<std::size_t>(NoEntry::Parts) - 1] > 0);
  CHECK(t.samples == 2000);
}

TEST_CASE("Wedge probability under normal theta0 equals the normal tail beyond the wedging threshold") {
  Study st = outer_study();
  const Geometry g = geometry_of(st);
  const Holes h = holes_of(st);
  // Thresholds of each tilt sign by bisection on the LP decision.
  const double plus = threshold_tilt(g, h, 0.0005, 0.02);
  const double minus = threshold_tilt(g, h, -0.0005, -0.02);
  INFO("theta* = " << plus << ", " << minus);
  REQUIRE(plus > 0);
  REQUIRE(minus < 0);
  // The states helper's onset search (state_wedging.hpp, its own bisection on
  // the closed form) finds the same tilt for the pair that forms first.
  int onsets = 0;
  for (const TwoPointOnset& o : wedging_onsets(g, h, g.friction, Tilt::Plus))
    if (o.found && o.forms_first) {
      CHECK(o.theta_exact == Approx(plus).epsilon(1e-9));
      ++onsets;
    }
  CHECK(onsets == 1);
  // σ so that the wedge probability is about 5 %.
  const double sigma = plus / 1.96;
  st.input(Input::Theta0) = Distribution::normal(0.0, sigma);
  const double p = normal_cdf(-plus / sigma) + normal_cdf(minus / sigma);
  INFO("p = " << p);
  // Every sample enters and reaches a two-point contact or the target (no
  // third outcome would hide wedges).
  const std::uint64_t n = 200;
  const int repetitions = 200;
  int covered = 0;
  std::uint64_t wedges = 0;
  for (int rep = 0; rep < repetitions; ++rep) {
    const Tally t = run(st, 1000 + static_cast<std::uint64_t>(rep), 0, n);
    REQUIRE(count(t, Outcome::DoesNotEnter) == 0);
    const Summary s = summarise(st, t);
    const Interval w = s.outcomes[static_cast<std::size_t>(index(Outcome::Wedges))].wilson95;
    covered += (w.lo <= p && p <= w.hi) ? 1 : 0;
    wedges += count(t, Outcome::Wedges);
  }
  const double coverage = wilson_coverage(n, p);
  INFO("covered " << covered << " of " << repetitions << "; exact Wilson coverage at n = " << n
                  << ": " << coverage << "; pooled rate " << static_cast<double>(wedges) / static_cast<double>(n * repetitions));
  WARN("Wilson coverage: " << covered << " of " << repetitions << " intervals contain p = " << p
                            << " (exact coverage at n = " << n << ": " << coverage << ")");
  CHECK(covered >= 190);  // ≥ 95 % of 200 (issue 14)
  // And the count is what the interval's exact coverage predicts (3 sd).
  CHECK(std::abs(covered - repetitions * coverage) <=
        3 * std::sqrt(repetitions * coverage * (1 - coverage)));
  // The pooled 40000 samples estimate p itself.
  const Interval pooled = wilson(wedges, n * repetitions, 3.29);  // 99.9 %
  CHECK(pooled.lo <= p);
  CHECK(p <= pooled.hi);
}

TEST_CASE("Shards and threads give the tally of one run bit for bit") {
  const Study st = spread_study();
  const std::uint64_t N = 30000;
  const Tally one = run(st, 11, 0, N, 1);
  // Several outcomes occur, so equality says something.
  int kinds = 0;
  for (auto c : one.outcomes) kinds += c > 0;
  CHECK(kinds >= 4);
  CHECK(run(st, 11, 0, N, 2) == one);
  CHECK(run(st, 11, 0, N, 3) == one);
  for (std::uint64_t parts : {2u, 7u}) {
    Tally merged(st.depth_bins);
    for (std::uint64_t i = parts; i-- > 0;) {  // in reverse order: order does not matter
      const IndexRange r = shard_range(N, i, parts);
      merged.merge(run(st, 11, r.first, r.end, 2));
    }
    CHECK(merged == one);
  }
  CHECK_FALSE(run(st, 12, 0, N, 1) == one);
}

TEST_CASE("Shard ranges cover the samples without overlap") {
  for (std::uint64_t n : {1u, 3u, 10u}) {
    std::uint64_t next = 0;
    for (std::uint64_t i = 0; i < n; ++i) {
      const IndexRange r = shard_range(1001, i, n);
      CHECK(r.first == next);
      next = r.end;
    }
    CHECK(next == 1001);
  }
  CHECK_THROWS_AS(shard_range(10, 3, 3), InputError);
}

TEST_CASE("Wilson interval against a hand computation") {
  // k = 10, n = 100, z = 1.96: centre (0.1 + 0.0192)/1.038416, half-width
  // 1.96/1.038416·sqrt(0.0009 + 0.00009604) (Wilson 1927).
  const Interval w = wilson(10, 100, 1.96);
  const double d = 1 + 1.96 * 1.96 / 100;
  const double c = (0.1 + 1.96 * 1.96 / 200) / d;
  const double hw = 1.96 / d * std::sqrt(0.1 * 0.9 / 100 + 1.96 * 1.96 / 40000);
  CHECK(w.lo == Approx(c - hw));
  CHECK(w.hi == Approx(c + hw));
  CHECK(w.lo == Approx(0.0552).margin(5e-5));  // the textbook value 0.0552 .. 0.1744
  CHECK(w.hi == Approx(0.1744).margin(5e-5));
  const Interval zero = wilson(0, 50);
  CHECK(zero.lo == 0.0);
  CHECK(zero.hi > 0.0);
}

TEST_CASE("Wilson interval: 0 of n has the lower end 0, n of n the upper end 1, exactly") {
  // With k = 0 the + end is z²/(n + z²) and the − end (p̂ + z²/2n − z²/2n)/(1 +
  // z²/n) = 0 in exact arithmetic (Wilson 1927); by symmetry k = n gives
  // [n/(n + z²), 1]. The centre − half-width form printed 3.46945e-18 for 0 of 100.
  const double z = 1.959963984540054, z2 = z * z;
  for (std::uint64_t n : {1ull, 2ull, 3ull, 7ull, 10ull, 50ull, 100ull, 1000ull, 12345ull, 1000000ull, 1ull << 40}) {
    INFO(n);
    const double nn = static_cast<double>(n);
    CHECK(wilson(0, n).lo == 0.0);
    CHECK(wilson(0, n).hi == Approx(z2 / (nn + z2)).epsilon(1e-13));
    CHECK(wilson(n, n).hi == 1.0);
    CHECK(wilson(n, n).lo == Approx(nn / (nn + z2)).epsilon(1e-13));
  }
  // A small lower end keeps its digits: 1 of 10^6 against centre − half-width
  // in long double (64-bit mantissa: the cancellation there costs 2 digits of 19).
  const long double n = 1e6L, p = 1 / n, zl = z;
  const long double d = 1 + zl * zl / n, centre = (p + zl * zl / (2 * n)) / d;
  const long double half = zl / d * std::sqrt(p * (1 - p) / n + zl * zl / (4 * n * n));
  CHECK(wilson(1, 1000000).lo == Approx(static_cast<double>(centre - half)).epsilon(1e-13));
}

TEST_CASE("Tally::check accepts what run() counts and refuses every broken relation, naming it") {
  const Study st = spread_study();
  const Tally one = run(st, 3, 0, 4000, 1);
  CHECK_NOTHROW(one.check(st));
  for (std::uint64_t i = 0; i < 5; ++i) {  // shards too, the empty one of 4000 in 5000 included
    const IndexRange r = shard_range(4000, i, 5000);
    CHECK_NOTHROW(run(st, 3, r.first, r.end, 1).check(st));
  }
  // Every outcome occurs (each relation below is exercised).
  for (Outcome o : kAllOutcomes) REQUIRE(count(one, o) > 0);
  const auto at = [](auto& counts, auto which) -> auto& { return counts[static_cast<std::size_t>(index(which))]; };
  std::size_t bin = 0;  // a depth bin holding wedges
  while (one.depth_wedges[bin] == 0) ++bin;
  REQUIRE(one.by_bin[0][3][1] > 0);  // inserted samples in sp's fourth decile
  const std::vector<std::pair<std::string, std::function<void(Tally&)>>> broken = {
      // The outcomes partition the samples.
      {"tally.outcomes", [&](Tally& t) { ++at(t.outcomes, Outcome::Inserted); }},
      // A wedge is a two-point contact: moving a count from inserted to wedges breaks two_points.
      {"tally.two_points", [&](Tally& t) { --at(t.outcomes, Outcome::Inserted), ++at(t.outcomes, Outcome::Wedges); }},
      // Each sample that does not enter has one reason.
      {"tally.no_entry", [](Tally& t) { ++t.no_entry[0]; }},
      // The wedging histogram counts the wedges (and the other the sliding contacts).
      {"tally.depth_wedges", [&](Tally& t) { --t.depth_wedges[bin], ++t.depth_no_wedge[bin]; }},
      {"tally.depth_target", [](Tally& t) { ++t.depth_target[0]; }},
      // A decile count beyond the samples (the sum of 1e300 read as a count), and one moved
      // across outcomes so that the deciles no longer count the outcomes.
      {"tally.by_bin[0] (sp): a count of", [&](Tally& t) { t.by_bin[0][3][1] = one.samples + 1; }},
      {"tally.by_bin[0] (sp): its deciles count", [&](Tally& t) { --t.by_bin[0][3][1], ++t.by_bin[0][3][2]; }},
      // A fixed input (sh) has no deciles.
      {"tally.by_bin[1] (sh)", [](Tally& t) { t.by_bin[1][0][1] = 1; }},
      // The two-point depth lies in [0, depth range] and in the histogram's end bins.
      {"tally.two_point_min/max", [](Tally& t) { t.two_point_min = -1; }},
      {"tally.two_point_min/max", [](Tally& t) { t.two_point_max = 40.5; }},
      {"tally.two_point_min/max", [](Tally& t) { t.two_point_min = t.two_point_max; }},
      // No insertion counts without a [compliance].
      {"tally.verdicts", [](Tally& t) { t.verdicts[0] = 1; }},
  };
  for (const auto& [needle, breaks] : broken) {
    Tally t = one;
    breaks(t);
    INFO(needle);
    CHECK_THROWS_WITH(t.check(st), Catch::Contains(needle));
  }
  // One range of sample counts (parse.hpp: kMaxSamples = 2^53): a study or a
  // range beyond it is refused (the range of 2^64 - 1 samples ran none: the
  // chunk count wrapped to 0, an empty tally and Wilson [0, 1]).
  Study many = st;
  many.samples = kMaxSamples + 1;
  CHECK_THROWS_WITH(validate(many), Catch::Contains("samples: must be a whole number from 1 to 9007199254740992"));
  CHECK_THROWS_AS(run(st, 3, 0, ~std::uint64_t{0}), InputError);
  // Jams only when a wrench says what is applied.
  Study no_wrench = st;
  no_wrench.has_wrench = false;
  CHECK_THROWS_WITH(one.check(no_wrench), Catch::Contains("jams counted in a study without a [wrench]"));
}

TEST_CASE("The sensitivity ranks the input that decides the outcome first") {
  Study st = outer_study();
  st.input(Input::Theta0) = Distribution::normal(0.0, 0.004);  // decides wedging
  st.input(Input::Mu) = Distribution::uniform(0.19, 0.21);     // barely matters
  st.input(Input::Eps0) = Distribution::uniform(-0.001, 0.001);  // inside the capture: no effect
  const Summary s = summarise(st, run(st, 5, 0, 20000, 2));
  REQUIRE(s.sensitivity.size() == 3);
  CHECK(s.sensitivity[0].input == Input::Theta0);
  CHECK(s.sensitivity[0].failure > 0.3);
  // θ0's effect is U-shaped (both tails wedge): a linear/logistic slope would
  // miss it; the decile rates do not.
  const auto& bins = s.sensitivity[0].bins;
  const auto rate = [](const InputSensitivity::Bin& b) {
    return double(b.outcomes[static_cast<std::size_t>(index(Outcome::Wedges))]) / double(b.samples);
  };
  CHECK(rate(bins[0]) > 0.5);
  CHECK(rate(bins[9]) > 0.5);
  CHECK(rate(bins[5]) < 0.1);
  for (std::size_t k = 1; k < s.sensitivity.size(); ++k)
    CHECK(std::abs(s.sensitivity[k].failure) < 0.01);
}

TEST_CASE("The two-contact closed form on the hot path agrees with the LP on sampled states") {
  Study st = outer_study();
  st.input(Input::Sp) = Distribution::uniform(29.97, 30.03);
  st.input(Input::Sh) = Distribution::uniform(29.97, 30.03);
  st.input(Input::R1Hole) = Distribution::uniform(5.005, 5.03);
  st.input(Input::R2Hole) = Distribution::uniform(5.005, 5.03);
  st.input(Input::R1Peg) = Distribution::uniform(4.9, 5.0);
  st.input(Input::Theta0) = Distribution::uniform(-0.02, 0.02);
  st.input(Input::Mu) = Distribution::uniform(0.05, 0.8);
  int compared = 0, wedging = 0;
  for (std::uint64_t i = 0; i < 5000; ++i) {
    const SampleInputs in = draw(st, 21, i);
    const SampleResult r = evaluate(st, in);
    if (!r.two_point) continue;
    Geometry g;
    g.sp = in[Input::Sp], g.sh = in[Input::Sh], g.r1 = in[Input::R1Peg], g.r2 = in[Input::R2Peg];
    g.friction.mu = in[Input::Mu], g.l = r.depth;
    const Holes h{in[Input::R1Hole], in[Input::R2Hole]};
    std::vector<FrictionContact> cs;
    const double theta = in[Input::Theta0];
    const FormingDepth fd = forming_depth(g, h, theta);
    for (Site s : kAllSites)
      if (r.active.contains(s)) {
        const SiteState at = site_state(g, h, Pose{fd.x0, fd.l, theta}, s);
        cs.push_back({std::string(site_name(s)), at.p_OC, at.n, g.friction.mu});
      }
    REQUIRE(cs.size() == 2);
    CHECK(r.can_wedge == wedging_test(cs).possible);
    CHECK(r.can_wedge == state_wedging(g, h, g.friction, Pose{fd.x0, fd.l, theta}, r.active, false).result.possible);
    ++compared;
    wedging += r.can_wedge;
  }
  INFO(compared << " states, " << wedging << " wedging");
  CHECK(compared > 1000);
  CHECK(wedging > 100);
  CHECK(compared - wedging > 100);
}

// ---------------------------------------------------------------- laws and shared rules

namespace {
// The uniform of stream position k by tolerance.hpp's rule, straight from the
// Philox block (sample, k / 2): the top 52 bits of words 2(k mod 2), 2(k mod 2)+1.
double stream_uniform(std::uint64_t seed, std::uint64_t sample, std::uint32_t k) {
  const auto w = philox4x32_10({static_cast<std::uint32_t>(sample), static_cast<std::uint32_t>(sample >> 32),
                                k / 2, 0u},
                               {static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)});
  const std::size_t j = 2 * (k % 2);
  const std::uint64_t bits = ((std::uint64_t{w[j]} << 32) | w[j + 1]) >> 12;
  return (static_cast<double>(bits) + 0.5) / 4503599627370496.0;
}
}  // namespace

TEST_CASE("draw_laws draws every law of an odd count, the last from the first half of its block") {
  // Three uniform laws on [0, 10]: value = 10·u at each stream position.
  const std::vector<Distribution> laws(3, Distribution::uniform(0.0, 10.0));
  std::vector<double> value(3, -1.0);
  std::vector<std::uint8_t> bin(3, 99);
  draw_laws(laws, 11, 4, value, bin);
  for (std::uint32_t k = 0; k < 3; ++k) {
    const double u = stream_uniform(11, 4, k);
    CHECK(value[k] == 10 * u);
    CHECK(bin[k] == static_cast<std::uint8_t>(std::floor(10 * u)));
  }
  // A fixed law between them keeps its value and bin 0; the others are unmoved.
  std::vector<Distribution> mixed = laws;
  mixed[1] = Distribution::fixed(2.5);
  draw_laws(mixed, 11, 4, value, bin);
  CHECK(value[1] == 2.5);
  CHECK(bin[1] == 0);
  CHECK(value[2] == 10 * stream_uniform(11, 4, 2));
  // The study's draw is the same rule over its twelve inputs.
  const Study st = spread_study();
  const SampleInputs in = draw(st, 11, 4);
  CHECK(in[Input::Theta0] == st.input(Input::Theta0).quantile(stream_uniform(11, 4, index(Input::Theta0))));
  CHECK(in[Input::WrenchY] == 4 * stream_uniform(11, 4, index(Input::WrenchY)) - 2);
}

TEST_CASE("The laws' table names each law once and reads back what it writes") {
  CHECK(std::vector<std::string_view>(kLawNames.begin(), kLawNames.end()) ==
        std::vector<std::string_view>{"fixed", "normal", "uniform"});
  // Each law written and read again through its own keys gives the same law.
  for (const Distribution& d :
       {Distribution::fixed(1.5), Distribution::normal(0.2, 0.05),
        Distribution::truncated_normal(0.2, 0.05, 0.1, 0.4), Distribution::uniform(-1.0, 3.0)}) {
    std::map<std::string, std::vector<double>, std::less<>> keys;
    d.write({[&](std::string_view k, double v) { keys[std::string(k)] = {v}; },
             [&](std::string_view k, double lo, double hi) { keys[std::string(k)] = {lo, hi}; }});
    const LawReader reader{
        [&](std::string_view k) { return keys.at(std::string(k)).at(0); },
        [&](std::string_view k) -> std::optional<std::pair<double, double>> {
          const auto it = keys.find(k);
          if (it == keys.end()) return std::nullopt;
          return std::pair{it->second.at(0), it->second.at(1)};
        }};
    const auto again = read_law(d.name(), reader);
    REQUIRE(again);
    CHECK(again->origin == d.origin);
    for (double u : {kUniformMin, 0.1, 0.5, 0.93, kUniformMax}) CHECK(again->quantile(u) == d.quantile(u));
    CHECK(again->low() == d.low());
    CHECK(again->high() == d.high());
  }
  CHECK(Distribution::truncated_normal(0.2, 0.05, 0.1, 0.4).origin == "truncated normal");
  CHECK_FALSE(read_law("band", {}));  // a band is a reading of the study file, not a law
  CHECK_FALSE(read_law("gauss", {}));
  // The untruncated normal's ends: the quantiles of the stream's extreme uniforms.
  const Distribution n = Distribution::normal(1.0, 2.0);
  CHECK(n.low() == 1.0 + 2.0 * normal_quantile(0x1p-53));
  CHECK(n.high() == 1.0 + 2.0 * normal_quantile(1 - 0x1p-53));
}

TEST_CASE("A sample's parts do not enter exactly when parts.hpp's validate refuses them") {
  // Holes 10.02 / 2 on a 30 mm pitch, pins 10 / 2: c1 + c2 = 0.02 (docs/getting-started.md "Default geometry").
  Geometry g;
  g.sp = 30.0, g.r1 = 5.0, g.r2 = 5.0, g.friction.mu = 0.2, g.l = 5.0;
  const Holes h{5.01, 5.01};
  // |Sh − Sp| ≤ 0.02 fits; beyond it does not (by hand: c1 + c2 = 2·0.01).
  struct Case {
    double sh;
    Holes holes;
    FitFault fault;
  };
  for (const Case& c : {Case{30.015, h, FitFault::None}, Case{29.985, h, FitFault::None},
                        Case{30.03, h, FitFault::Misfit}, Case{29.97, h, FitFault::Misfit},
                        Case{30.0, Holes{5.0, 5.01}, FitFault::LeftHole},
                        Case{30.0, Holes{5.01, 4.9}, FitFault::RightHole},
                        Case{10.02, h, FitFault::HolesOverlap}}) {
    INFO("sh = " << c.sh << ", R1 = " << c.holes.R1 << ", R2 = " << c.holes.R2);
    Geometry at = g;
    at.sh = c.sh;
    CHECK(fit_fault(at, c.holes) == c.fault);
    bool refused = false;
    try {
      validate(at, c.holes);
    } catch (const InputError&) {
      refused = true;
    }
    CHECK(refused == (c.fault != FitFault::None));
    // The same parts as one tolerance sample, untilted and centred.
    Study st = outer_study();
    st.input(Input::Sh) = Distribution::fixed(c.sh);
    st.input(Input::R1Hole) = Distribution::fixed(c.holes.R1);
    st.input(Input::R2Hole) = Distribution::fixed(c.holes.R2);
    st.input(Input::Eps0) = Distribution::fixed(0.5 * (c.sh - 30.0));  // the centre of the fit
    const SampleResult r = evaluate(st, draw(st, 1, 0));
    CHECK((r.no_entry == NoEntry::Parts) == refused);
  }
}

TEST_CASE("The chamfer wall rule reads the same for one part and for a study's laws") {
  Geometry g;
  g.sp = 30.0, g.sh = 30.0, g.r1 = 5.0, g.r2 = 5.0, g.friction.mu = 0.2, g.l = 5.0;
  const Holes h{5.25, 5.25};
  // The wall between the holes is 30 − 2·5.25 = 19.5 (exact): a width of 9.75 leaves none.
  CHECK_NOTHROW(validate(g, h, Chamfer{9.74, 0.7}));
  CHECK_THROWS_WITH(validate(g, h, Chamfer{9.75, 0.7}),
                    Catch::Equals("chamfer: width 9.75 leaves no wall between the holes: 2 x width "
                                  "must be < sh - R1 - R2 = 19.5"));
  // A study takes the smallest wall its laws can draw: Sh ≥ 29.5, R ≤ 5.25 → 19.
  Study st = outer_study();
  st.input(Input::Sh) = Distribution::uniform(29.5, 30.5);
  st.input(Input::R1Hole) = Distribution::uniform(5.125, 5.25);
  st.input(Input::R2Hole) = Distribution::uniform(5.125, 5.25);
  st.compliance = StudyCompliance{10, 1e4, 50, 9.5, 0.7, 10, 100, 10};
  CHECK_THROWS_WITH(validate(st), Catch::Equals("compliance.chamfer: width 9.5 leaves no wall between "
                                                "the holes: 2 x width must be < sh - R1 - R2 = 19 "
                                                "(at the laws' ends)"));
  st.compliance->chamfer_width = 9.25;
  CHECK_NOTHROW(validate(st));
  // The insertion model's tilt limit, the one constant of parts.hpp.
  st.input(Input::Theta0) = Distribution::uniform(-kInsertionTiltLimit, 0.0);
  CHECK_THROWS_WITH(validate(st), Catch::StartsWith("theta0: the tilt can reach 0.2 rad"));
}
