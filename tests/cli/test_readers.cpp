// The file readers directly: geometry TOML and wrench CSV, including every
// input the fuzzers ever found crashing (fuzz/regressions/, replayed here).
#include <catch2/catch.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "dualpeg/diagram.hpp"
#include "dualpeg/errors.hpp"
#include "dualpeg/io/parts_file.hpp"
#include "dualpeg/io/wrench_csv.hpp"
#include "dualpeg/row.hpp"
#include "dualpeg/parse.hpp"
#include "run.hpp"
#include "support/options.hpp"

using namespace dualpeg;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

TEST_CASE("wrench CSV: header in any order, rows without header, bad rows kept apart") {
  auto rows = io::parse_wrench_csv("m,fx,fz\n3,1,10\n\n9,2,x\n", "w.csv");
  REQUIRE(rows.size() == 2);
  REQUIRE(rows[0].error.empty());
  REQUIRE(rows[0].wrench == Eigen::Vector3d(1, 10, 3));
  REQUIRE(rows[0].line == 2);
  REQUIRE(rows[1].line == 4);
  REQUIRE_THAT(rows[1].error, Contains("fz must be a number"));
  rows = io::parse_wrench_csv("1,2,3\n4,5\n", "w.csv");
  REQUIRE(rows[0].wrench == Eigen::Vector3d(1, 2, 3));
  REQUIRE_THAT(rows[1].error, Contains("expected at least 3"));
  REQUIRE_THROWS_WITH(io::parse_wrench_csv("fx,fz,moment\n", "w.csv"),
                      Contains("w.csv:1: header has no column 'm'"));
  REQUIRE_THAT(io::parse_wrench_csv("1,nan,3\n", "w.csv")[0].error, Contains("fz must be a number"));
  REQUIRE_THAT(io::parse_wrench_csv("1,inf,3\n", "w.csv")[0].error, Contains("fz must be finite"));
}

TEST_CASE("geometry TOML: d or r1 and r2, every key checked") {
  const Geometry g = io::parse_geometry_toml("mu = 0.3\nl = 2\nd = 8\nsp = 20\nsh = 21\n", "g");
  REQUIRE(g.r1 == 4);
  REQUIRE(g.r2 == 4);
  REQUIRE_THROWS_WITH(io::parse_geometry_toml("mu = 0.3\nl = 2\nd = 8\nr1 = 4\nsp = 20\nsh = 21\n", "g"),
                      Contains("either d or r1 and r2"));
  REQUIRE_THROWS_WITH(io::parse_geometry_toml("mu = 0.3\nl = 2\nr1 = 4\nsp = 20\nsh = 21\n", "g"),
                      Contains("missing key 'd' (or both 'r1' and 'r2')"));
  REQUIRE_THROWS_WITH(io::parse_geometry_toml("mu = 0.3\nl = 2\nd = 8\nsh = 21\n", "g"),
                      Contains("missing key 'sp'"));
  REQUIRE_THROWS_WITH(io::parse_geometry_toml("mu = -0.3\nl = 2\nd = 8\nsp = 20\nsh = 21\n", "g"),
                      Contains("g: geometry: mu (friction coefficient) must be > 0"));
  REQUIRE_THROWS_WITH(io::parse_geometry_toml("mu = nan\nl = 2\nd = 8\nsp = 20\nsh = 21\n", "g"),
                      Contains("mu must be a finite number"));
  REQUIRE_THROWS_WITH(io::parse_geometry_toml("[mu]\nl = 2\n", "g"), Contains("g:1: 'mu' must be a number"));
}

