// The diagram and classify subcommands end to end: outputs, contracts (JSON
// keys), exit statuses and messages.
#include <catch2/catch.hpp>
#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>

#include "run.hpp"

using cli_test::run;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

TEST_CASE("diagram --json has the documented keys and the model's numbers") {
  const auto r = run("diagram --mode two-point-inner --mu 0.2 --l 5 --d 10 --sp 30 --sh 30.02 --json -");
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);  // stdout holds only the JSON
  REQUIRE(j["mode"] == "two-point-inner");
  REQUIRE(j["geometry"]["mu"] == 0.2);
  REQUIRE(j["lines"].size() == 2);
  REQUIRE(j["lines"][0]["tilt"] == "+");
  REQUIRE(j["lines"][1]["tilt"] == "-");
  // Eq. (7) by hand: m = 0.2 (30/10 - 2.5 - 1) = -0.1, c = ±λ = ±2.5, |X| ≤ 5.
  REQUIRE(j["lines"][0]["slope"].get<double>() == Approx(-0.1));
  REQUIRE(j["lines"][0]["intercept"].get<double>() == Approx(2.5));
  REQUIRE(j["lines"][1]["intercept"].get<double>() == Approx(-2.5));
  REQUIRE(j["lines"][0]["x_min"].get<double>() == Approx(-5));
  REQUIRE(j["lines"][0]["x_max"].get<double>() == Approx(5));
  REQUIRE(j["paper"]["lines"].size() == 2);
  REQUIRE(j["paper"]["max_abs_deviation"].get<double>() < 1e-12);
  REQUIRE(j["region"]["area"].get<double>() == Approx(50));
  REQUIRE(j["region"]["vertices"].size() == 4);
}

TEST_CASE("one-point lines are vertical") {
  const auto r = run("diagram --mode one-point --json -");
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["lines"][0]["vertical"] == true);
  REQUIRE(j["lines"][0]["x"].get<double>() == Approx(-5));
  REQUIRE(j["region"]["area"].is_null());
}

TEST_CASE("diagram writes csv, svg and png files") {
  const auto dir = cli_test::scratch_dir();
  const auto r = run("diagram --mode three-point-outer --k 2 --csv " + (dir / "d.csv").string() +
                     " --svg " + (dir / "d.svg").string() + " --png " + (dir / "d.png").string());
  REQUIRE(r.status == 0);
  REQUIRE_THAT(cli_test::slurp(dir / "d.csv"), Contains("series,x,y"));
  REQUIRE_THAT(cli_test::slurp(dir / "d.svg"), Contains("<svg"));
  REQUIRE(fs::file_size(dir / "d.png") > 1000);
}

TEST_CASE("classify --wrench prints the verdict") {
  // Default two-point inner: (X, Y) = (0.1, 0.06) is deep inside.
  auto r = run("classify --mode two-point-inner --wrench 1,10,3");
  REQUIRE(r.status == 0);
  REQUIRE_THAT(r.out, Contains("slide"));
  r = run("classify --mode two-point-inner --wrench 1,10,300");
  REQUIRE(r.status == 0);
  REQUIRE_THAT(r.out, Contains("jam"));
  r = run("classify --mode two-point-inner --wrench 1,-10,3 --json -");
  REQUIRE(r.status == 0);
  REQUIRE(nlohmann::json::parse(r.out)["status"] == "no-insertion-force");
}

TEST_CASE("classify --csv writes each row back with x, y, status, margin") {
  const auto dir = cli_test::scratch_dir();
  {
    std::ofstream in(dir / "w.csv");
    in << "fx,fz,m\n0,10,0\n1,10,300\n1,0,0\nabc,10,0\n";
  }
  const auto r = run("classify --mode two-point-inner --csv " + (dir / "w.csv").string() + " --out -");
  REQUIRE(r.status == 0);
  REQUIRE_THAT(r.out, Contains("fx,fz,m,x,y,status,margin"));
  REQUIRE_THAT(r.out, Contains(",slide,"));
  REQUIRE_THAT(r.out, Contains(",jam,"));
  REQUIRE_THAT(r.out, Contains("no-insertion-force"));
  REQUIRE_THAT(r.out, Contains("invalid"));
  REQUIRE_THAT(r.err, Contains("w.csv:5"));
}

