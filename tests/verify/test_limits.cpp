// Issue 9 (items 3, 9, 12): every expression reader refuses what would blow
// its stack or means nothing, with InputError naming FILE:LINE (the CLI's
// exit 2) — derivation steps, contact positions and the LaTeX reader.
#include <catch2/catch.hpp>

#include <string>

#include "dualpeg/errors.hpp"
#include "dualpeg/verify/contact_set.hpp"
#include "dualpeg/verify/derivation.hpp"
#include "dualpeg/verify/expr.hpp"
#include "dualpeg/verify/latex.hpp"

using namespace dualpeg::verify;
using Catch::Contains;

namespace {
std::string repeat(const std::string& s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}
const std::string kHead = "section = \"2.1\"\ntitle = \"t\"\npegs = \"equal\"\n";
std::string row_step(const std::string& printed) {
  return kHead + "[[step]]\nid = \"eq:1\"\nkind = \"row\"\nrow = \"x\"\nlatex = 'x'\nprinted = \"" +
         printed + "\"\n";
}
std::string contacts(const std::string& x1, const std::string& extra2 = "") {
  return "name = \"t\"\n[[contact]]\nname = \"a\"\nx = \"" + x1 +
         "\"\nz = \"-l\"\nn = 1\n[[contact]]\nname = \"b\"\nx = \"r\"\nz = \"0\"\nn = -1\n" + extra2;
}
}  // namespace

TEST_CASE("deep or long expressions are refused, not recursed into") {
  const std::string deep = repeat("(", 8000) + "f1" + repeat(")", 8000);
  CHECK_THROWS_WITH(parse_section_toml(row_step("Fx + " + deep + " = 0"), "d.toml"),
                    Contains("d.toml:9") && Contains("longer than"));
  const std::string nested = repeat("(", 100) + "f1" + repeat(")", 100);
  CHECK_THROWS_WITH(parse_section_toml(row_step("Fx + " + nested + " = 0"), "d.toml"),
                    Contains("d.toml:9") && Contains("nested 100 brackets deep"));
  CHECK_THROWS_WITH(parse_section_toml(row_step("Fx + " + repeat("- ", 10000) + "f1 = 0"), "d.toml"),
                    Contains("d.toml:9"));
  CHECK_THROWS_WITH(parse_section_toml(row_step("Fx " + repeat("- ", 50) + "f1 = 0"), "d.toml"),
                    Contains("signs in a row"));
  CHECK_THROWS_WITH(parse_contact_set_toml(contacts(repeat("(", 10000) + "r" + repeat(")", 10000)),
                                           "c.toml"),
                    Contains("c.toml:4"));
  CHECK_THROWS_WITH(parse_contact_set_toml(contacts(repeat("-", 10000) + "r"), "c.toml"),
                    Contains("c.toml:4"));
  CHECK_THROWS_AS(read_latex(repeat("\\left(", 5000) + "x" + repeat("\\right)", 5000), "t.toml:1"),
                  dualpeg::InputError);
  CHECK_THROWS_AS(read_latex(repeat("\\frac{1}{", 3000) + "x" + repeat("}", 3000), "t.toml:1"),
                  dualpeg::InputError);
  CHECK_THROWS_AS(read_latex(repeat("-", 10000) + "x", "t.toml:1"), dualpeg::InputError);
}

TEST_CASE("a step printed without '=' or with a doubled one is refused") {
  CHECK_THROWS_WITH(parse_section_toml(row_step("Fx + f1"), "d.toml"),
                    Contains("d.toml:9") && Contains("expected an equation"));
  CHECK_THROWS_WITH(parse_section_toml(row_step("Fx + f1 == 0"), "d.toml"), Contains("'=='"));
  CHECK_THROWS_WITH(parse_section_toml(row_step("Fx + f1 = 0 = f1"), "d.toml"),
                    Contains("d.toml:9") && Contains("one '='"));
  CHECK_THROWS_WITH(parse_section_toml(row_step("Fx + f1 = "), "d.toml"), Contains("empty"));
}

