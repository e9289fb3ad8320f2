// A paper as data (issue 11): the manifest, the coverage of the paper's display
// equations, the LaTeX reader against the transcriptions, and a second paper
// (Whitney's single peg) checked by the same engine.
#include <catch2/catch.hpp>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "dualpeg/errors.hpp"
#include "dualpeg/verify/checker.hpp"
#include "dualpeg/verify/coverage.hpp"
#include "dualpeg/verify/latex.hpp"
#include "dualpeg/verify/paper.hpp"

using namespace dualpeg;
using namespace dualpeg::verify;
namespace fs = std::filesystem;
using Catch::Contains;

namespace {
const std::string kSrc = DUALPEG_SOURCE_DIR;
// The paper's text: ../shared/paper beside the checkout (main) or beside the
// worktree folder (/work/wt/NAME).
const std::string kPaperText = [] {
  for (const char* up : {"/../shared", "/../../shared"}) {
    const std::string p = kSrc + up + "/paper/000_21d8f96ea123ff6d.txt";
    if (fs::exists(p)) return p;
  }
  return kSrc + "/../shared/paper/000_21d8f96ea123ff6d.txt";
}();
std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
// A copy of a derivation folder in a fresh temporary directory.
fs::path copy_folder(const std::string& from, const std::string& name) {
  const fs::path to = fs::temp_directory_path() / name;
  fs::remove_all(to);
  fs::create_directories(to);
  for (const auto& e : fs::directory_iterator(from))
    if (e.is_regular_file()) fs::copy_file(e.path(), to / e.path().filename());  // not states/
  return to;
}
void replace_in(const fs::path& file, const std::string& from, const std::string& to) {
  std::string s = slurp(file.string());
  REQUIRE(s.find(from) != std::string::npos);
  s.replace(s.find(from), from.size(), to);
  std::ofstream(file) << s;
}
}  // namespace

TEST_CASE("the manifest's contact sets are lib's modes, both tilts") {
  const Paper p = read_manifest(kSrc + "/derivations/paper.toml");
  REQUIRE(p.sections.size() == 6);
  for (Mode m : kAllModes) {
    INFO(mode_name(m));
    const auto& sec = p.sections.at(std::string(mode_section(m)));
    REQUIRE(sec.mode == m);
    const Pegs pegs = m == Mode::FourPoint ? Pegs::Unequal : Pegs::Equal;
    for (Tilt t : {Tilt::Plus, Tilt::Minus}) {
      const auto lib = symbolic_contacts(m, t, pegs);
      const auto& ours = t == Tilt::Plus ? sec.contacts : sec.mirrored;
      REQUIRE(lib.size() == ours.size());
      for (std::size_t i = 0; i < lib.size(); ++i) {
        CHECK(is_identically_zero(lib[i].x - ours[i].x));
        CHECK(is_identically_zero(lib[i].z - ours[i].z));
        CHECK(is_identically_zero(lib[i].n - ours[i].n));
        CHECK(lib[i].tied_to == ours[i].tied_to);
        CHECK(is_identically_zero(lib[i].ratio - ours[i].ratio));
      }
    }
  }
  CHECK(p.title == "Jamming Diagram of Dual Pegs");
}

TEST_CASE("a malformed manifest is refused with its line") {
  const fs::path d = copy_folder(kSrc + "/derivations", "dualpeg_manifest_bad");
  replace_in(d / "paper.toml", "title = ", "titel = ");
  CHECK_THROWS_WITH(load_derivation_folder(d.string()), Contains("paper.toml:4") && Contains("titel"));
  const fs::path e = copy_folder(kSrc + "/derivations", "dualpeg_manifest_bad2");
  replace_in(e / "paper.toml", "latex = 'S_p'", "latex = 'S_q'");
  CHECK_THROWS_WITH(load_derivation_folder(e.string()), Contains("printed 'S_p'"));
  const fs::path f = copy_folder(kSrc + "/derivations", "dualpeg_manifest_bad3");
  fs::remove(f / "paper.toml");
  CHECK_THROWS_WITH(load_derivation_folder(f.string()), Contains("no manifest paper.toml"));
  // A FIFO among the files, or as the manifest, is refused before it is read
  // (reading one with no writer would block for ever).
  const fs::path g = copy_folder(kSrc + "/derivations", "dualpeg_manifest_fifo");
  REQUIRE(::mkfifo((g / "9-extra.toml").c_str(), 0600) == 0);
  CHECK_THROWS_WITH(load_derivation_folder(g.string()),
                    Contains("9-extra.toml: not a regular file"));
  const fs::path h = copy_folder(kSrc + "/derivations", "dualpeg_manifest_fifo2");
  fs::remove(h / "paper.toml");
  REQUIRE(::mkfifo((h / "paper.toml").c_str(), 0600) == 0);
  CHECK_THROWS_WITH(load_derivation_folder(h.string()), Contains("paper.toml: not a regular file"));
}

