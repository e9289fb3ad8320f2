// The checker's one printer: the same expression prints the same way in every
// run (GiNaC's own order of terms follows hash values that change from run to
// run), in forms a reader compares with the paper. Expected strings are written
// by hand from the rules in verify/expr.hpp, never copied from the output.
#include <unistd.h>
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "dualpeg/errors.hpp"
#include "dualpeg/verify/checker.hpp"
#include "dualpeg/verify/paper.hpp"
#include "dualpeg/verify/report.hpp"

using namespace dualpeg::verify;
namespace fs = std::filesystem;

namespace {
std::string text(const std::string& e) { return to_text(parse_expr(e, "test")); }
std::string tex(const std::string& e) { return to_latex(parse_expr(e, "test")); }
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

TEST_CASE("canonical printing of sums, products and fractions") {
  // The paper's arm names come from its manifest.
  for (const char* arm : {"r_a", "r_b", "r_c", "r_d"}) declare_symbol(arm, arm);
  // a - b, never -b + a; numbers first among the parameters' terms.
  CHECK(text("Sp/d - 1") == "Sp/d - 1");
  CHECK(text("-1 + Sp/d") == "Sp/d - 1");
  CHECK(text("1 - Sp/d") == "1 - Sp/d");
  CHECK(text("-Fx + Fz") == "Fz - Fx");
  // Rows: the applied load first, then the forces in order.
  CHECK(text("-f1 + f2 + Fx") == "Fx - f1 + f2");
  // A contact set's fifth and sixth forces are forces too: after the load,
  // in order, and after the parameters in a product.
  declare_symbol("f5", "f_5");
  declare_symbol("f6", "f_6");
  CHECK(text("f6 - f5 + Fx") == "Fx - f5 + f6");
  CHECK(text("f5*mu*r + l") == "mu*r*f5 + l");
  CHECK(text("-mu*f1 + Fz") == "Fz - mu*f1");
  // Parameters before forces in a product: μ r_c f2, whatever order was typed.
  CHECK(text("f2*r_c*mu") == "mu*r_c*f2");
  // Negative powers as a denominator, never r^(-1) or (1+k)^(-1).
  CHECK(text("r^(-1)") == "1/r");
  CHECK(text("Sp*(1+k)^(-1)*r^(-1)/2") == "Sp/(2*r*(1 + k))");
  CHECK(text("(Fz - mu*Fx)/(2*mu*(1 + k))") == "(Fz - mu*Fx)/(2*mu*(1 + k))");
  // A sum factor takes the sign of most of its terms (a tie: its first term
  // positive) and its integer content goes outside.
  CHECK(text("(q - 1)/(1 + q)") == "-(1 - q)/(1 + q)");
  CHECK(text("Sp*(2*r1 + 2*r2)") == "2*Sp*(r1 + r2)");
  // GiNaC stores (Sp/2 - r)*f2 as (Sp - 2r)*f2/2; the 1/2 goes back in.
  CHECK(text("(Sp/2 - r)*f2") == "(Sp/2 - r)*f2");
  CHECK(text("(Sp + 2*r2)*Fz/4") == "(Sp + 2*r2)*Fz/4");
  // The same in LaTeX.
  CHECK(tex("(Fz - mu*Fx)/(2*mu*(1 + k))") == "\\frac{F_z - \\mu F_x}{2 \\mu \\left(1 + k\\right)}");
  CHECK(tex("1 - Sp/d") == "1 - \\frac{S_p}{d}");
  CHECK(tex("f2*r_c*mu") == "\\mu r_c f_2");
  // The text reads back as the same expression.
  for (const char* e : {"(q - 1)/(1 + q)*Sp/(4*r) - r1/r", "M - mu*f1*r_a - f1*r_b + mu*f2*r_c"})
    CHECK(is_identically_zero(parse_expr(text(e), "test") - parse_expr(e, "test")));
}

TEST_CASE("readable forms in the paper's terms") {
  const auto& s = symbols();
  // γ of §2.5, correct by hand: −Y(1/μ) of (19) = 1 − Sp/(2r) = 1 − Sp/d.
  PaperTerms d;
  d.d = true;
  CHECK(to_text(readable(1 - s.Sp / (2 * s.r), d)) == "1 - Sp/d");
  // The slope of (11): −μ(Sp/(2r) + λ + 1), with λ = l/(2rμ) for l.
  PaperTerms lam;
  lam.lambda = true;
  const GiNaC::ex m11 = -s.mu * (s.Sp / (2 * s.r) + s.l / (2 * s.r * s.mu) + 1);
  CHECK(to_text(readable(m11, lam)) == "-mu*(1 + lambda + Sp/(2*r))");
  // α of §2.6, correct by hand: the block Sp/(4r) kept, 2(1−k)/(1+k)·Sp/(4r).
  PaperTerms b;
  b.sp_4r = true;
  CHECK(to_text(readable((1 - s.k) / (1 + s.k) * s.Sp / (2 * s.r), b)) ==
        "2*(1 - k)/(1 + k)*Sp/(4*r)");
  CHECK(to_latex(readable((1 - s.k) / (1 + s.k) * s.Sp / (2 * s.r), b)) ==
        "\\frac{2 \\left(1 - k\\right)}{1 + k} \\frac{S_p}{4 r}");
  // Unequal pegs: r1 + r2 written 2r where the print uses r.
  PaperTerms u;
  u.mean_r = true;
  CHECK(to_text(readable((s.r1 + s.q * s.r2) * 2 / ((1 + s.q) * (s.r1 + s.r2)), u)) ==
        "(r1 + q*r2)/(r*(1 + q))");
}

TEST_CASE("failing steps say what is wrong in words (hand reasons)") {
  const auto files = load_derivations(std::string(DUALPEG_SOURCE_DIR) + "/derivations");
  const CheckReport rep = check(files);
  const auto what = [&](const std::string& id) { return rep.find(id)->what; };
  const auto derived = [&](const std::string& id) { return rep.find(id)->derived_text; };
  // One contact: the z row has no μ f2.
  CHECK(what("eq:2") == "the term -mu*f2 does not belong");
  CHECK(derived("eq:2") == "Fz - mu*f1 = 0");
  // r_c = Sp/2 + r is the friction arm of f2 (the premise 2.3:M prints μ f2 r_c).
  CHECK(what("2.3:M-arms") == "printed -mu*r*f2 where -mu*r_c*f2 is meant");
  // γ = −Y(1/μ) = 1 − Sp/d.
  CHECK(what("def:2.5:gamma") == "wrong sign: printed Sp/d - 1 where 1 - Sp/d is meant");
  CHECK(derived("def:2.5:gamma") == "gamma = 1 - Sp/d");
  // f4 = q f2: the f2 term of (22) is μ(r_c − q r_f) f2.
  CHECK(what("eq:22") == "printed -mu*r_f where -mu*q*r_f is meant");
  // α of (23) at X = −1/μ: 2(1−k)/(1+k)·Sp/(4r), the print has one Sp/(4r).
  CHECK(what("def:2.6:alpha") ==
        "printed (1 - k)/(1 + k)*Sp/(4*r) where 2*(1 - k)/(1 + k)*Sp/(4*r) is meant");
  // The summary shows the correct form under the verdict.
  const std::string sum = summary_text(rep);
  CHECK(sum.find("FAIL def:2.5:gamma  wrong sign: printed Sp/d - 1 where 1 - Sp/d is meant\n"
                 "                            correct: gamma = 1 - Sp/d\n") != std::string::npos);
  CHECK(sum.find("^(-1)") == std::string::npos);
}

TEST_CASE("inputs the fuzzer found are refused with InputError or judged") {
  const fs::path dir = fs::path(DUALPEG_SOURCE_DIR) / "fuzz/regressions/derivation";
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    ++n;
    INFO(e.path().filename().string());
    try {
      static const Paper paper =
          read_manifest(std::string(DUALPEG_SOURCE_DIR) + "/derivations/paper.toml");
      const auto files = link_with_paper({parse_section_toml(slurp(e.path()), "fuzz.toml")}, paper);
      const CheckReport rep = check(files);
      (void)summary_text(rep);
      (void)to_json(rep).dump();
      SUCCEED();
    } catch (const dualpeg::InputError& err) {
      CHECK(std::string(err.what()).rfind("fuzz.toml:", 0) == 0);  // FILE:LINE first
    }
  }
  CHECK(n >= 1);
}