TEST_CASE("contact sets that mean nothing are refused with their line") {
  for (const char* bad : {"Fx", "-r + Fz", "M", "X", "Y*r", "Fx*f2", "f1"}) {
    INFO(bad);
    CHECK_THROWS_WITH(parse_contact_set_toml(contacts(bad), "c.toml"),
                      Contains("c.toml:4") && Contains("may not depend"));
  }
  CHECK_THROWS_WITH(parse_contact_set_toml(contacts("-r", "tied_to = \"a\"\nratio = \"-k\"\n"), "c.toml"),
                    Contains("c.toml:13") && Contains("must be positive"));
  CHECK_THROWS_WITH(parse_contact_set_toml(contacts("-r", "tied_to = \"a\"\nratio = \"1 - k\"\n"), "c.toml"),
                    Contains("must be positive"));
  CHECK_NOTHROW(parse_contact_set_toml(contacts("-r", "tied_to = \"a\"\nratio = \"k/(1 + q)\"\n"), "c.toml"));
  // A contact's name is not a symbol: using one in a position is refused too.
  CHECK_THROWS_WITH(parse_contact_set_toml(contacts("b"), "c.toml"), Contains("c.toml:4"));
  const std::string twice = "name = \"t\"\n[[contact]]\nname = \"a\"\nx = \"-r\"\nz = \"-l\"\nn = 1\n"
                            "[[contact]]\nname = \"a\"\nx = \"r\"\nz = \"0\"\nn = -1\n";
  CHECK_THROWS_WITH(parse_contact_set_toml(twice, "c.toml"),
                    Contains("c.toml:8") && Contains("two contacts are named 'a'"));
  // A line that is not linear in X is the user's error (exit 2), not a solver failure.
  const auto set = parse_contact_set_toml(contacts("-r*k"), "c.toml");
  CHECK_NOTHROW(sliding_line(set.contacts, symbols().r));
}

TEST_CASE("decimals in an expression are read as the exact fractions they denote") {
  using GiNaC::ex;
  using GiNaC::numeric;
  const auto& s = symbols();
  // Hand values: 0.5 = 1/2, .25 = 1/4, 1e-3 = 1/1000, 2.5E+2 = 250, 0.1 = 1/10 exactly
  // (the double 0.1 is 3602879701896397/2^55, so a float reading would not cancel).
  const std::pair<const char*, ex> cases[] = {
      {"0.5", numeric(1, 2)},         {".25", numeric(1, 4)},     {"1e-3", numeric(1, 1000)},
      {"2.5E+2", numeric(250)},       {"1.e1", numeric(10)},      {"0.1*3 - 3/10", numeric(0)},
      {"0.5*Sp + r1", s.Sp / 2 + s.r1}, {"r1 - 1.25*r2", s.r1 - numeric(5, 4) * s.r2},
      {"007", numeric(7)}};
  for (const auto& [text, want] : cases) {
    INFO(text);
    CHECK((parse_expr(text, "t") - want).expand().is_zero());
  }
  // Digits inside a name stay a name: r1e3 is not r·1e3 (and is not declared).
  CHECK_THROWS_WITH(parse_expr("r1e3", "t"), Contains("r1e3"));
  // The limits: 12 digits above and below the line, exponents bounded before any
  // number is built.
  for (const char* bad : {"0.1234567890123", "1e13", "1e999999", "1e-13", "1234567890123.5"}) {
    INFO(bad);
    CHECK_THROWS_WITH(parse_expr(bad, "t.toml:3"), Contains("t.toml:3") && Contains("at most 12 digits"));
  }
  // A contact file (the format of derive and wedge) takes them too.
  CHECK_NOTHROW(parse_contact_set_toml(contacts("-Sp/2 - 0.5*d"), "c.toml"));
}
