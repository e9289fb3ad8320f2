// The parts file (io/parts_file.hpp, issue 23): the bundled three-pin part
// reads as written; every refusal names the file, the line and the entry
// (peg2.r, hole3.x: the issue's spelling, as row.hpp's validate).
#include <catch2/catch.hpp>
#include <cmath>
#include <fmt/format.h>
#include <numbers>

#include "dualpeg/errors.hpp"
#include "dualpeg/io/parts_file.hpp"

using namespace dualpeg;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

// The issue's two-peg example (x, r; x, R), line by line: line numbers matter below.
constexpr std::string_view kIssue = R"(mu = 0.2
[[peg]]
x = -12.0
r = 3.0
[[peg]]
x = 0.0
r = 2.5
[[hole]]
x = -12.0
R = 3.02
[[hole]]
x = 0.01
R = 2.53
)";

std::string with(std::string_view text, std::string_view from, std::string_view to) {
  std::string s(text);
  const auto at = s.find(from);
  REQUIRE(at != std::string::npos);
  s.replace(at, from.size(), to);
  return s;
}

// The refusal of `text`: its field and message.
void refused(const std::string& text, const std::string& field, const std::string& start,
             const std::string& words) {
  try {
    io::parse_parts_toml(text, "p.toml");
    FAIL("accepted; expected a refusal naming " << field);
  } catch (const InputError& e) {
    INFO(e.what());
    CHECK(e.field() == field);
    CHECK_THAT(e.what(), StartsWith(start) && Contains(words));
  }
}

}  // namespace

TEST_CASE("parts file: the issue's example and the bundled three pins", "[row][parts-file]") {
  const io::PartsFile two = io::parse_parts_toml(kIssue, "issue.toml");
  CHECK(two.friction.mu == 0.2);
  REQUIRE(two.row.size() == 2);
  CHECK(two.row.pegs[1].x == 0.0);
  CHECK(two.row.pegs[1].r == 2.5);
  CHECK(two.row.holes[1].x == 0.01);
  CHECK(two.row.holes[0].R == 3.02);
  CHECK(two.row.holes[0].chamfer.width == 0);

  const io::PartsFile three =
      io::read_parts_file(std::string(DUALPEG_SOURCE_DIR) + "/geometries/parts/three-pins.toml");
  REQUIRE(three.row.size() == 3);
  CHECK(three.row.pegs[2].x == 9.0);
  CHECK(three.row.holes[2].R == 2.03);
  CHECK(three.row.holes[1].chamfer.width == 0.2);
  CHECK(std::abs(three.row.holes[1].chamfer.angle - std::numbers::pi / 4) <= 1e-15);
  // Integers are numbers too.
  CHECK(io::parse_parts_toml(with(kIssue, "r = 3.0", "r = 3"), "p").row.pegs[0].r == 3.0);
}

TEST_CASE("parts file: bad input names the file, the line and the entry", "[row][parts-file][input]") {
  // Keys: unknown at the top and in an entry, not numbers, missing.
  refused(with(kIssue, "mu = 0.2", "mu = 0.2\nmux = 1"), "", "p.toml:2: ", "unknown key 'mux'");
  refused(with(kIssue, "r = 2.5", "r = 2.5\nd = 5"), "peg2", "p.toml:8: ",
          "peg2: unknown key 'd' (expected x, r)");
  refused(with(kIssue, "R = 2.53", "R = 2.53\nchamfer_angel = 30"), "hole2", "p.toml:14: ",
          "unknown key 'chamfer_angel'");
  refused(with(kIssue, "r = 2.5", "r = \"2.5\""), "peg2.r", "p.toml:7: ", "peg2.r must be a number");
  refused(with(kIssue, "x = 0.01", "x = [0.01]"), "hole2.x", "p.toml:12: ", "must be a number");
  refused(with(kIssue, "r = 2.5\n", ""), "peg2.r", "p.toml:5: ", "peg2.r is missing");
  refused(with(kIssue, "R = 3.02\n", ""), "hole1.R", "p.toml:8: ", "hole1.R is missing");
  refused(with(kIssue, "mu = 0.2\n", ""), "mu", "p.toml: ", "mu is missing");
  refused(with(kIssue, "mu = 0.2", "mu = \"high\""), "mu", "p.toml:1: ", "mu must be a number");
  refused(with(kIssue, "mu = 0.2", "mu = 0"), "mu", "p.toml:1: ", "must be a finite number > 0");
  refused(with(kIssue, "mu = 0.2", "mu = nan"), "mu", "p.toml:1: ", "finite");
  refused(with(kIssue, "mu = 0.2", "mu = 1e13"), "mu", "p.toml:1: ", "scales");
  refused(with(kIssue, "mu = 0.2", "mu = 0.2\nname = 3"), "name", "p.toml:2: ", "must be a string");
  refused("mu = 0.2\npeg = 3\n", "peg", "p.toml:2: ", "array of tables [[peg]]");
  refused("mu = 0.2\npeg = [1, 2]\n", "peg1", "p.toml:2: ", "must be a table [[peg]]");
  refused("mu = 0.2\npeg = [\n", "", "p.toml:", "malformed TOML");
  // The rules of the parts (row.hpp: validate), at the line of the entry's key.
  refused(with(kIssue, "r = 2.5", "r = -1"), "peg2.r", "p.toml:7: ", "peg2.r must be > 0 (got -1)");
  refused(with(kIssue, "R = 2.53", "R = 2.4"), "hole2.R", "p.toml:13: ",
          "larger than its peg's radius peg2.r = 2.5");
  refused(with(kIssue, "x = 0.0", "x = -7.0"), "peg2.x", "p.toml:6: ", "overlaps peg1");
  refused(with(kIssue, "x = 0.01", "x = -6.5"), "hole2.x", "p.toml:12: ", "overlaps hole1");
  refused(with(kIssue, "x = 0.01", "x = 0.07"), "hole2.x", "p.toml:12: ", "do not fit even untilted");
  refused(with(kIssue, "x = 0.01", "x = inf"), "hole2.x", "p.toml:12: ", "finite");
  refused(with(kIssue, "R = 2.53", "R = 2.53\nchamfer = -0.1"), "hole2.chamfer", "p.toml:14: ", ">= 0");
  refused(with(kIssue, "R = 2.53", "R = 2.53\nchamfer_angle = 90"), "hole2.chamfer_angle",
          "p.toml:14: ", "between 0 and 90");
  refused(with(kIssue, "[[hole]]\nx = 0.01\nR = 2.53\n", ""), "hole", "p.toml:8: ",
          "1 holes for 2 pegs");
  refused("mu = 0.2\n", "peg", "p.toml: ", "at least one peg");
  std::string many = "mu = 0.2\n";
  for (int i = 0; i < 17; ++i) many += fmt::format("[[peg]]\nx = {}\nr = 1\n", 10 * i);
  for (int i = 0; i < 17; ++i) many += fmt::format("[[hole]]\nx = {}\nR = 1.1\n", 10 * i);
  refused(many, "peg", "p.toml:2: ", "at most 16 pegs (got 17)");
  // A user's text in a message is echoed (parse.hpp): a long key is cut.
  refused(with(kIssue, "mu = 0.2", "mu = 0.2\n" + std::string(200, 'k') + " = 1"), "", "p.toml:2: ",
          "…(200 bytes)");
}
