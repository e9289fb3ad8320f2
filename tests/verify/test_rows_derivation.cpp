// derivations/rows, our own derivation of which pair of sites bounds the tilt
// of a row of three pegs (issue 23): every step's verdict from the hand
// derivation of derivations/rows/largest-tilt.md (never copied from the
// checker's output), and a deliberately wrong gap and a wrong condition.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <unistd.h>

#include "dualpeg/verify/checker.hpp"
#include "dualpeg/verify/paper.hpp"
#include "derivation_folder.hpp"

using namespace dualpeg::verify;
namespace fs = std::filesystem;

namespace {
const std::string kRows = std::string(DUALPEG_SOURCE_DIR) + "/derivations/rows";

using dualpeg_test::step;
CheckReport check_with(const std::string& file, const std::string& extra) {
  return dualpeg_test::check_with(kRows, file, extra);
}
}  // namespace

TEST_CASE("rows: every step's verdict, by hand") {
  const CheckReport rep = check(load_derivation_folder(kRows).files);
  // Hand (largest-tilt.md): the twelve exact gaps are the row's; to first order
  // cos θ = 1, sin θ = θ; peg i's left mouth and peg j's right tip vanish
  // together at θl = c_i + c_j + (h_j − p_j) − (h_i − p_i) (2c_i for i = j); the
  // least of the nine is min a + min b, so (i, j) is reached exactly when a_i
  // and b_j are the strict least.
  std::map<std::string, bool> expected;
  for (int i = 1; i <= 3; ++i) {
    for (const char* s : {"lt", "lm", "rt", "rm"}) {
      expected[fmt::format("gap:{}{}", i, s)] = true;
      expected[fmt::format("small:{}{}", i, s)] = true;
    }
    expected[fmt::format("def:c{}", i)] = true;
    for (int j = 1; j <= 3; ++j) {
      expected[fmt::format("reach:{}{}", i, j)] = true;
      expected[fmt::format("which:{}{}", i, j)] = true;
    }
  }
  // Wedging (largest-tilt.md): a mouth at (x_m, -l) and a tip at (x_t, 0), opposed
  // normals, wedge exactly when l < mu*|x_t - x_m|: 2 r1, P12 + P23 + r1 + r3 and
  // P12 + P23 - r1 - r3 for sections 5.1 to 5.3.
  for (const char* id : {"wedge:5.1", "wedge:5.2", "wedge:5.3"}) expected[id] = true;
  REQUIRE(rep.steps.size() == expected.size());
  for (const auto& [id, holds] : expected) {
    INFO(id << ": " << step(rep, id).note);
    CHECK(step(rep, id).holds == holds);
  }
  // The gaps are judged against the row's own site_state, not the two pegs'.
  CHECK(step(rep, "gap:3rm").note.find("row of 3 pegs") != std::string::npos);
  const LatexSummary ls = rep.latex();
  CHECK(ls.disagree == 0);
  CHECK(ls.unreadable == 0);
}

TEST_CASE("rows: a wrong gap and a wrong condition are caught") {
  // Peg 3's left tip is its left flank p3 − r3; p3 + r3 is the right one's.
  const CheckReport gap = check_with("1-gaps.toml", R"toml(
[[step]]
id = "gap:wrong"
kind = "definition"
meaning = "gap"
site = "peg3.left.tip"
latex = 'g_{3lm} = x_0 + \cos\theta\,(p_3 + r_3) - (h_3 - R_3)'
printed = "g_3lm = x0 + cos(theta)*(p3 + r3) - (h3 - R3)"
)toml");
  CHECK_FALSE(step(gap, "gap:wrong").holds);
  CHECK(step(gap, "gap:wrong").note.find("NOT this site's gap") != std::string::npos);
  // A site beyond the pegs the manifest declares (p1 to p3) is refused, naming the step.
  CHECK_THROWS_WITH(check_with("1-gaps.toml", R"toml(
[[step]]
id = "gap:beyond"
kind = "definition"
meaning = "gap"
site = "peg4.left.tip"
latex = 'g_{1lt} = x_0'
printed = "g_1lt = x0"
)toml"),
                    Catch::Matchers::Contains("step 'gap:beyond'") &&
                        Catch::Matchers::Contains("peg4.left.tip") &&
                        Catch::Matchers::Contains("p1 to p3"));
  // The least a alone does not decide the pair: peg 1's own contact needs b1
  // least too.
  const CheckReport claim = check_with("4-which-pair.toml", R"toml(
[[step]]
id = "which:wrong"
kind = "claim"
claim = "least"
text = "peg1's own two-point contact whenever its left flank is the tightest"
states = ["reach:11", "reach:12", "reach:13", "reach:21", "reach:22", "reach:23", "reach:31", "reach:32", "reach:33"]
condition = ["c2 - h2 + p2 > c1 - h1 + p1", "c3 - h3 + p3 > c1 - h1 + p1"]
domain = ["c1 + c2 + h2 - p2 > h1 - p1", "c2 + c1 + h1 - p1 > h2 - p2"]
rests_on = ["reach:11", "reach:12", "reach:13", "reach:21", "reach:22", "reach:23", "reach:31", "reach:32", "reach:33"]
)toml");
  CHECK_FALSE(step(claim, "which:wrong").holds);
  CHECK(step(claim, "which:wrong").note.find("counterexample") != std::string::npos);
}