TEST_CASE("bad input: exit 2, one message, no output file") {
  const auto dir = cli_test::scratch_dir();
  const auto out = (dir / "never.json").string();
  struct Case {
    std::string args, says;
  };
  const Case cases[] = {
      {"diagram --mode five-point", "unknown mode 'five-point'"},
      {"diagram --mode two-point-inner --mu 0 --l 5 --d 10 --sp 30 --sh 31", "mu (friction coefficient) must be > 0"},
      {"diagram --mode two-point-inner --mu nan --l 5 --d 10 --sp 30 --sh 31", "--mu must be a number (got 'nan')"},
      {"diagram --mode two-point-inner --mu inf --l 5 --d 10 --sp 30 --sh 31", "--mu must be finite"},
      {"diagram --mode two-point-inner --mu abc --l 5 --d 10 --sp 30 --sh 31", "--mu must be a number"},
      {"diagram --mode two-point-inner --mu 0.2 --l 5 --d 10 --sp 5 --sh 31", "the pegs overlap"},
      {"diagram --mode two-point-inner --mu 0.2 --l 5 --d 10 --sp 30", "missing --sh"},
      {"diagram --mode two-point-outer --mu 0.2 --l 5 --d 10 --sp 30 --sh 31", "needs Sp > Sh"},
      {"diagram --mode three-point-outer --k -1", "--k must be >= 0"},
      {"diagram --mode four-point --q nan", "--q must be a number >= 0 or 'inf'"},
      {"diagram --mode two-point-inner --geometry /nonexistent.toml", "cannot read /nonexistent.toml"},
      {"classify --mode two-point-inner --wrench 1,2", "--wrench must be FX,FZ,M"},
      {"classify --mode two-point-inner --wrench 1,x,2", "--wrench FZ must be a number"},
  };
  for (const auto& c : cases) {
    INFO(c.args);
    const auto r = run(c.args + " --json " + out);
    REQUIRE(r.status == 2);
    REQUIRE_THAT(r.err, Contains(c.says));
    REQUIRE_FALSE(fs::exists(out));
  }
}

TEST_CASE("a mode is analysed against its condition when --any-spacing is given") {
  const auto r = run("diagram --mode two-point-outer --mu 0.2 --l 5 --d 10 --sp 30 --sh 31 --any-spacing --json -");
  REQUIRE(r.status == 0);
}

TEST_CASE("geometry files: values, line numbers of errors") {
  const auto dir = cli_test::scratch_dir();
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  const auto good = write("g.toml", "mu = 0.25\nl = 4\nr1 = 5\nr2 = 4\nsp = 30\nsh = 30\n");
  auto r = run("diagram --mode four-point --geometry " + good + " --json -");
  REQUIRE(r.status == 0);
  REQUIRE(nlohmann::json::parse(r.out)["geometry"]["r2"] == 4.0);
  r = run("diagram --mode four-point --geometry " + write("bad1.toml", "mu = 0.2\nl = = 4\n"));
  REQUIRE(r.status == 2);
  REQUIRE_THAT(r.err, Contains("bad1.toml:2"));
  r = run("diagram --mode four-point --geometry " + write("bad2.toml", "mu = 0.2\nl = 4\nd = 10\nsp = 30\nsh = 30\nspeed = 3\n"));
  REQUIRE(r.status == 2);
  REQUIRE_THAT(r.err, Contains("bad2.toml:6: unknown key 'speed'"));
  r = run("diagram --mode four-point --geometry " + write("bad3.toml", "mu = 'x'\nl = 4\nd = 10\nsp = 30\nsh = 30\n"));
  REQUIRE(r.status == 2);
  REQUIRE_THAT(r.err, Contains("bad3.toml:1: 'mu' must be a number"));
}

TEST_CASE("the bundled geometry files are the built-in defaults") {
  const std::string dir = std::string(DUALPEG_SOURCE_DIR) + "/geometries/";
  const std::pair<const char*, const char*> pairs[] = {{"two-point-inner", "inner.toml"},
                                                       {"three-point-outer", "outer.toml"},
                                                       {"four-point", "four-point.toml"}};
  for (auto [mode, file] : pairs) {
    const auto a = run(std::string("diagram --mode ") + mode + " --json -");
    const auto b = run(std::string("diagram --mode ") + mode + " --geometry " + dir + file + " --json -");
    REQUIRE(a.status == 0);
    REQUIRE(b.status == 0);
    REQUIRE(nlohmann::json::parse(a.out)["geometry"] == nlohmann::json::parse(b.out)["geometry"]);
  }
}

