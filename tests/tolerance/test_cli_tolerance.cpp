// `dualpeg tolerance`: study-file refusals (exit 2 naming FILE:LINE and the
// field, no output written), shards merged equal to one run byte for byte,
// thread count irrelevant.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../cli/run.hpp"

using cli_test::run;
using cli_test::slurp;

namespace {

const char* kStudy = R"(name = "shards"
samples = 6000
seed = 5
capture = 0.01
sp = { dist = "band", nominal = 30.0, tol = 0.01, read = "normal" }
sh = 29.99
d  = { dist = "band", nominal = 10.0, dev = [-0.009, 0.0], read = "uniform" }
D1 = { dist = "band", nominal = 10.0, dev = [0.0, 0.015], read = "normal", truncate = true }
R2 = { dist = "uniform", lo = 5.0, hi = 5.0075 }
mu = { dist = "normal", mean = 0.2, sd = 0.03, truncate = [0.05, 0.5] }
eps0 = { dist = "uniform", lo = -0.02, hi = 0.02 }
theta0 = { dist = "normal", mean = 0.0, sd = 0.002 }
depth = 12.0
[wrench]
X = 0.0
Y = { dist = "uniform", lo = -1.0, hi = 1.0 }
)";

std::filesystem::path write(const std::string& name, const std::string& text) {
  const auto p = cli_test::scratch_dir() / name;
  std::ofstream(p) << text;
  return p;
}

// A study file with one line replaced (the line must exist).
std::string with_line(const std::string& key, const std::string& line) {
  std::string s = kStudy;
  const auto at = s.find("\n" + key + " ");
  REQUIRE(at != std::string::npos);
  const auto end = s.find('\n', at + 1);
  return s.substr(0, at + 1) + line + s.substr(end);
}

void expect_refused(const std::string& text, const std::string& needle) {
  const auto p = write("bad.toml", text);
  const auto out = cli_test::scratch_dir() / "bad-out.json";
  std::filesystem::remove(out);
  const auto r = run("tolerance " + p.string() + " --samples 10 --json " + out.string());
  INFO(r.err);
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains(needle));
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK_FALSE(std::filesystem::exists(out));
}

std::string fmt_shard(const std::filesystem::path& study, int i, const std::filesystem::path& part) {
  return "tolerance " + study.string() + " --shard " + std::to_string(i) + "/4 --json " + part.string();
}

}  // namespace

TEST_CASE("tolerance: bad study files exit 2 naming the field and line") {
  expect_refused(with_line("mu", R"(mu = { dist = "gauss", mean = 0.2, sd = 0.03 })"),
                 "bad.toml:10: mu: unknown distribution 'gauss'");
  expect_refused(with_line("mu", R"(mu = { dist = "normal", mean = 0.2, sd = -0.03 })"),
                 "bad.toml:10: mu: negative spread");
  expect_refused(with_line("sp", R"(sp = { dist = "band", nominal = 30.0, tol = -0.01, read = "normal" })"),
                 "bad.toml:5: sp: negative spread");
  expect_refused(with_line("mu", R"(mu = { dist = "normal", mean = 0.2, sd = 0.01, truncate = [0.9, 1.0] })"),
                 "bad.toml:10: mu: the truncation [0.9, 1] leaves no mass");
  expect_refused(with_line("mu", R"(mu = { dist = "normal", mean = 0.2, sd = 0.1 })"),
                 "bad.toml:10: mu: friction must be > 0");
  expect_refused(with_line("sp", R"(sp = { dist = "band", nominal = 30.0, tol = 0.01 })"),
                 "bad.toml:5: sp: a band needs read");
  expect_refused(with_line("sp", R"(sp = { dist = "uniform", lo = 30.0, hi = 30.1, mean = 2 })"),
                 "bad.toml:5: sp: unknown field 'mean'");
  expect_refused(with_line("sh", "shh = 29.99"), "bad.toml:6: shh: unknown key");
  expect_refused(with_line("sh", "r1 = 5.0"), "bad.toml:6: r1: r1 is already given by 'd' (line 7)");
  expect_refused(std::string(kStudy) + "[compliance]\nk = 1.0\n", "needs the insertion model");
  // A fixed geometry that cannot be inserted at all (|Sh - Sp| = 0.1 > c1 + c2 = 0.004).
  expect_refused("sp = 30.0\nsh = 29.9\nd = 10.0\nD = 10.004\nmu = 0.2\ndepth = 5.0\n",
                 "cannot be inserted at all");
  expect_refused("sp = [", "bad.toml:1: malformed TOML");
  // Options.
  const auto ok = write("ok.toml", kStudy);
  CHECK(run("tolerance " + ok.string() + " --shard 3/3 --json x.json").status == 2);
  CHECK(run("tolerance " + ok.string() + " --shard 0/2").status == 2);  // no --json
  CHECK(run("tolerance merge").status == 2);
}

TEST_CASE("tolerance: merged shards give the report of one run byte for byte") {
  const auto dir = cli_test::scratch_dir();
  const auto study = write("study.toml", kStudy);
  const auto one = dir / "one.json";
  const auto r1 = run("tolerance " + study.string() + " --json " + one.string());
  INFO(r1.err);
  REQUIRE(r1.status == 0);
  const auto threads = dir / "threads.json";
  REQUIRE(run("tolerance " + study.string() + " --threads 2 --json " + threads.string()).status == 0);
  CHECK(slurp(threads) == slurp(one));
  std::string parts;
  for (int i = 0; i < 4; ++i) {
    const auto part = dir / ("part" + std::to_string(i) + ".json");
    const auto r = run(fmt_shard(study, i, part));
    REQUIRE(r.status == 0);
    parts += " " + part.string();
  }
  const auto merged = dir / "merged.json";
  const auto rm = run("tolerance merge" + parts + " --json " + merged.string());
  INFO(rm.err);
  REQUIRE(rm.status == 0);
  CHECK(slurp(merged) == slurp(one));
  const auto j = nlohmann::json::parse(slurp(one));
  CHECK(j.at("samples") == 6000);
  std::uint64_t total = 0;
  for (const auto& [name, o] : j.at("outcomes").items()) total += o.at("count").get<std::uint64_t>();
  CHECK(total == 6000);
  CHECK(j.at("outcomes").at("wedges").at("count").get<int>() > 0);
  CHECK(j.at("outcomes").at("does-not-enter").at("count").get<int>() > 0);
  // A missing or doubled shard is refused.
  CHECK(run("tolerance merge " + (dir / "part0.json").string() + " " + (dir / "part1.json").string())
            .status == 2);
  CHECK(run("tolerance merge" + parts + " " + (dir / "part2.json").string()).status == 2);
  // Files that are not partials.
  for (const char* text : {"{}", "{\"format\": 3}", "[1, 2]", "not json"}) {
    const auto bad = write("notpart.json", text);
    const auto r = run("tolerance merge " + bad.string());
    INFO(text << ": " << r.err);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains("notpart.json"));
  }
}
