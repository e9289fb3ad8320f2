// The file readers directly: geometry TOML and wrench CSV, including every
// input the fuzzers ever found crashing (fuzz/regressions/, replayed here).
#include <catch2/catch.hpp>
#include <filesystem>

#include "dualpeg/diagram.hpp"
#include "dualpeg/errors.hpp"
#include "run.hpp"
#include "support/options.hpp"
#include "support/wrench_csv.hpp"

using namespace dualpeg;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

TEST_CASE("wrench CSV: header in any order, rows without header, bad rows kept apart") {
  auto rows = cli::parse_wrench_csv("m,fx,fz\n3,1,10\n\n9,2,x\n", "w.csv");
  REQUIRE(rows.size() == 2);
  REQUIRE(rows[0].error.empty());
  REQUIRE(rows[0].wrench == Eigen::Vector3d(1, 10, 3));
  REQUIRE(rows[0].line == 2);
  REQUIRE(rows[1].line == 4);
  REQUIRE_THAT(rows[1].error, Contains("fz must be a number"));
  rows = cli::parse_wrench_csv("1,2,3\n4,5\n", "w.csv");
  REQUIRE(rows[0].wrench == Eigen::Vector3d(1, 2, 3));
  REQUIRE_THAT(rows[1].error, Contains("expected at least 3"));
  REQUIRE_THROWS_WITH(cli::parse_wrench_csv("fx,fz,moment\n", "w.csv"),
                      Contains("w.csv:1: header has no column 'm'"));
  REQUIRE_THAT(cli::parse_wrench_csv("1,nan,3\n", "w.csv")[0].error, Contains("fz must be a number"));
  REQUIRE_THAT(cli::parse_wrench_csv("1,inf,3\n", "w.csv")[0].error, Contains("fz must be finite"));
}

TEST_CASE("geometry TOML: d or r1 and r2, every key checked") {
  const Geometry g = cli::parse_geometry_toml("mu = 0.3\nl = 2\nd = 8\nsp = 20\nsh = 21\n", "g");
  REQUIRE(g.r1 == 4);
  REQUIRE(g.r2 == 4);
  REQUIRE_THROWS_WITH(cli::parse_geometry_toml("mu = 0.3\nl = 2\nd = 8\nr1 = 4\nsp = 20\nsh = 21\n", "g"),
                      Contains("either d or r1 and r2"));
  REQUIRE_THROWS_WITH(cli::parse_geometry_toml("mu = 0.3\nl = 2\nr1 = 4\nsp = 20\nsh = 21\n", "g"),
                      Contains("missing key 'd' (or both 'r1' and 'r2')"));
  REQUIRE_THROWS_WITH(cli::parse_geometry_toml("mu = 0.3\nl = 2\nd = 8\nsh = 21\n", "g"),
                      Contains("missing key 'sp'"));
  REQUIRE_THROWS_WITH(cli::parse_geometry_toml("mu = -0.3\nl = 2\nd = 8\nsp = 20\nsh = 21\n", "g"),
                      Contains("g: geometry: mu (friction coefficient) must be > 0"));
  REQUIRE_THROWS_WITH(cli::parse_geometry_toml("mu = nan\nl = 2\nd = 8\nsp = 20\nsh = 21\n", "g"),
                      Contains("mu must be a finite number"));
  REQUIRE_THROWS_WITH(cli::parse_geometry_toml("[mu]\nl = 2\n", "g"), Contains("g:1: 'mu' must be a number"));
}

TEST_CASE("fuzzer regressions replay without crashing") {
  // Every target's folder must exist and hold inputs: a replay of nothing
  // would pass without testing anything.
  const fs::path root = fs::path(DUALPEG_SOURCE_DIR) / "fuzz" / "regressions";
  for (const char* target : {"geometry", "wrench_csv", "csv_stream"}) {
    INFO(target);
    REQUIRE(fs::is_directory(root / target));
    int replayed = 0;
    for (const auto& entry : fs::directory_iterator(root / target)) {
      const std::string text = cli_test::slurp(entry.path());
      INFO(entry.path());
      try {
        if (std::string(target) == "geometry") {
          const Geometry g = cli::parse_geometry_toml(text, "regression");
          for (Mode m : kAllModes) (void)jamming_region(m, g);
        } else if (std::string(target) == "wrench_csv") {
          (void)cli::parse_wrench_csv(text, "regression");
        } else {
          // The streamed path, through a pipe-like descriptor as classify reads it.
          std::FILE* f = std::fopen(entry.path().c_str(), "rb");
          REQUIRE(f != nullptr);
          cli::WrenchCsvReader reader("regression");
          cli::LineReader lines(::fileno(f), "regression", {}, 64);
          std::string_view line;
          try {
            while (lines.next(line)) (void)reader.line(line);
          } catch (...) {
            std::fclose(f);
            throw;
          }
          std::fclose(f);
        }
      } catch (const InputError&) {
      }
      ++replayed;
    }
    REQUIRE(replayed > 0);
  }
}