TEST_CASE("the boundary tolerance must be a finite number >= 0") {
  auto r = run("classify --mode two-point-inner --wrench 1,10,3 --tol nan");
  REQUIRE(r.status == 2);
  REQUIRE_THAT(r.err, Contains("--tol must be a number (got 'nan')"));
  r = run("classify --mode two-point-inner --wrench 1,10,3 --tol -1");
  REQUIRE(r.status == 2);
  REQUIRE_THAT(r.err, Contains("--tol must be >= 0"));
  // A wide tolerance turns a point 0.5 inside the edge X = 5 into "boundary".
  r = run("classify --mode two-point-inner --wrench 45,10,-22.5 --tol 0.6");
  REQUIRE(r.status == 0);
  REQUIRE_THAT(r.out, Contains("boundary"));
}

TEST_CASE("insert's diagram marks the jam's point, and a located phase is a path of its records") {
  const fs::path dir = cli_test::scratch_dir();
  // The guide's jam example (docs/insertion.md). The last step is no equilibrium: as the push
  // grows without bound the wrench point goes to X = Fx/Fz -> 0, Y = M/(r·Fz) -> the axial
  // reaction's own moment arm, Lc·sin θ / r (the support's axis sits Lc above the tips and is
  // tilted by θ): Lc = 4000, r = 5.
  const std::string jam = "insert --D 10.05 --chamfer 0.5 --compliance 10,1e4,4000 --error -20,0.005 "
                          "--depth-max 12 ";
  const auto r = run(jam + "--svg " + (dir / "jam.svg").string() + " --json -");
  REQUIRE(r.status == 0);
  const auto last = nlohmann::json::parse(r.out)["steps"].back();
  REQUIRE(last["diagram_point"].is_object());
  const double x = last["diagram_point"]["x"], y = last["diagram_point"]["y"], theta = last["theta"];
  REQUIRE(x == 0.0);
  REQUIRE(y == Approx(4000 * std::sin(theta) / 5).epsilon(1e-12));
  char want[128];
  std::snprintf(want, sizeof want, "jammed (l = %.3g)", double(last["depth"]));
  REQUIRE_THAT(cli_test::slurp(dir / "jam-diagram.svg"), Contains(want));
  // The guide's first example (docs/insertion.md) passes one-point contact within one grid step
  // of 12/240 = 0.05 mm. Its events are located (insertion.hpp), and each is recorded on both
  // sides, so the one-point phase has: the event step that starts it, the grid steps strictly
  // inside it, and the "before:" side of the event that ends it. The phase lies within (0.45,
  // 0.55), so one grid step (0.5) falls inside: 2 + 1 records, the grid steps counted from the
  // grid's own arithmetic (support depth k·0.05) between the two located ends.
  const auto f = run("insert --D 10.05 --chamfer 0.5 --compliance 10,1e4,50 --error 0.3,0.002 "
                     "--depth-max 12 --steps 240 --json - --svg " + (dir / "far.svg").string());
  REQUIRE(f.status == 0);
  int one_point_steps = 0, event_sides = 0;
  double from = 1e300, to = -1e300;
  const auto far = nlohmann::json::parse(f.out);  // kept: the loop must not range over a temporary's part
  for (const auto& st : far["steps"]) {
    if (st["state"]["label"] != "one-point" || !st["diagram_point"].is_object()) continue;
    ++one_point_steps;
    const double z = st["support_depth"];
    from = std::min(from, z), to = std::max(to, z);
    if (st["event"].is_string() && !st["event"].get<std::string>().empty()) ++event_sides;
  }
  REQUIRE(from > 0.45);
  REQUIRE(to < 0.55);
  int grid_inside = 0;
  for (int k = 0; k <= 240; ++k) grid_inside += from < k * 0.05 && k * 0.05 < to;
  REQUIRE(grid_inside == 1);
  REQUIRE(event_sides == 2);
  REQUIRE(one_point_steps == event_sides + grid_inside);
  // A state's path of one record would be drawn as a dot (gnuplot's pt 7 glyph, #gpPt6); with
  // both sides of each event recorded the one-point phase is a line of three points, and no state
  // of this run has a single record.
  REQUIRE_THAT(cli_test::slurp(dir / "far-diagram.svg"), !Contains("#gpPt6"));
}
