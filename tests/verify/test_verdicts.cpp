// Every verdict the checker gives on the paper, with the reason from our own
// hand derivation (docs/paper-reading.md; frame: M = z·Fx − x·Fz, ↶+, contact
// column (n, −μ, z·n + μ·x)). Never copied from the checker's output.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "dualpeg/errors.hpp"
#include "dualpeg/verify/checker.hpp"
#include "dualpeg/verify/numeric.hpp"
#include "dualpeg/verify/report.hpp"

using namespace dualpeg::verify;

namespace {
const std::string kDir = std::string(DUALPEG_SOURCE_DIR) + "/derivations";

const CheckReport& report() {
  static const CheckReport rep = [] {
    auto files = load_derivations(kDir);
    CheckReport r = check(files);
    r.numeric = cross_check(files, r, 10000);
    return r;
  }();
  return rep;
}

const StepResult& step(const std::string& id) {
  const StepResult* r = report().find(id);
  if (!r) FAIL("no step " << id);
  return *r;
}
}  // namespace

// The failing steps, each with the hand reason.
TEST_CASE("the paper's errors are exactly the ones found by hand") {
  const std::map<std::string, std::string> wrong = {
      // One-point contact has the single contact f1: ΣFz = Fz − μ f1; the print adds −μ f2.
      {"eq:2", ""},
      // r_c = Sp/2 + r is meant; the print has r: (r_a + μ r_b) f1 − μ r_c f2.
      {"2.3:M-arms", ""},
      // ↷+ stated, but M − f1 r_a − … is what ↶+ gives for f1 at the mouth (z = −l).
      {"conv:2.4", ""},
      {"conv:2.5", ""},
      // μ r f2 where μ r_c f2 = μ(Sp/2 − r) f2 is meant (and (18) repeats it).
      {"2.5:M-arms", ""},
      {"eq:18", ""},
      // Y(1/μ) of (19) = Sp/d − 1 for every k, so −Y(1/μ) = 1 − Sp/d, not Sp/d − 1.
      {"def:2.5:gamma", ""},
      // f4 = q f2: the f2 term is (μ r_c − μ q r_f) f2; the q is missing, and the
      // substitution line carries it on.
      {"eq:22", ""},
      {"2.6:subst", ""},
      // Y(±1/μ) of (23) has 2(1−q)/(1+q)·Sp/(4r) resp. 2(1−k)/(1+k)·Sp/(4r): the print
      // has Sp/(4r) (factor 2); γ also carries the sign of +Y(1/μ).
      {"def:2.6:gamma", ""},
      {"def:2.6:alpha", ""},
      // With γ as printed the apexes are not at (1/μ, −γ), (−1/μ, γ).
      {"claim:3.4.2", ""},
      {"claim:3.4.3", ""},
  };
  std::set<std::string> failing;
  for (const auto& r : report().steps)
    if (!r.holds) failing.insert(r.id);
  std::set<std::string> expected;
  for (const auto& [id, _] : wrong) expected.insert(id);
  CHECK(failing == expected);
}

TEST_CASE("rows hold: each is the model row of its mode (hand: contacts of paper-reading.md)") {
  // (1) Fx + f1; (4) Fx − f1 + f2; (5)/(9) Fz − μ(f1 + f2); (8) Fx + f1 − f2.
  for (const char* id : {"eq:1", "eq:4", "eq:5", "eq:8", "eq:9"}) CHECK(step(id).holds);
  // ↶+ rows: 2.2 f1 left inner tip (arm r_a = 0), 2.3 f1 left outer mouth (−l f1 − μ f1(Sp/2+r)).
  CHECK(step("2.2:M-row").holds);
  CHECK(step("eq:10").holds);
  // 2.4/2.5 rows are ↶+ rows although ↷+ is printed: they hold, the convention fails.
  CHECK(step("2.4:M-row").holds);
  CHECK(step("2.5:M-row").holds);
  CHECK(step("2.6:M-row").holds);
  CHECK(step("conv:2.2").holds);
  CHECK(step("conv:2.3").holds);
  // ↷+ would flip every contact moment: the mouth contact f1 would need z = +l.
  CHECK(step("conv:2.4").note.find("z = l") != std::string::npos);
}

TEST_CASE("arms match the contact sites") {
  // 2.2: r_a = 0 (f1 at the tip), r_b = r_d = Sp/2 − r, r_c = l; 2.3: r_a = l, r_b = r_c = Sp/2 + r;
  // 2.4: r_a = l, r_c = Sp/2 − r, r_b = r_d = Sp/2 + r; 2.5 and 2.6 as printed.
  for (const char* id : {"2.2:arms", "2.3:arms", "2.4:arms", "2.5:arms", "2.6:arms"})
    CHECK(step(id).holds);
}

TEST_CASE("inheritance after each failing step") {
  // Fz = μ f1 is right although (2) is not.
  CHECK(step("2.1:Fz").holds);
  CHECK(step("2.1:Fz").inheritance == "recovers");
  // The 2.3 substitution uses μ r_c again.
  CHECK(step("2.3:subst").holds);
  CHECK(step("2.3:subst").inheritance == "recovers");
  // (18) repeats the μ r of the line before it.
  CHECK(step("eq:18").inheritance == "inherits");
  // The 2.5 substitution uses μ r_c.
  CHECK(step("2.5:subst").holds);
  CHECK(step("2.5:subst").inheritance == "recovers");
  // 2.6: the substitution keeps the missing q; B = (r_c − q r_f)/(2(1+q)) has it back.
  CHECK(step("2.6:subst").inheritance == "inherits");
  CHECK(step("def:2.6:B").holds);
  CHECK(step("def:2.6:B").inheritance == "recovers");
  // With γ = 1 − Sp/d (the 2.4 meaning) the 3.4.2 apexes are right: the claim inherits.
  CHECK(step("claim:3.4.2").inheritance == "inherits");
  // 3.4.3: the − tilt's apex has r1 ↔ r2 exchanged, so even the corrected γ misses
  // (−1/μ, γ) unless r1 = r2: not only inherited.
  CHECK(step("claim:3.4.3").inheritance == "new error");
}

