// dualpeg envelope on the command line: JSON fields, exit status 2 for bad
// ranges, 3 for a solver that does not converge.
#include <catch2/catch.hpp>
#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <sys/wait.h>

namespace {

struct Run {
  int status;
  std::string out;
};

Run run(const std::string& args) {
  const std::string cmd = std::string(DUALPEG_CLI) + " " + args + " 2>/dev/null";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  REQUIRE(pipe);
  std::string out;
  std::array<char, 4096> buf;
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  const int rc = ::pclose(pipe);
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, out};
}

}  // namespace

TEST_CASE("envelope --json - writes clean JSON with every field") {
  const Run r = run("envelope --mode four-point --k-range 0.5:inf --q-range 0.5:2 "
                    "--mu-range 0.15:0.3 --samples 21 --solver both --json -");
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);  // nothing but JSON on stdout (no Ipopt banner)
  REQUIRE(j["samples"].size() == 21);
  const auto& s = j["samples"][0];
  for (const char* key : {"x", "upper_min", "upper_max", "upper_min_at", "upper_max_at"})
    CHECK(s.contains(key));
  CHECK(s["upper_min"].get<double>() <= s["upper_max"].get<double>());
  CHECK(j["guaranteed_region"].contains("vertices"));
  CHECK(j["guaranteed_region"].contains("area"));
  for (const char* key : {"k", "q", "mu", "area"}) CHECK(j["worst_case"].contains(key));
  for (const char* solver : {"ipopt", "nlopt"}) {
    CHECK(j["solvers"][solver]["max_deviation"].get<double>() <= 1e-8);
    CHECK(j["solvers"][solver].contains("iterations"));
    CHECK(j["solvers"][solver].contains("seconds"));
  }
}

TEST_CASE("envelope refuses bad ranges (exit 2) and reports non-convergence (exit 3)") {
  CHECK(run("envelope --mode three-point-outer --k-range 2:1").status == 2);
  CHECK(run("envelope --mode three-point-outer --k-range -1:1").status == 2);
  CHECK(run("envelope --mode three-point-outer --k-range nan:1").status == 2);
  CHECK(run("envelope --mode three-point-outer --k-range 0:1 --mu-range 0:0.2").status == 2);
  CHECK(run("envelope --mode three-point-outer --k-range 0:1 --q-range 0:1").status == 2);
  CHECK(run("envelope --mode two-point-inner --k-range 0:1").status == 2);
  const Run fail = run("envelope --mode three-point-inner --k-range 0.1:10 --mu-range 0.1:0.4 "
                       "--solver ipopt --max-iterations 1 --json -");
  CHECK(fail.status == 3);
  CHECK(fail.out.empty());
  CHECK(run("envelope --mode three-point-inner --k-range 0.1:10 --mu-range 0.1:0.4 "
            "--solver nlopt --max-iterations 1")
            .status == 3);
}

TEST_CASE("classify --k-range classifies against the guaranteed region") {
  // k ∈ [0.5, 3], three-point outer, default geometry: the region at k = 3,
  // + line Y = −1.15·X + 3.25 (eq. 15): Y = 0.2 at X = 0 has margin 3.05/√(1 + 1.15²).
  const Run r = run("classify --mode three-point-outer --k-range 0.5:3 --wrench 0,1,1 --json -");
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["status"] == "slide");
  CHECK(j["margin"].get<double>() == Approx(3.05 / std::sqrt(1 + 1.15 * 1.15)).epsilon(1e-9));
  CHECK(run("classify --mode three-point-outer --k-range 3:0.5 --wrench 0,1,1").status == 2);
}
