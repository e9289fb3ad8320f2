// The field of an InputError (errors.hpp) and the command line's spelling of
// it (cli/support/spelling.hpp): the library names its own field, the command
// prints its flag, byte for byte the message it printed when the library
// wrote the flag itself.
#include <catch2/catch.hpp>

#include <set>
#include <string>

#include "dualpeg/design.hpp"
#include "dualpeg/errors.hpp"
#include "run.hpp"
#include "support/spelling.hpp"

using namespace dualpeg;

TEST_CASE("InputError: a message-only error has no field; a field's message is field + rest") {
  const InputError plain("contact set is empty");
  CHECK(plain.field().empty());
  CHECK(std::string(plain.what()) == "contact set is empty");
  CHECK(spelled(plain, cli::kFlagSpelling) == "contact set is empty");

  const InputError first(Field{"box_points"}, " must be between 2 and 50 (got 1)");
  CHECK(first.field() == "box_points");
  CHECK(std::string(first.what()) == "box_points must be between 2 and 50 (got 1)");
  CHECK(first.spelled_as("--box-points") == "--box-points must be between 2 and 50 (got 1)");

  const InputError inside("does not enter: lateral error 3 > chamfer 0 + clearance 0.025 (", Field{"error.eps0"}, ")");
  CHECK(std::string(inside.what()) == "does not enter: lateral error 3 > chamfer 0 + clearance 0.025 (error.eps0)");
  CHECK(spelled(inside, cli::kFlagSpelling) ==
        "does not enter: lateral error 3 > chamfer 0 + clearance 0.025 (--error EPS0)");
  // A field no table row names keeps the library's spelling.
  CHECK(spelled(InputError(Field{"no_such_field"}, ": x"), cli::kFlagSpelling) == "no_such_field: x");
}

TEST_CASE("the command line spells every field of the design, each by its own flag") {
  std::set<std::string_view> spelled_fields, spellings;
  for (const FieldSpelling& row : cli::kFlagSpelling) {
    CHECK(spelled_fields.insert(row.field).second);  // one row per field
    CHECK(spellings.insert(row.spelling).second);    // two fields never read alike
  }
  for (std::string_view field : kDesignFields) {
    INFO(field);
    CHECK(spelled_fields.count(field) == 1);
  }
}

TEST_CASE("the library's design messages name no flag; the command prints the flag as before") {
  struct Case {
    std::string args, message;  // the command's whole stderr line
  };
  const std::string design = "design --D 10.05 --chamfer 0.5 --mu-range 0.15:0.25 --depth-max 6 "
                             "--bounds KX=1:100,KTHETA=1e2:1e5,LC=0:60 ";
  for (const Case& c :
       {Case{design + "--error-box=0.3:-0.3,0:0.001", "dualpeg: --error-box EPS: the range is inverted (0.3 > -0.3)\n"},
        Case{design + "--error-box=0:0.1,0.002:-0.002",
             "dualpeg: --error-box THETA: the range is inverted (0.002 > -0.002)\n"},
        // The default pegs (r = 5, pitch 30) in holes R = 5.025 at pitch 30.02: each peg has
        // 0.025 - 0.01 of play on the side where the pitches differ, clearance 0.015.
        Case{"insert --D 10.05 --compliance 10,1e4,50 --error 3,0 --depth-max 6",
             "dualpeg: does not enter: lateral error 3 > chamfer 0 + clearance 0.015 (--error EPS0)\n"}}) {
    INFO(c.args);
    const auto r = cli_test::run(c.args);
    CHECK(r.status == 2);
    CHECK(r.err == c.message);
    CHECK(r.out.empty());
  }
}
