// Tolerance studies of a row of pegs (tolerance_rows.hpp): one peg with only
// its hole's radius random against Whitney's wedging condition solved by hand
// and the law's CDF; two pegs against the two-peg code (states_at_depth of
// state_wedging.hpp) sample by sample, and against the two-peg study's own
// draws within their sampling error; threads and splits exact; the study
// file's refusals naming the entry.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "dualpeg/errors.hpp"
#include "dualpeg/io/tolerance_study.hpp"
#include "dualpeg/state_wedging.hpp"
#include "dualpeg/tolerance_rows.hpp"

using namespace dualpeg;

namespace {

// The outcome of two pegs by the two-peg code (parts.hpp, state_wedging.hpp),
// classified by tolerance_rows.hpp's definitions.
RowOutcome pair_outcome(const Parts& g, const Holes& h, Friction f, double l) {
  try {
    validate(g);
    validate(g, h);
  } catch (const InputError&) {
    return RowOutcome::DoesNotEnter;
  }
  const DepthStates d = states_at_depth(g, h, f, l, false);
  bool contact = false, wedges = false;
  for (const TiltState& t : d.tilts) {
    contact = contact || t.largest.limit == TiltLimit::Contact;
    wedges = wedges || t.wedging.result.possible;
  }
  return wedges ? RowOutcome::Wedges : contact ? RowOutcome::TwoPoint : RowOutcome::NoTwoPoint;
}

// Two pegs of radius ≈ 5 at −15 and 15 + δ, holes at −15 and 15 + δ'.
RowStudy two_pegs(double pitch_sd) {
  RowStudy st = row_study(2);
  st.inputs[st.peg_x(0)] = Distribution::fixed(-15.0);
  st.inputs[st.peg_x(1)] = pitch_sd > 0 ? Distribution::normal(15.0, pitch_sd) : Distribution::fixed(15.0);
  st.inputs[st.hole_x(0)] = Distribution::fixed(-15.0);
  st.inputs[st.hole_x(1)] = Distribution::normal(15.0, 0.01);
  for (int i = 0; i < 2; ++i) {
    st.inputs[st.peg_r(i)] = Distribution::uniform(4.9955, 5.0);
    st.inputs[st.hole_R(i)] = Distribution::uniform(5.0, 5.02);
  }
  st.inputs[st.mu()] = Distribution::uniform(0.1, 0.3);
  st.inputs[st.depth()] = Distribution::uniform(0.5, 8.0);
  return st;
}

}  // namespace

TEST_CASE("one peg, only the hole's radius random: Whitney's wedging rule and the law's CDF", "[rows]") {
  // By hand (tests/python/test_rows.py derives the pose): in the two-point
  // state of tilt "+" at depth l (of P's origin) the tilt θ satisfies
  // l = (2R cos θ − r(1 + cos²θ)) / sin θ, and the mouth contact's height
  // along the peg is L = (2R − 2r cos θ) / sin θ; the state wedges iff
  // L ≤ μd and θ ≤ atan μ + atan(L/d), d = 2r (Whitney 1982). Eliminating R:
  // L cos θ − r sin θ = l. At fixed l a larger hole tilts further, and L =
  // (l + r sin θ)/cos θ grows with θ, so the state wedges iff R ≤ R_w, where
  // at L = μd: θ_w = acos(l / √(L² + r²)) − atan2(r, L) and
  // R_w = (L sin θ_w + 2r cos θ_w)/2. Tilt "−" is the mirror image. Every
  // sample reaches contact (l² > 2r(R − r) for every R drawn), so
  // P(wedges) = P(R ≤ R_w) = (R_w − lo)/(hi − lo) for R uniform on [lo, hi].
  const double r = 5.0, l = 2.0, mu = 0.25, lo = 5.01, hi = 5.2;
  const double L = mu * 2 * r;
  const double theta_w = std::acos(l / std::hypot(L, r)) - std::atan2(r, L);
  const double R_w = (L * std::sin(theta_w) + 2 * r * std::cos(theta_w)) / 2;
  REQUIRE(theta_w <= std::atan(mu) + std::atan(L / (2 * r)));  // the second condition holds there
  REQUIRE(l * l > 2 * r * (hi - r));
  REQUIRE((R_w > lo && R_w < hi));

  RowStudy st = row_study(1);
  st.inputs[st.peg_x(0)] = Distribution::fixed(0.0);
  st.inputs[st.peg_r(0)] = Distribution::fixed(r);
  st.inputs[st.hole_x(0)] = Distribution::fixed(0.0);
  st.inputs[st.hole_R(0)] = Distribution::uniform(lo, hi);
  st.inputs[st.mu()] = Distribution::fixed(mu);
  st.inputs[st.depth()] = Distribution::fixed(l);
  const std::uint64_t n = 20000, seed = 7;
  // Sample by sample: wedges iff the drawn R is at most R_w.
  std::uint64_t below = 0;
  Row row;
  for (std::uint64_t i = 0; i < n; ++i) {
    const RowSample in = draw(st, seed, i);
    const double R = in.value[st.hole_R(0)];
    below += R <= R_w;
    if (std::abs(R - R_w) < 1e-9) continue;  // too close to the edge to ask
    sample_row(st, in, row);
    const RowSampleResult res = evaluate(row, Friction{mu}, l);
    INFO("R = " << R << ", R_w = " << R_w);
    REQUIRE(res.outcome == (R <= R_w ? RowOutcome::Wedges : RowOutcome::TwoPoint));
    REQUIRE(res.tilts[0].limit == TiltLimit::Contact);
    REQUIRE(res.tilts[0].can_wedge == res.tilts[1].can_wedge);
  }
  const RowTally t = run(st, seed, 0, n, 2);
  const RowSummary s = summarise(st, t);
  const RowOutcomeRate wedges = s.outcomes[static_cast<std::size_t>(index(RowOutcome::Wedges))];
  CHECK(wedges.count == below);
  CHECK(s.outcomes[static_cast<std::size_t>(index(RowOutcome::TwoPoint))].count == n - below);
  // The probability against the CDF: inside the Wilson interval at z = 3.29 (99.9 %).
  const double p = (R_w - lo) / (hi - lo);
  const Interval wide = wilson(wedges.count, n, 3.2905267314919255);
  CHECK((wide.lo < p && p < wide.hi));
  // The one input with spread, named as the study file names it.
  REQUIRE(s.sensitivity.size() == 1);
  CHECK(row_input_name(s.sensitivity[0].input, 1) == "hole1.R");
  CHECK(s.sensitivity[0].failure > 0.5);  // R decides the outcome (a step inside one decile)
}

