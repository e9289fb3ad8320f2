// Derivation files: a deliberately wrong step is caught, malformed files are
// rejected with file:line, and the CLI keeps its exit-status contract.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "dualpeg/errors.hpp"
#include "dualpeg/verify/checker.hpp"
#include "dualpeg/verify/model.hpp"
#include "dualpeg/verify/paper.hpp"

using namespace dualpeg::verify;
namespace fs = std::filesystem;

namespace {
std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
const std::string kDir = std::string(DUALPEG_SOURCE_DIR) + "/derivations";

// The bundled manifest, read first: it declares the paper's names (r_a …)
// that the section files below use.
const Paper kPaper = read_manifest(kDir + "/paper.toml");

// A section file read on its own gets the contact sets of the bundled manifest.
std::vector<SectionFile> with_paper(std::vector<SectionFile> files) {
  return link_with_paper(std::move(files), kPaper);
}

std::string error_of(const std::string& text) {
  try {
    parse_section_toml(text, "bad.toml");
  } catch (const dualpeg::InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("a deliberately wrong step is caught and its successor judged") {
  // Hand: (7)'s intercept is λ; write 2λ instead.
  std::string text = slurp(kDir + "/2.2-two-point-inner.toml");
  const std::string good = "printed = \"M/(r*Fz) = mu*(Sp/d - lambda - 1)*Fx/Fz + lambda\"";
  REQUIRE(text.find(good) != std::string::npos);
  text.replace(text.find(good), good.size(),
               "printed = \"M/(r*Fz) = mu*(Sp/d - lambda - 1)*Fx/Fz + 2*lambda\"");
  auto f = parse_section_toml(text, "2.2.toml");
  const auto files = with_paper({f});
  const CheckReport rep = check(files);
  CHECK_FALSE(rep.find("eq:7")->holds);
  // The other tilt's c = −λ rests on (7) but is right: it recovers.
  CHECK(rep.find("2.2:other-tilt")->holds);
  CHECK(rep.find("2.2:other-tilt")->inheritance == "recovers");
}

TEST_CASE("a wrong sign in a row is caught") {
  std::string text = slurp(kDir + "/2.3-two-point-outer.toml");
  const std::string good = "printed = \"Fx + f1 - f2 = 0\"";
  text.replace(text.find(good), good.size(), "printed = \"Fx + f1 + f2 = 0\"");
  const CheckReport rep = check(with_paper({parse_section_toml(text, "2.3.toml")}));
  CHECK_FALSE(rep.find("eq:8")->holds);
}

TEST_CASE("malformed files are rejected with their line") {
  const std::string head = "section = \"2.2\"\ntitle = \"t\"\npegs = \"equal\"\n";
  // Missing 'printed' on the step that starts at line 5.
  CHECK(error_of(head + "\n[[step]]\nid = \"eq:4\"\nkind = \"row\"\nrow = \"x\"\nlatex = 'x'\n")
            .find("bad.toml:5") != std::string::npos);
  // Unknown symbol on line 9.
  const auto e = error_of(head +
                          "\n[[step]]\nid = \"eq:4\"\nkind = \"row\"\nrow = \"x\"\nlatex = 'x'\n"
                          "printed = \"Fx - g1 = 0\"\n");
  CHECK(e.find("bad.toml:10") != std::string::npos);
  CHECK(e.find("g1") != std::string::npos);
  // TOML syntax error on line 4.
  CHECK(error_of(head + "oops = = 1\n").find("bad.toml:4") != std::string::npos);
  // Unknown kind, named.
  CHECK(error_of(head + "[[step]]\nid = \"x\"\nkind = \"guess\"\nlatex = 'x'\n").find("unknown kind") !=
        std::string::npos);
  // A reference to a later or missing step.
  auto f = parse_section_toml(head + "[[step]]\nid = \"a\"\nkind = \"consequence\"\nlatex = 'x'\n"
                                     "printed = \"Fx = 0\"\nrests_on = [\"nope\"]\n",
                              "ref.toml");
  CHECK_THROWS_WITH(link_derivations({f}), Catch::Contains("ref.toml:4") &&
                                               Catch::Contains("not an earlier step"));
  // A key of another kind, and a reference to a step of the wrong kind: the kind named.
  CHECK(error_of(head + "[[step]]\nid = \"a\"\nkind = \"arms\"\nlatex = 'x'\nprinted = \"r_a = l\"\n"
                        "row_step = \"b\"\nsolve_for = [\"f1\"]\n")
            .find("unknown key 'solve_for' for a step of kind 'arms'") != std::string::npos);
  auto g = parse_section_toml(head + "[[step]]\nid = \"a\"\nkind = \"convention\"\nlatex = 'x'\n"
                                     "moment = \"ccw\"\n[[step]]\nid = \"b\"\nkind = \"arms\"\n"
                                     "latex = 'x'\nprinted = \"r_a = l\"\nrow_step = \"a\"\n",
                              "kind.toml");
  CHECK_THROWS_WITH(link_derivations({g}), Catch::Contains("row_step 'a' must be a step of kind 'row'"));
}

TEST_CASE("the single peg: Whitney's line (hand: paper-reading.md)") {
  const auto& s = symbols();
  // Right tip corner (r, 0), n = −x; left side at the mouth (−r, −l), n = +x.
  std::vector<SymbolicContact> cs(2);
  cs[0] = {"f1", -s.r, -s.l, 1, -1, 1, s.f[0]};
  cs[1] = {"f2", s.r, 0, -1, -1, 1, s.f[1]};
  const auto L = sliding_line(cs, s.r);
  const GiNaC::ex lambda = s.l / (2 * s.r * s.mu);
  CHECK(is_identically_zero(L.m + s.mu * (1 + lambda)));
  CHECK(is_identically_zero(L.c - lambda));
  const auto M = sliding_line(mirror_x(cs), s.r);
  CHECK(is_identically_zero(M.c + lambda));
}

#ifdef DUALPEG_CLI
namespace {
int run(const std::string& args, std::string* out = nullptr) {
  const std::string tmp = (fs::temp_directory_path() / "dualpeg_verify_test.out").string();
  const int rc = std::system((std::string(DUALPEG_CLI) + " " + args + " > " + tmp + " 2>&1").c_str());
  if (out) *out = slurp(tmp);
  return WEXITSTATUS(rc);
}
}  // namespace

TEST_CASE("dualpeg verify and derive") {
  std::string out;
  CHECK(run("verify --samples 200", &out) == 0);
  CHECK(out.find("FAIL eq:2") != std::string::npos);
  CHECK(run("verify --samples 200 --json -", &out) == 0);
  CHECK(out.find("\"steps\"") != std::string::npos);
  CHECK(out.find("§2.1") == std::string::npos);  // stdout is only JSON
  const fs::path bad = fs::temp_directory_path() / "dualpeg_bad_derivations";
  fs::create_directories(bad);
  fs::copy_file(kDir + "/paper.toml", bad / "paper.toml", fs::copy_options::overwrite_existing);
  std::ofstream(bad / "x.toml") << "section = \"2.2\"\ntitle = 1\n";
  CHECK(run("verify --derivations " + bad.string(), &out) == 2);
  CHECK(out.find("x.toml:2") != std::string::npos);
  CHECK(run(std::string("derive --contacts ") + DUALPEG_SOURCE_DIR +
                "/examples/contacts/single-peg.toml",
            &out) == 0);
  // Hand: Y = −μ(1 + λ)X + λ and the mirror −λ, in the canonical print.
  CHECK(out.find("as given: Y = -mu*(1 + lambda)*X + lambda\n") != std::string::npos);
  CHECK(out.find("mirrored (x -> -x): Y = -mu*(1 + lambda)*X - lambda\n") != std::string::npos);
  CHECK(out.find("latex: Y = -\\mu \\left(1 + \\lambda\\right) X + \\lambda\n") !=
        std::string::npos);
  CHECK(run("derive --contacts /nonexistent.toml", &out) == 2);
}
#endif