#ifdef DUALPEG_CLI
TEST_CASE("two runs of dualpeg verify print the same bytes") {
  // One folder per process: concurrent runs of the suite must not share it.
  const fs::path tmp = fs::temp_directory_path() / ("dualpeg_determinism-" + std::to_string(::getpid()));
  fs::remove_all(tmp);
  for (const char* run : {"a", "b"}) {
    const fs::path d = tmp / run;
    fs::create_directories(d);
    const std::string cmd = std::string(DUALPEG_CLI) + " verify --samples 50 --json " +
                            (d / "v.json").string() + " --report " + (d / "rep").string() + " > " +
                            (d / "summary.txt").string() + " 2>/dev/null";
    REQUIRE(std::system(cmd.c_str()) == 0);
  }
  CHECK(slurp(tmp / "a/summary.txt") == slurp(tmp / "b/summary.txt"));
  const auto ja = nlohmann::json::parse(slurp(tmp / "a/v.json"));
  const auto jb = nlohmann::json::parse(slurp(tmp / "b/v.json"));
  CHECK(ja["steps"].dump() == jb["steps"].dump());
  CHECK(ja["summary"].dump() == jb["summary"].dump());
  // The numeric cross-check's error maxima are round-off (~1e-15): GiNaC builds
  // the evaluated expressions in a form (sign of a factor, order of terms) that
  // follows hash values, which follow addresses, so their last digits differ
  // between processes. Everything else of the cross-check must be the same.
  REQUIRE(ja["numeric"].size() == jb["numeric"].size());
  for (std::size_t i = 0; i < ja["numeric"].size(); ++i)
    for (const char* key : {"id", "section", "quantity", "samples", "agrees", "disagreeing_samples"})
      CHECK(ja["numeric"][i][key] == jb["numeric"][i][key]);
  const std::string ra = slurp(tmp / "a/rep/REPORT.md"), rb = slurp(tmp / "b/rep/REPORT.md");
  const auto cut = [](const std::string& r) { return r.substr(0, r.find("## Numeric cross-check")); };
  CHECK(cut(ra) == cut(rb));
  CHECK(ra.find("^(-1)") == std::string::npos);
  CHECK(ra.find("r^{-1}") == std::string::npos);
  fs::remove_all(tmp);
}
#endif