TEST_CASE("two pegs: each sample's outcome is the two-peg code's on the same parts", "[rows]") {
  // The pegs fixed at ∓15 (their frame's origin midway, as the two-peg code
  // puts it); the holes' frame is free (a translation of H only shifts x0),
  // so the right hole's random axis is a random hole pitch Sh = x2 − x1.
  const RowStudy st = two_pegs(0);
  validate(st);
  std::array<int, kRowOutcomes> seen{};
  Row row;
  for (std::uint64_t i = 0; i < 10000; ++i) {
    const RowSample in = draw(st, 11, i);
    sample_row(st, in, row);
    const double mu = in.value[st.mu()], l = in.value[st.depth()];
    Parts g;
    g.r1 = row.pegs[0].r, g.r2 = row.pegs[1].r;
    g.sp = row.pegs[1].x - row.pegs[0].x, g.sh = row.holes[1].x - row.holes[0].x;
    const Holes h{row.holes[0].R, row.holes[1].R};
    const RowOutcome want = pair_outcome(g, h, Friction{mu}, l);
    const RowSampleResult got = evaluate(row, Friction{mu}, l);
    INFO("sample " << i << ": sh = " << g.sh << ", l = " << l);
    REQUIRE(outcome_name(got.outcome) == outcome_name(want));
    if (want != RowOutcome::DoesNotEnter) {
      const DepthStates d = states_at_depth(g, h, Friction{mu}, l, false);
      for (std::size_t k = 0; k < 2; ++k) {
        REQUIRE(got.tilts[k].limit == d.tilts[k].largest.limit);
        REQUIRE(got.tilts[k].active == row_sites(d.tilts[k].largest.active));
      }
    }
    ++seen[static_cast<std::size_t>(index(want))];
  }
  // Every outcome occurs (the laws reach each).
  for (RowOutcome o : kAllRowOutcomes) CHECK(seen[static_cast<std::size_t>(index(o))] >= 10);
}

TEST_CASE("two pegs: the row study's probabilities are the two-peg study's, within sampling error", "[rows]") {
  // The two-peg study draws Sp and Sh, and puts its pegs at ∓Sp/2: one draw
  // moves both pegs. A row study's entries are independent, so the same draw
  // cannot be reproduced: here the left peg and hole are fixed at −15 and the
  // right ones at 15 + (Sp − 30), 15 + (Sh − 30), with the two-peg laws of
  // Sp, Sh shifted, so the pitches have the two-peg laws. The pegs' frame is
  // then off-centre by (Sp − 30)/2 (σ = 2 µm, a depth change below 1e-7):
  // the two probabilities must agree within their sampling error, not bit
  // for bit. The two-peg side: dualpeg::draw of the two-peg Study, judged by
  // the two-peg code (pair_outcome).
  const double sd = 0.004;
  Study pair;
  pair.input(Input::Sp) = Distribution::normal(30.0, sd);
  pair.input(Input::Sh) = Distribution::normal(30.0, 0.01);
  for (Input i : {Input::R1Peg, Input::R2Peg}) pair.input(i) = Distribution::uniform(4.9955, 5.0);
  for (Input i : {Input::R1Hole, Input::R2Hole}) pair.input(i) = Distribution::uniform(5.0, 5.02);
  pair.input(Input::Mu) = Distribution::uniform(0.1, 0.3);
  pair.input(Input::Depth) = Distribution::uniform(0.5, 8.0);
  for (Input i : {Input::Eps0, Input::Theta0, Input::WrenchX, Input::WrenchY}) pair.input(i) = Distribution::fixed(0);
  const std::uint64_t n = 20000;
  std::array<std::uint64_t, kRowOutcomes> pair_counts{};
  for (std::uint64_t i = 0; i < n; ++i) {
    const SampleInputs in = draw(pair, 5, i);
    Parts g;
    g.sp = in[Input::Sp], g.sh = in[Input::Sh], g.r1 = in[Input::R1Peg], g.r2 = in[Input::R2Peg];
    ++pair_counts[static_cast<std::size_t>(
        index(pair_outcome(g, {in[Input::R1Hole], in[Input::R2Hole]}, Friction{in[Input::Mu]}, in[Input::Depth])))];
  }
  RowStudy row = two_pegs(sd);
  const RowTally t = run(row, 5, 0, n, 2);
  for (RowOutcome o : kAllRowOutcomes) {
    const auto k = static_cast<std::size_t>(index(o));
    const double p1 = static_cast<double>(pair_counts[k]) / n, p2 = static_cast<double>(t.outcomes[k]) / n;
    const double p = (p1 + p2) / 2;
    // Two independent proportions: |p1 − p2| within 4 standard errors.
    INFO(outcome_name(o) << ": two-peg " << p1 << ", row " << p2);
    CHECK(std::abs(p1 - p2) <= 4 * std::sqrt(p * (1 - p) * 2 / n) + 1e-12);
    CHECK(pair_counts[k] > 50);  // every outcome is exercised
  }
}