TEST_CASE("the LaTeX reader reads the paper's notation") {
  const auto& s = symbols();
  // The paper's arm names are its manifest's, not built in.
  const GiNaC::symbol r_a = declare_symbol("r_a", "r_a"), r_d = declare_symbol("r_d", "r_d");
  const auto one = [](const std::string& tex) {
    const auto r = read_latex(tex, "t");
    REQUIRE(r.equations.size() == 1);
    return r.equations[0];
  };
  // Hand: rF_z is r·F_z, kr_2 is k·r_2, \left[ \right] are brackets.
  const Equation e = one("\\frac{M}{rF_z} = \\mu \\left[\\frac{S_p}{2r} - 1 \\right] \\frac{F_x}{F_z} + kr_2");
  CHECK(is_identically_zero(e.lhs - s.M / (s.r * s.Fz)));
  CHECK(is_identically_zero(e.last() - (s.mu * (s.Sp / (2 * s.r) - 1) * s.Fx / s.Fz + s.k * s.r2)));
  // A row heading and its arrows are not part of the equation.
  const Equation row = one("+ \\rightarrow \\sum F_x = F_x - f_1 + f_2 = 0");
  CHECK(is_identically_zero(row.lhs - (s.Fx - s.f[0] + s.f[1])));
  CHECK(row.rhs.size() == 1);
  // Aligned blocks, tags, separators.
  const auto block = read_latex("\\begin{aligned} \\sum M &= M - f_1 r_a + \\\\ &\\quad \\mu f_3 r_d = 0 \\\\ "
                                "M &= f_1 r_a \\end{aligned} \\quad (22)",
                                "t");
  REQUIRE(block.equations.size() == 2);
  CHECK(is_identically_zero(block.equations[0].lhs - (s.M - s.f[0] * r_a + s.mu * s.f[2] * r_d)));
  CHECK(block.tags == std::vector<std::string>{"22"});
  const auto two = read_latex("f_1 = \\frac{1}{2\\mu} \\quad \\text{และ} \\quad f_2 = 1", "t");
  CHECK(two.equations.size() == 2);
  CHECK(read_latex("\\curvearrowright + \\sum M", "t").moment_arrow == -1);
  CHECK(read_latex("\\curvearrowleft \\sum M", "t").moment_arrow == 1);
  // What is not readable as printed.
  CHECK_THROWS_WITH(read_latex("M = [F_z] (F_x) \\\\ [F_x] (F_z)", "t"), Contains("no operator"));
  CHECK_THROWS_WITH(read_latex("M = (F_z) \\\\ (F_x)", "t"), Contains("no operator"));
  CHECK_THROWS_WITH(read_latex("M = \\left[ F_z \\right] F_x \\left] F_z", "t"), Contains("unbalanced"));
  CHECK_THROWS_WITH(read_latex("M = (F_z", "t"), Contains("never closed"));
  CHECK_THROWS_WITH(read_latex("M = \\nu", "t"), Contains("unknown name '\\nu'"));
}

