// `dualpeg wedge` end to end, and the wedging report of `classify` and `diagram`.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "../cli/run.hpp"
#include "oracle.hpp"

using cli_test::run;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

const std::string kExamples = std::string(DUALPEG_SOURCE_DIR) + "/examples/contacts/";

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = cli_test::scratch_dir() / name;
  std::ofstream(p) << text;
  return p;
}

}  // namespace

TEST_CASE("wedge: the two-point outer example wedges with a balanced witness") {
  const auto r = run("wedge --contacts " + kExamples + "two-point-outer.toml --json -");
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["possible"] == true);
  REQUIRE_THAT(j["reason"].get<std::string>(), Contains("f1 and f2 wedge"));
  REQUIRE(j["witness"].size() == 2);
  // Default geometry: f1 at (−Sp/2 − r, −l) = (−20, −5), n = +x; f2 at (20, 0), n = −x.
  const std::vector<dualpeg::FrictionContact> cs{{"f1", {-20, -5}, {1, 0}, 0.2},
                                                 {"f2", {20, 0}, {-1, 0}, 0.2}};
  std::vector<dualpeg::ContactForce> w;
  for (const auto& f : j["witness"]) {
    REQUIRE(f.contains("site"));
    w.push_back({f["site"], f["normal"], f["tangential"]});
  }
  REQUIRE(w[0].name == "f1");
  const auto c = wedge_test::check_witness(cs, w);
  CHECK(c.force <= 1e-12);
  CHECK(c.moment <= 1e-11);
  CHECK(c.cone <= 1e-12);
}

TEST_CASE("wedge: depth and friction decide, text output names the verdict") {
  // l = 9 > μ(Sp + d) = 8: no wedge; μ = 0.25 gives 10 > 9: wedge.
  auto r = run("wedge --contacts " + kExamples +
               "two-point-outer.toml --mu 0.2 --l 9 --d 10 --sp 30 --sh 29.98");
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("wedging not possible"));
  r = run("wedge --contacts " + kExamples +
          "two-point-outer.toml --mu 0.25 --l 9 --d 10 --sp 30 --sh 29.98");
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("wedging possible"));
  CHECK_THAT(r.out, Contains("witness"));
  // Whitney's single peg: l < μ d = 2.
  r = run("wedge --contacts " + kExamples + "single-peg.toml --mu 0.2 --l 1.9 --d 10 --sp 30 --sh 29.98");
  CHECK_THAT(r.out, Contains("wedging possible"));
  r = run("wedge --contacts " + kExamples + "single-peg.toml --mu 0.2 --l 2.1 --d 10 --sp 30 --sh 29.98");
  CHECK_THAT(r.out, Contains("wedging not possible"));
  // A tied contact set: the tie is reported as not used.
  r = run("wedge --contacts " + kExamples + "three-point-outer.toml --json -");
  REQUIRE(r.status == 0);
  CHECK(nlohmann::json::parse(r.out)["ties_ignored"] == true);
}

TEST_CASE("wedge: bad input exits 2 naming the field, and writes no file") {
  const std::string head = "[[contact]]\nname = \"f1\"\nx = \"r\"\nz = \"0\"\nn = 1\n";
  struct Case {
    std::string file, message;
  };
  const Case cases[] = {
      {head + "[[contact]]\nname = \"f2\"\nx = \"k*r\"\nz = \"0\"\nn = -1\n", "contact 'f2': x"},
      {head + "[[contact]]\nname = \"f2\"\nx = \"r\"\nz = \"1/(l-5)\"\nn = -1\n", "contact 'f2': z"},
      {"[[contact]]\nname = \"f1\"\nx = \"r\"\nz = \"0\"\nn = 2\n", "n = 1 or n = -1"},
      {head + "mu = 0.3\n", "unknown key 'mu'"},
      {"[[contact]]\nname = \"f1\"\nz = \"0\"\nn = 1\n", "needs 'x'"},
      {"name = \"nothing\"\n", "expected [[contact]]"},
  };
  const fs::path out = cli_test::scratch_dir() / "wedge-out.json";
  for (const auto& c : cases) {
    fs::remove(out);
    const fs::path in = write("bad.toml", c.file);
    const auto r = run("wedge --contacts " + in.string() + " --json " + out.string());
    INFO(c.file);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Contains(c.message));
    CHECK(r.out.empty());
    CHECK_FALSE(fs::exists(out));
  }
  const auto r = run("wedge --contacts /nonexistent/contacts.toml");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Contains("/nonexistent/contacts.toml"));
}

TEST_CASE("classify and diagram report wedging of the mode's small-angle contacts") {
  // The example: default two-point outer (d = 10, Sp = 30, l = 5, μ = 0.2)
  // slides under (0, 10, 0) yet can wedge, l = 5 < μ(Sp + d) = 8.
  auto r = run("classify --mode two-point-outer --wrench 0,10,0");
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("slide") && Contains("; wedging possible at this depth: a slide verdict "
                                                  "does not guarantee motion"));
  r = run("classify --mode two-point-outer --wrench 0,10,0 --json -");
  REQUIRE(r.status == 0);
  auto j = nlohmann::json::parse(r.out);
  CHECK(j["wedging"]["possible"] == true);
  CHECK(j["wedging"]["tilts"].size() == 2);
  // Deep enough (l = 9 > 8) it cannot.
  r = run("classify --mode two-point-outer --mu 0.2 --l 9 --d 10 --sp 30 --sh 29.98 --wrench 0,10,0 --json -");
  REQUIRE(r.status == 0);
  CHECK(nlohmann::json::parse(r.out)["wedging"]["possible"] == false);
  // Default two-point inner: l = 5 > μ(Sp − d) = 4.
  r = run("classify --mode two-point-inner --wrench 1,10,3");
  CHECK_THAT(r.out, Contains("no wedging at this depth"));
  r = run("diagram --mode four-point --json -");
  REQUIRE(r.status == 0);
  j = nlohmann::json::parse(r.out);
  CHECK(j["wedging"]["possible"] == true);
  CHECK(j["wedging"]["contacts"] == "small-angle");
  r = run("diagram --mode two-point-inner");
  CHECK_THAT(r.out, Contains("no wedging at this depth"));
}