TEST_CASE("row study: threads and any split of the samples give the same tally", "[rows]") {
  const RowStudy st = two_pegs(0.004);
  const RowTally one = run(st, 3, 0, 9000, 1);
  CHECK(run(st, 3, 0, 9000, 2) == one);
  RowTally split = run(st, 3, 0, 4097, 1);
  split.merge(run(st, 3, 4097, 9000, 2));
  CHECK(split == one);
  CHECK(one.samples == 9000);
  CHECK_FALSE(run(st, 4, 0, 9000, 1) == one);  // another seed draws other parts
}

TEST_CASE("row study: refusals name the entry", "[rows]") {
  const auto refusal = [](const std::string& text) {
    try {
      io::parse_any_study_toml(text, "s.toml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string pegs =
      "[[peg]]\nx = -15.0\nr = 5.0\n[[peg]]\nx = 15.0\nr = 5.0\n"
      "[[hole]]\nx = -15.0\nR = 5.02\n[[hole]]\nx = 15.0\nR = 5.02\n";
  const std::string top = "mu = 0.2\ndepth = 2.0\n";
  CHECK(std::holds_alternative<RowStudy>(io::parse_any_study_toml(top + pegs, "s.toml")));
  CHECK(refusal(top + "sp = 30.0\n" + pegs).starts_with("s.toml:3: sp: a key of a study of two pegs"));
  CHECK(refusal(top + "theta0 = 0.01\n" + pegs).find("insertion of rows is not yet available") != std::string::npos);
  CHECK(refusal(top + "[compliance]\nkx = 1\n" + pegs).find("insertion of rows is not yet available") !=
        std::string::npos);
  // Laws that can draw a radius ≤ 0, on the entry's own line.
  std::string bad = pegs;
  bad.replace(bad.find("r = 5.0\n[[hole]]"), 7, "r = { dist = \"normal\", mean = 5.0, sd = 1.0 }");
  CHECK(refusal(top + bad).starts_with("s.toml:8: peg2.r: a radius must be > 0"));
  bad = pegs;
  bad.replace(bad.rfind("x = 15.0"), 8, "x = { dist = \"uniform\", lo = 3, hi = 2 }");
  CHECK(refusal(top + bad).starts_with("s.toml:13: hole2.x:"));
  // Fixed parts that cannot be assembled: validate(Row)'s entry.
  bad = pegs;
  bad.replace(bad.rfind("x = 15.0"), 8, "x = -5.0");
  CHECK(refusal(top + bad).starts_with("s.toml:13: hole2.x = -5 overlaps hole1"));
  CHECK(refusal(top + pegs + "chamfer = 0.1\n").starts_with("s.toml:15: hole2.chamfer:"));
  CHECK(refusal(top + "[[peg]]\nx = 0.0\n[[hole]]\nx = 0.0\nR = 3.0\n").starts_with("s.toml:3: peg1.r: missing"));
  CHECK(refusal("depth = 2.0\n" + pegs).starts_with("s.toml: mu: missing"));
  // What takes only studies of two pegs says that a row runs whole.
  CHECK(refusal("x") != "accepted");
  try {
    io::parse_study_toml(top + pegs, "s.toml");
    FAIL("a row study read as a study of two pegs");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find(io::kRowStudyNotHere) != std::string::npos);
  }
  // The library's own check names the field.
  RowStudy st = row_study(2);
  try {
    validate(st);
    FAIL("radius 0 accepted");
  } catch (const InputError& e) {
    CHECK(e.field() == "peg1.r");
  }
  CHECK(row_input_name(static_cast<int>(st.hole_x(1)), 2) == "hole2.x");
  CHECK(row_input_name(static_cast<int>(st.depth()), 2) == "depth");
}
