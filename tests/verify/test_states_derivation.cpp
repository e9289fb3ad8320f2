// derivations/states, our own derivation of the contact states (issue 10): the
// verdict of every step by id, from the hand derivation written here and in
// docs/states-closed-forms.md (never copied from the checker's output); a
// deliberately wrong step of each new kind; and the small-angle forms against
// lib's exact gaps (parts.hpp) as limits at θ = 1e-4 … 1e-6.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <unistd.h>

#include "dualpeg/errors.hpp"
#include "dualpeg/parts.hpp"
#include "dualpeg/verify/checker.hpp"
#include "dualpeg/verify/paper.hpp"
#include "derivation_folder.hpp"

using namespace dualpeg::verify;
namespace fs = std::filesystem;

namespace {
const std::string kStates = std::string(DUALPEG_SOURCE_DIR) + "/derivations/states";

const Derivation& derivation() {
  static const Derivation d = load_derivation_folder(kStates);
  return d;
}
const CheckReport& report() {
  static const CheckReport rep = check(derivation().files);
  return rep;
}
using dualpeg_test::step;
CheckReport check_with(const std::string& file, const std::string& extra) {
  return dualpeg_test::check_with(kStates, file, extra);
}
}  // namespace

TEST_CASE("states: every step's verdict, by hand") {
  const CheckReport& rep = report();
  // Hand derivation (docs/states-closed-forms.md §1–4): the exact gaps are
  // lib's, their first-order forms put cos θ = 1, sin θ = θ; eliminating x0
  // from two vanishing gaps gives θl = c1 + c2 ∓ (Sh − Sp), 2c1, 2c2; the
  // least of these rooms is inner ⇔ Sh − Sp > |c1 − c2|, outer ⇔
  // Sp − Sh > |c1 − c2|, the left peg's own ⇔ c2 − c1 > |Sh − Sp|. The paper's
  // "inner ⇔ Sp < Sh", "outer ⇔ Sp > Sh" hold only for c1 = c2. Wedging: the
  // segment between the two contacts inside both cones, l < μ·Δx with
  // Δx = Sp − d, Sp + d, d (Whitney 1982 for the single peg).
  std::map<std::string, bool> expected;
  for (const char* site : {"lot", "lit", "lom", "lim", "rot", "rit", "rom", "rim"}) {
    expected[std::string("gap:") + site] = true;
    expected[std::string("small:") + site] = true;
  }
  for (const char* id : {"def:c1", "def:c2", "reach:inner", "reach:outer", "reach:left",
                         "reach:right", "which:inner", "which:outer", "which:left",
                         "paper:inner:equal", "paper:outer:equal", "four:inner", "four:outer",
                         "four:right", "wedge:5.1", "wedge:5.2", "wedge:5.3"})
    expected[id] = true;
  expected["paper:inner"] = false;
  expected["paper:outer"] = false;
  REQUIRE(rep.steps.size() == expected.size());
  for (const auto& [id, holds] : expected) {
    INFO(id << ": " << step(rep, id).note);
    CHECK(step(rep, id).holds == holds);
  }
  // The paper's claims fail with a counterexample, where Sh − Sp (or Sp − Sh)
  // is positive but below |c1 − c2|.
  CHECK(step(rep, "paper:inner").note.find("counterexample") != std::string::npos);
  CHECK(step(rep, "paper:outer").note.find("counterexample") != std::string::npos);
  // Every LaTeX line reads as its transcription.
  const LatexSummary ls = rep.latex();
  CHECK(ls.disagree == 0);
  CHECK(ls.unreadable == 0);
  CHECK(ls.agree == 25);
}

TEST_CASE("states: a sign slip in a small-angle form is caught and named") {
  // Hand: the left outer side at the mouth moves toward -x by l·θ as the pegs
  // tilt "+", so the gap has -l*theta; +l*theta is a sign slip.
  const CheckReport rep = check_with("2-small-angle.toml", R"toml(
[[step]]
id = "slip:lom"
kind = "approximation"
variable = "theta"
order = 1
latex = 'g_{lom} \approx \frac{S_h}{2} + R_1 + x_0 + l\theta - \frac{S_p}{2} - r_1'
printed = "g_lom = Sh/2 + R1 + x0 + l*theta - Sp/2 - r1"
rests_on = ["gap:lom"]
)toml");
  const StepResult& r = step(rep, "slip:lom");
  CHECK_FALSE(r.holds);
  INFO(r.what);
  CHECK(r.what.find("l*theta where -l*theta is meant") != std::string::npos);
  CHECK(r.derived_text.find("- l*theta") != std::string::npos);
  // A form right only to order 0 passes at order 0 and fails at order 1.
  const CheckReport rep0 = check_with("2-small-angle.toml", R"toml(
[[step]]
id = "order0:lom"
kind = "approximation"
variable = "theta"
order = 0
latex = 'g_{lom} \approx \frac{S_h}{2} + R_1 + x_0 - \frac{S_p}{2} - r_1'
printed = "g_lom = Sh/2 + R1 + x0 - Sp/2 - r1"
rests_on = ["gap:lom"]

[[step]]
id = "order1:lom"
kind = "approximation"
variable = "theta"
order = 1
latex = 'g_{lom} \approx \frac{S_h}{2} + R_1 + x_0 - \frac{S_p}{2} - r_1'
printed = "g_lom = Sh/2 + R1 + x0 - Sp/2 - r1"
rests_on = ["gap:lom"]
)toml");
  CHECK(step(rep0, "order0:lom").holds);
  CHECK_FALSE(step(rep0, "order1:lom").holds);
}