TEST_CASE("every step's LaTeX agrees with its transcription but the two unreadable prints") {
  const auto d = load_derivation_folder(kSrc + "/derivations");
  const CheckReport rep = check(d.files);
  const LatexSummary lx = rep.latex();
  CHECK(lx.disagree == 0);
  std::set<std::string> unreadable;
  for (const auto* r : lx.unreadable_steps) unreadable.insert(r->id);
  // docs/paper-reading.md: the §2.2 line with no operator, the §2.6 bracket.
  CHECK(unreadable == std::set<std::string>{"2.2:regroup", "2.6:Y-expanded"});
  CHECK(rep.find("2.2:regroup")->latex_note.find("no operator") != std::string::npos);
  CHECK(rep.find("2.6:Y-expanded")->latex_note.find("unbalanced") != std::string::npos);
  // conv:2.4 prints ↷+ and its step says cw: the transcription agrees (the print is wrong).
  CHECK(rep.find("conv:2.4")->latex_agrees == true);
  CHECK(lx.agree + lx.disagree + lx.unreadable + lx.no_latex == static_cast<int>(rep.steps.size()));
}

TEST_CASE("a transcription that says something else than the print is caught") {
  const fs::path d = copy_folder(kSrc + "/derivations", "dualpeg_transcription");
  replace_in(d / "2.3-two-point-outer.toml", "printed = \"Fx + f1 - f2 = 0\"", "printed = \"Fx + f1 + f2 = 0\"");
  const auto rep = check(load_derivation_folder(d.string()).files);
  CHECK(rep.find("eq:8")->latex_agrees == false);
  CHECK(rep.latex().disagree == 1);
}

TEST_CASE("coverage of the paper's display equations") {
  if (!fs::exists(kPaperText)) {
    WARN("paper text not found: " + kPaperText);
    return;
  }
  const std::string text = slurp(kPaperText);
  const auto eqs = display_equations(text, kPaperText);
  CHECK(eqs.size() == 114);
  const auto d = load_derivation_folder(kSrc + "/derivations");
  const Coverage c = coverage(eqs, d.files, d.paper.not_checked, inline_math(text));
  CHECK(c.equations == 114);
  CHECK(c.uncovered.empty());
  CHECK(c.not_in_paper.empty());
  CHECK(c.covered + c.not_checkable == 114);
  CHECK(c.not_checkable == 1);
  // Without its not-checked notes and the two m, c steps, line 120 is uncovered.
  const Coverage bare = coverage(eqs, d.files, {}, inline_math(text));
  REQUIRE(bare.uncovered.size() == 1);
  CHECK(bare.uncovered[0].eq.line == 120);
  CHECK(bare.uncovered[0].partly);
  // A step that is not verbatim in the paper is named.
  auto files = d.files;
  files[1].steps[0].latex = "F_x - f_1 + f_2 = 1";
  CHECK(coverage(eqs, files, d.paper.not_checked, inline_math(text)).not_in_paper ==
        std::vector<std::string>{files[1].steps[0].id});
  CHECK_THROWS_AS(display_equations("a $$x = 1", "p.txt"), InputError);
}

TEST_CASE("a second paper: Whitney's single peg, by the same engine") {
  const std::string dir = kSrc + "/examples/whitney-single-peg";
  const auto d = load_derivation_folder(dir);
  const CheckReport rep = check(d.files);
  for (const auto& r : rep.steps) {
    INFO(r.id << ": " << r.note);
    CHECK(r.holds);
  }
  CHECK(rep.steps.size() == 22);
  CHECK(rep.latex().agree == 19);
  const std::string text = slurp(dir + "/paper.md");
  const Coverage c = coverage(display_equations(text, "paper.md"), d.files, d.paper.not_checked,
                              inline_math(text));
  CHECK(c.uncovered.empty());
  CHECK(c.not_in_paper.empty());
  // Hand (Whitney; docs/paper-reading.md): Y = −μ(1 + λ)X + λ, mirror −λ.
  const auto& s = symbols();
  const SymbolicLine L = model_line(d.files[1]);
  const GiNaC::ex lambda = s.l / (2 * s.r * s.mu);
  CHECK(is_identically_zero(L.m + s.mu * (1 + lambda)));
  CHECK(is_identically_zero(L.c - lambda));
  CHECK(is_identically_zero(model_line(d.files[1], true).c + lambda));
  // A wrong slope or corner is caught.
  const fs::path w = copy_folder(dir, "dualpeg_whitney_wrong");
  replace_in(w / "2-two-point.toml", "printed = \"m = -mu*(1 + lambda)\"", "printed = \"m = -mu*(1 - lambda)\"");
  replace_in(w / "2-two-point.toml", "latex = 'm = -\\mu (1 + \\lambda)'", "latex = 'm = -\\mu (1 - \\lambda)'");
  replace_in(w / "2-two-point.toml", "printed = \"gamma = 1\"", "printed = \"gamma = -1\"");
  replace_in(w / "2-two-point.toml", "latex = '\\gamma = 1'", "latex = '\\gamma = -1'");
  const CheckReport bad = check(load_derivation_folder(w.string()).files);
  CHECK_FALSE(bad.find("2:m")->holds);
  CHECK_FALSE(bad.find("2:gamma")->holds);
  CHECK(bad.find("2:alpha")->holds);
}