TEST_CASE("counts and seeds: one exact grammar (parse_whole), one range for sample counts") {
  constexpr std::uint64_t kMax = ~std::uint64_t{0};
  // By hand: each text's value, read without a double.
  for (const auto& [text, value] : std::vector<std::pair<std::string, std::uint64_t>>{
           {"0", 0}, {"-0", 0}, {"+0.0e5", 0}, {"0e99999999999999999999999", 0}, {"1e6", 1000000},
           {"2.50e3", 2500}, {"1.", 1}, {".5e1", 5}, {"+7", 7}, {"1234500e-2", 12345},
           {"9007199254740993", 9007199254740993ull},  // 2^53 + 1: not a double
           {"1e19", 10000000000000000000ull}, {"18446744073709551615", kMax},
           {"1.8446744073709551615e19", kMax}, {"000000000000000000000000042", 42}}) {
    INFO(text);
    CHECK(parse_whole(text, "--n", 0, kMax) == value);
  }
  // A value and the same digits with the point moved and an exponent to put it
  // back (formatting, not parsing, makes the text): read back exactly.
  std::uint64_t v = 0x9E3779B97F4A7C15ull;
  for (int trial = 0; trial < 200; ++trial) {
    v = v * 6364136223846793005ull + 1442695040888963407ull;  // Knuth's MMIX LCG
    const std::string digits = std::to_string(v >> (trial % 64));
    const std::size_t point = static_cast<std::size_t>(trial) % (digits.size() + 1);
    const std::string text = digits.substr(0, point) + "." + digits.substr(point) + "0e" +
                             std::to_string(digits.size() - point);
    INFO(text);
    CHECK(parse_whole(text, "--n", 0, kMax) == v >> (trial % 64));
  }
  // Refusals: one message each, the field named; the maximum the same for -1 and 2^64.
  const std::string seed_range = "--seed must be a whole number from 0 to 18446744073709551615";
  for (const char* bad : {"-1", "18446744073709551616", "1.5", "1e20", "1e-400", "inf", "-5e0",
                          "1e99999999999999999999999"}) {
    INFO(bad);
    CHECK_THROWS_WITH(cli::parse_uint64(bad, "--seed"), Contains(seed_range + " (got '" + bad + "')"));
  }
  for (const char* bad : {"0x10", " 1", "1 ", "", "1e", "e5", "nan", "1_000", "--1"}) {
    INFO(bad);
    CHECK_THROWS_WITH(cli::parse_uint64(bad, "--seed"), Contains("--seed must be a number"));
  }
  // Sample counts: [1, 2^53] everywhere, a command's own cap below it.
  CHECK(cli::parse_samples("9007199254740992", "--samples") == kMaxSamples);
  CHECK_THROWS_WITH(cli::parse_samples("9007199254740993", "--samples"),
                    Contains("--samples must be a whole number from 1 to 9007199254740992 (2^53) (got '9007199254740993')"));
  CHECK_THROWS_WITH(cli::parse_samples("0", "--samples"), Contains("from 1 to"));
  CHECK_THROWS_WITH(cli::parse_samples("1e6", "--samples", 2, 100000), Contains("from 2 to 100000"));
  CHECK_THROWS_WITH(cli::parse_samples("1e20", "--samples", 1, kMax), Contains("from 1 to 9007199254740992 (2^53)"));
  CHECK_NOTHROW(check_samples(kMaxSamples, "samples"));
  CHECK_THROWS_WITH(check_samples(kMaxSamples + 1, "samples"),
                    Contains("samples must be a whole number from 1 to 9007199254740992 (2^53) (got 9007199254740993)"));
  CHECK_THROWS_WITH(check_samples(1, "states samples", 2, 10), Contains("from 2 to 10 (got 1)"));
  CHECK(cli::parse_count("1e3", "--threads", 1, 1024) == 1000);
  CHECK_THROWS_WITH(cli::parse_count("1e9", "--threads", 1, 1024), Contains("--threads must be a whole number from 1 to 1024"));
}

TEST_CASE("fuzzer regressions replay without crashing") {
  // Every target's folder must exist and hold inputs: a replay of nothing
  // would pass without testing anything.
  const fs::path root = fs::path(DUALPEG_SOURCE_DIR) / "fuzz" / "regressions";
  for (const char* target : {"geometry", "parts", "wrench_csv", "csv_stream"}) {
    INFO(target);
    REQUIRE(fs::is_directory(root / target));
    int replayed = 0;
    for (const auto& entry : fs::directory_iterator(root / target)) {
      const std::string text = cli_test::slurp(entry.path());
      INFO(entry.path());
      try {
        if (std::string(target) == "geometry") {
          const Geometry g = io::parse_geometry_toml(text, "regression");
          for (Mode m : kAllModes) (void)jamming_region(m, g);
        } else if (std::string(target) == "parts") {  // fuzz/fuzz_parts.cpp's calls
          const io::PartsFile p = io::parse_parts_toml(text, "regression");
          const double extent =
              p.row.holes.back().x + p.row.holes.back().R - (p.row.holes.front().x - p.row.holes.front().R);
          for (double depth : {1e-3 * extent, 0.1 * extent, extent}) (void)states_at_depth(p.row, p.friction, depth);
          for (double tilt : {-1e-2, 1e-4, 0.3}) (void)forming_state(p.row, p.friction, tilt);
        } else if (std::string(target) == "wrench_csv") {
          (void)io::parse_wrench_csv(text, "regression");
        } else {
          // The streamed path, through a pipe-like descriptor as classify reads it.
          std::FILE* f = std::fopen(entry.path().c_str(), "rb");
          REQUIRE(f != nullptr);
          io::WrenchCsvReader reader("regression");
          io::LineReader lines(::fileno(f), "regression", {}, 64);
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

TEST_CASE("echo: every control character a terminal acts on is shown escaped") {
  using dualpeg::echo;
  // Hand-written expectations: C0 and DEL as \xNN; the C1 controls (U+009B CSI is
  // 0xC2 0x9B in UTF-8) as \u009b; a lone 0x9B byte (CSI to an 8-bit terminal)
  // and other bytes that are not well-formed UTF-8 as \xNN; other UTF-8 kept.
  CHECK(echo("a\x1b[2Jb\x07") == "a\\x1b[2Jb\\x07");
  CHECK(echo("x\x7fy") == "x\\x7fy");
  CHECK(echo("\xc2\x9b" "31m") == "\\u009b31m");
  CHECK(echo("\xc2\x85") == "\\u0085");
  CHECK(echo("\x9b" "31m") == "\\x9b31m");
  CHECK(echo("\xc0\xaf") == "\\xc0\\xaf");  // an overlong '/' is not UTF-8
  CHECK(echo("\xe2\x82") == "\\xe2\\x82");  // a cut sequence
  CHECK(echo("μ = 0.2, ✓, \xc2\xa0") == "μ = 0.2, ✓, \xc2\xa0");  // U+00A0 is printable
  // Cut after max_chars characters, never inside one.
  CHECK(echo("μμμμ", 2) == "μμ…(8 bytes)");
}