TEST_CASE("states: a wrong exact gap, relation and wedging condition are caught") {
  // sin for cos in a tip gap: not lib's gap.
  const CheckReport g = check_with("1-gaps.toml", R"toml(
[[step]]
id = "bad:gap"
kind = "definition"
meaning = "gap"
site = "left.outer.tip"
latex = 'g_{lot} = x_0 + \frac{S_h}{2} + R_1 - \sin\theta \left(\frac{S_p}{2} + r_1\right)'
printed = "g_lot = x0 + Sh/2 + R1 - sin(theta)*(Sp/2 + r1)"
)toml");
  CHECK_FALSE(step(g, "bad:gap").holds);
  // The inner room with the pitch difference's sign flipped (that is outer's).
  const CheckReport c = check_with("3-two-point.toml", R"toml(
[[step]]
id = "bad:reach"
kind = "consequence"
latex = '\theta l = c_1 + c_2 + \left(S_h - S_p\right)'
printed = "theta*l = c1 + c2 + (Sh - Sp)"
given = "g_lit = 0, g_rim = 0"
rests_on = ["small:lit", "small:rim", "def:c1", "def:c2"]
solve_for = ["x0", "theta"]
)toml");
  CHECK_FALSE(step(c, "bad:reach").holds);
  // Whitney's single-peg depth for the dual pegs' outer pair: too shallow.
  const CheckReport w = check_with("5.2-wedging.toml", R"toml(
[[step]]
id = "bad:wedge"
kind = "claim"
claim = "wedging"
section = "5.2"
text = "outer wedges when l < mu d"
condition = ["l < mu*d"]
domain = ["Sp > d"]
)toml");
  CHECK_FALSE(step(w, "bad:wedge").holds);
  CHECK(step(w, "bad:wedge").note.find("counterexample") != std::string::npos);
}

TEST_CASE("states: the small-angle forms are the limits of lib's exact gaps") {
  // Each form of 2-small-angle.toml, evaluated in doubles, against lib's
  // site_state (exact rotation). Its error is O(θ²): relative to the size of
  // the first-order change (θ·(l + Sp)) it shrinks like θ, and e(θ)/θ² stays
  // put from θ = 1e-4 to 1e-6.
  const dualpeg::Geometry g({.r1 = 5, .r2 = 5, .sp = 30, .sh = 29.98}, {0.2}, 5);
  const dualpeg::Holes h{5.025, 5.03};
  const double x0 = 0.003, l = 5;
  const auto& table = symbol_table();
  const auto value = [&](const GiNaC::ex& e, double theta) {
    GiNaC::exmap at;
    const std::pair<const char*, double> vals[] = {{"x0", x0},   {"l", l},     {"theta", theta},
                                                   {"R1", h.R1}, {"R2", h.R2}, {"r1", g.r1},
                                                   {"r2", g.r2}, {"Sh", g.sh}, {"Sp", g.sp}};
    for (const auto& [n, v] : vals) at[table.at(n)] = v;
    return GiNaC::ex_to<GiNaC::numeric>(GiNaC::evalf(e.subs(at))).to_double();
  };
  int forms = 0;
  for (const auto& f : derivation().files)
    for (const auto& st : f.steps) {
      if (st.kind() != Kind::Approximation) continue;
      ++forms;
      const std::string name = st.rests_on[0].substr(4);  // "gap:lot" → "lot"
      const std::map<std::string, std::string> sites = {
          {"lot", "left.outer.tip"},   {"lit", "left.inner.tip"},   {"lom", "left.outer.mouth"},
          {"lim", "left.inner.mouth"}, {"rot", "right.outer.tip"},  {"rit", "right.inner.tip"},
          {"rom", "right.outer.mouth"}, {"rim", "right.inner.mouth"}};
      const dualpeg::Site site = dualpeg::parse_site(sites.at(name));
      std::vector<double> scaled;
      for (double theta : {1e-4, 1e-5, 1e-6}) {
        const double exact = dualpeg::site_state(g, h, {x0, l, theta}, site).gap;
        const double err = std::abs(exact - value(st.printed[0].last(), theta));
        INFO(st.id << " theta " << theta << " error " << err);
        CHECK(err / (theta * (l + g.sp)) <= 2 * theta);  // relative error ~ θ
        scaled.push_back(err / (theta * theta));
      }
      // Same θ² coefficient at each θ (the next term of cos θ: (Sp/2 ± r)/2 …).
      INFO(st.id << ": e/θ² = " << scaled[0] << ", " << scaled[1] << ", " << scaled[2]);
      CHECK(scaled[0] > 1);  // the error is really second order, not zero
      CHECK(scaled[1] == Approx(scaled[0]).epsilon(0.01));
      CHECK(scaled[2] == Approx(scaled[0]).epsilon(0.1));
    }
  CHECK(forms == 8);
}

TEST_CASE("states: a name the manifest does not declare is refused") {
  // k is one of the paper's built-in names, but derivations/states declares
  // its own list: a step using k is an error at its line, naming k.
  try {
    check_with("3-two-point.toml", R"toml(
[[step]]
id = "undeclared"
kind = "definition"
meaning = "name"
latex = 'c_3 = k'
printed = "c1 = k"
)toml");
    FAIL("no error");
  } catch (const dualpeg::InputError& e) {
    const std::string m = e.what();
    CHECK(m.find("3-two-point.toml:") != std::string::npos);
    CHECK(m.find("'k' is not declared") != std::string::npos);
  }
}