TEST_CASE("closed forms and the other definitions hold") {
  // (7) Y = μ[Sp/d − λ − 1]X + λ, (11) −μ[Sp/(2r) + λ + 1]X + λ, (15), (19), (23), (3) X = −1/μ.
  for (const char* id : {"eq:3", "eq:7", "eq:11", "eq:15", "eq:19", "eq:23"}) CHECK(step(id).holds);
  // α (2.4) = Y(−1/μ) = Sp/d + 2λ + 1; γ (2.4) = −Y(1/μ) = ((k−1)/(k+1))Sp/d + 1.
  CHECK(step("def:2.4:alpha").holds);
  CHECK(step("def:2.4:gamma").holds);
  // 2.5: α = ((1−k)/(1+k))Sp/d + 2λ + 1 = Y(−1/μ).
  CHECK(step("def:2.5:alpha").holds);
  // ζ are the intercepts, β = −c/m the X-axis crossings.
  for (const char* id : {"def:2.4:zeta", "def:2.4:beta", "def:2.5:zeta", "def:2.5:beta",
                         "def:2.6:zeta", "def:2.6:beta"})
    CHECK(step(id).holds);
  // A, B of every section: coefficients of (Fz ± μFx) in the model's M.
  for (const char* id : {"def:2.2:A", "def:2.2:B", "def:2.3:A", "def:2.3:B", "def:2.4:A",
                         "def:2.4:B", "def:2.5:A", "def:2.5:B", "def:2.6:A", "def:2.6:B"})
    CHECK(step(id).holds);
  // Ties: f2 ∥ f3 (2.4), f1 ∥ f3 (2.5), f1 ∥ f3 and f2 ∥ f4 (2.6).
  for (const char* id : {"def:2.4:k", "def:2.5:k", "def:2.6:k", "def:2.6:q"}) CHECK(step(id).holds);
  // Other tilt of 2.2: c = −λ.
  CHECK(step("2.2:other-tilt").holds);
}

TEST_CASE("unparseable lines: the checked reading and the other one") {
  // 2.2: with "−" the coefficient of (Fz − μFx) is l/(2μ) − Sp/4 + r/2 = −B: right; "+" wrong.
  const auto& r = step("2.2:regroup");
  CHECK(r.unparsed);
  CHECK(r.holds);
  CHECK(r.note.find("is wrong") != std::string::npos);
  // 2.6 expanded line read with the bracket of (23).
  CHECK(step("2.6:Y-expanded").holds);
}

TEST_CASE("section 3 claims") {
  // 3.1 dm/dk = ∓μ 2Sp/(4r(1+k)²) ≠ 0; 3.2 no k, q and both tilts parallel;
  // 3.3 area 4c/μ with dc/dk < 0; 3.4 fans through X = ∓1/μ; 3.4.1 apex (−1/μ, α);
  // 3.5 X, Y ∝ 1/Fz.
  for (const char* id : {"claim:3.1", "claim:3.2", "claim:3.3", "claim:3.4", "claim:3.4.1",
                         "claim:3.5"})
    CHECK(step(id).holds);
}

TEST_CASE("numeric cross-check: at least 10^4 geometries, the wrong forms are caught") {
  std::set<std::string> disagree;
  for (const auto& n : report().numeric) {
    CHECK(n.samples >= 10000);
    CHECK(n.derived_max_rel < 1e-9);          // the checker's own form equals lib's model
    CHECK(n.transcription_max_abs < 1e-6 * 1e3);  // our transcription equals paper.hpp's
    if (!n.agrees) disagree.insert(n.id);
  }
  // Hand: only γ (2.5: sign; 2.6: factor 2 and sign) and α (2.6: factor 2) are wrong.
  CHECK(disagree == std::set<std::string>{"def:2.5:gamma", "def:2.6:gamma", "def:2.6:alpha"});
}

TEST_CASE("json and summary carry the contract keys") {
  const auto j = to_json(report());
  REQUIRE(j.contains("steps"));
  REQUIRE(j.contains("numeric"));
  REQUIRE(j.contains("summary"));
  for (const char* k : {"id", "section", "holds", "kind", "printed", "derived", "note"})
    CHECK(j["steps"][0].contains(k));
  CHECK(summary_text(report()).find("FAIL eq:2") != std::string::npos);
}

TEST_CASE("the slip search changes the words but never the verdicts") {
  // explain_failures = false is what the SymPy benchmark compares against; the
  // verdicts (holds, inheritance) must be the same with it on or off.
  const auto files = load_derivations(kDir);
  const CheckReport with = check(files), without = check(files, {.explain_failures = false});
  REQUIRE(with.steps.size() == without.steps.size());
  for (std::size_t i = 0; i < with.steps.size(); ++i) {
    INFO(with.steps[i].id);
    CHECK(with.steps[i].id == without.steps[i].id);
    CHECK(with.steps[i].holds == without.steps[i].holds);
    CHECK(with.steps[i].inheritance == without.steps[i].inheritance);
  }
}