TEST_CASE("a claim's sign is proved on the domain the manifest declares, and only there") {
  // Whitney: area between the tilts' lines over |X| <= 1/mu is (2/mu)(2 lambda)
  // = 2 l/(r mu^2), so by hand d(area)/dmu = -4 l/(r mu^3): < 0 when mu, l, r > 0.
  const std::string dir = kSrc + "/examples/whitney-single-peg";
  const CheckReport rep = check(load_derivation_folder(dir).files);
  REQUIRE(rep.find("3:shrinks"));
  CHECK(rep.find("3:shrinks")->holds);
  CHECK_THAT(rep.find("3:shrinks")->derived_text, Contains("-4*l/(mu^3*r)"));
  // Without mu > 0 the sign of -4 l/(r mu^3) is not known.
  const fs::path w = copy_folder(dir, "dualpeg_whitney_domain");
  replace_in(w / "paper.toml", "meaning = \"friction coefficient\"\ndomain = \"positive\"",
             "meaning = \"friction coefficient\"");
  const CheckReport open = check(load_derivation_folder(w.string()).files);
  CHECK_FALSE(open.find("3:shrinks")->holds);
  CHECK_THAT(open.find("3:shrinks")->derived_text, Contains("sign not decided"));

  // The paper (claim:3.3): d(area)/dk = -2 Sp/(mu r (1 + k)^2) needs Sp > 0;
  // the bound Sp >= r1 + r2 alone gives it (Sp = 2r + s, s > 0, equal pegs).
  const std::string sp = "domain = \"positive\"\nat_least = \"r1 + r2\"";
  const fs::path b = copy_folder(kSrc + "/derivations", "dualpeg_domain_bound");
  replace_in(b / "paper.toml", sp, "at_least = \"r1 + r2\"");
  CHECK(check(load_derivation_folder(b.string()).files).find("claim:3.3")->holds);
  const fs::path n = copy_folder(kSrc + "/derivations", "dualpeg_domain_none");
  replace_in(n / "paper.toml", sp, "");
  CHECK_FALSE(check(load_derivation_folder(n.string()).files).find("claim:3.3")->holds);

  // Malformed domains and bounds are refused with their line and field; an
  // empty domain or bound is refused, not taken for "none".
  const std::string radius = "meaning = \"peg radius\"\n";
  const struct {
    std::string change;
    std::vector<std::string> message;
  } refused[] = {
      {"domain = \"negative\"", {"paper.toml:", "domain of 'r'"}},
      {"at_least = \"Sp/2\"", {"uses 'Sp', which the manifest does not declare"}},
      {"at_least = \"\"", {"at_least of 'r'", "empty"}},
      {"domain = \"\"", {"domain of 'r'"}},
      {"at_least = \"r/2 + l\"", {"at_least of 'r'", "must not contain the symbol itself"}},
  };
  int n_case = 0;
  for (const auto& c : refused) {
    INFO(c.change);
    const fs::path f = copy_folder(dir, "dualpeg_domain_bad" + std::to_string(++n_case));
    replace_in(f / "paper.toml", radius + "domain = \"positive\"", radius + c.change);
    std::string error;
    try {
      load_derivation_folder(f.string());
    } catch (const InputError& e) {
      error = e.what();
    }
    REQUIRE_FALSE(error.empty());
    for (const auto& m : c.message) CHECK_THAT(error, Contains(m));
  }
}
