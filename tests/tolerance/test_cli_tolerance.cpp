// `dualpeg tolerance`: study-file refusals (exit 2 naming FILE:LINE and the
// field, no output written), shards merged equal to one run byte for byte,
// thread count irrelevant (with a compliance too: the insertions run on every
// thread, their Ipopt solves taking turns).
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <functional>
#include <tuple>
#include <vector>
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

// Runs the 4 shards of a study into PREFIX0.json … PREFIX3.json; their paths,
// each after a blank.
std::string shard_parts(const std::filesystem::path& study, const std::string& prefix) {
  std::string parts;
  for (int i = 0; i < 4; ++i) {
    const auto part = cli_test::scratch_dir() / (prefix + std::to_string(i) + ".json");
    const auto r = run(fmt_shard(study, i, part));
    INFO(r.err);
    REQUIRE(r.status == 0);
    parts.append(" ").append(part.string());
  }
  return parts;
}

// `tolerance merge PARTS --json NAME`: the merged report's text.
std::string merge_of(const std::string& parts, const std::string& name) {
  const auto merged = cli_test::scratch_dir() / name;
  const auto rm = run("tolerance merge" + parts + " --json " + merged.string());
  INFO(rm.err);
  REQUIRE(rm.status == 0);
  return slurp(merged);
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
  expect_refused(std::string(kStudy) + "[compliance]\nk = 1.0\n", "bad.toml:18: compliance.k: unknown key");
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
  const std::string parts = shard_parts(study, "part");
  CHECK(merge_of(parts, "merged.json") == slurp(one));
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

namespace {

// kStudy with a [compliance] (few samples: each runs an insertion).
std::string compliance_study(const std::string& table) {
  std::string s = kStudy;
  s.replace(s.find("samples = 6000"), 14, "samples = 12");
  s.replace(s.find("capture = 0.01"), 14, "capture = 0.3");
  return s + "[compliance]\n" + table;
}
const char* kCompliance =
    "kx = 10.0\nktheta = 1e4\nlc = 50.0\nchamfer = 0.3\nsteps = 20\nforce_max = 0.05\nforce_bins = 10\n";

// A [compliance] with one line replaced or removed (the key must be there).
std::string compliance_with(const std::string& key, const std::string& line) {
  std::string t = kCompliance;
  const auto at = t.find(key + " = ");
  REQUIRE(at != std::string::npos);
  t.replace(at, t.find('\n', at) - at + 1, line.empty() ? "" : line + "\n");
  return compliance_study(t);
}

}  // namespace

TEST_CASE("tolerance: bad [compliance] fields exit 2 naming the field") {
  expect_refused(compliance_with("kx", "kx = -10.0"), "compliance.kx: must be a finite number > 0");
  expect_refused(compliance_with("ktheta", "ktheta = 0"), "compliance.ktheta: must be a finite number > 0");
  expect_refused(compliance_with("lc", "lc = -1"), "compliance.lc: must be a finite number >= 0");
  expect_refused(compliance_with("chamfer", "chamfer = 10.0"), "compliance.chamfer: width 10 leaves no wall");
  expect_refused(compliance_with("steps", "steps = 0"), "compliance.steps: must be a whole number");
  expect_refused(compliance_with("steps", "steps = 2.5"), "compliance.steps: must be a whole number");
  expect_refused(compliance_with("force_max", "force_max = -1"), "compliance.force_max: must be a finite number > 0");
  expect_refused(compliance_with("force_max", ""), "compliance: missing key 'force_max'");
  expect_refused(compliance_with("kx", ""), "compliance: missing key 'kx'");
  expect_refused(compliance_with("kx", "kx = \"stiff\""), "compliance.kx: kx must be a number");
  expect_refused(compliance_with("kx", "kx = 10.0\nkz = 3"), "compliance.kz: unknown key");
  std::string scalar = kStudy;
  scalar.insert(0, "compliance = 3\n");
  expect_refused(scalar, "bad.toml:1: compliance: must be a table");
  // The tilt law must stay inside the insertion model's |theta0| < 0.2.
  std::string wide = compliance_study(kCompliance);
  wide.replace(wide.find("sd = 0.002 }"), 12, "sd = 0.05 }");
  expect_refused(wide, "theta0: the tilt can reach");
}

TEST_CASE("tolerance: with a compliance, merged shards give the report of one run byte for byte") {
  const auto dir = cli_test::scratch_dir();
  const auto study = write("compliance.toml", compliance_study(kCompliance));
  const auto one = dir / "c-one.json";
  const auto csv = dir / "c-one.csv";
  const auto r1 = run("tolerance " + study.string() + " --threads 2 --json " + one.string() + " --csv " + csv.string());
  INFO(r1.err);
  REQUIRE(r1.status == 0);
  CHECK(merge_of(shard_parts(study, "c-part"), "c-merged.json") == slurp(one));
  // Every sample has a verdict, the histogram and its overflow hold every peak.
  const auto j = nlohmann::json::parse(slurp(one));
  const auto& ins = j.at("insertion");
  std::uint64_t total = 0, kinds = 0;
  for (const auto& [name, o] : ins.at("outcomes").items()) {
    total += o.at("count").get<std::uint64_t>();
    kinds += o.at("count").get<std::uint64_t>() > 0;
  }
  CHECK(total == 12);
  CHECK(kinds >= 2);
  CHECK(ins.at("outcomes").contains("solver-failed"));
  const auto& pf = ins.at("peak_force");
  std::uint64_t binned = pf.at("above_range").get<std::uint64_t>();
  for (const auto& c : pf.at("bins")) binned += c.get<std::uint64_t>();
  CHECK(binned == pf.at("samples").get<std::uint64_t>());
  CHECK(pf.at("bins").size() == 10);
  CHECK(j.at("sensitivity").at("ranked_by") == "insertion_failure_index");
  // The CSV's insertion column holds one verdict a sample.
  const std::string rows = slurp(csv);
  CHECK(std::count(rows.begin(), rows.end(), '\n') == 13);
  CHECK_THAT(rows, Catch::Contains(",insertion,peak_force,insertion_depth"));
}

TEST_CASE("tolerance: with a compliance the insertions run on every thread and the report is the same for any count") {
  // The bundled wrist study (100 steps a sample): its insertions reach Ipopt
  // often enough that 4 threads without the Ipopt lock crash in MUMPS
  // (SIGSEGV, or "DEALLOCATE unallocated 'load_flops'"); with it each
  // thread count gives the report of one thread byte for byte.
  const auto dir = cli_test::scratch_dir();
  const std::string study = std::string(DUALPEG_SOURCE_DIR) + "/examples/tolerance/dowel-pins-h7h6-wrist.toml";
  std::string first;
  for (int threads : {1, 4}) {
    const auto out = dir / ("wrist-" + std::to_string(threads) + ".json");
    const auto r = run("tolerance " + study + " --samples 200 --threads " + std::to_string(threads) +
                       " --json " + out.string());
    INFO(threads << " threads: " << r.err);
    REQUIRE(r.status == 0);
    if (threads == 1) first = slurp(out);
    else CHECK(slurp(out) == first);
  }
  CHECK(nlohmann::json::parse(first).at("insertion").at("outcomes").at("inserted").at("count").get<int>() > 0);
}

TEST_CASE("tolerance: one range for every sample count, one grammar for counts and seeds, naming where they came from") {
  const auto study = write("counts.toml", kStudy);
  const auto refused = [&](const std::string& args, const std::string& needle) {
    const auto r = run("tolerance " + args + " --json -");
    INFO(args << ": " << r.err);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains(needle));
    CHECK(r.out.empty());
  };
  // 2^64 - 1000 samples ran none (an empty report, exit 0); the one range is [1, 2^53].
  refused(study.string() + " --samples 18446744073709550616",
          "--samples must be a whole number from 1 to 9007199254740992 (2^53) (got '18446744073709550616')");
  // 2^53 + 1 (a shard of it, so that a build without the range ends: 2^21 samples).
  refused(study.string() + " --samples 9007199254740993 --shard 0/4294967296",
          "--samples must be a whole number from 1 to 9007199254740992");
  // --seed -1 and --seed 2^64 name the same maximum, 2^64 - 1.
  for (const char* seed : {"-1", "18446744073709551616", "1.5", "1e20"})
    refused(study.string() + " --seed " + seed, "--seed must be a whole number from 0 to 18446744073709551615");
  // The grammar is read exactly: 1e19 is 10^19 (above 2^53, where a double is no longer exact).
  auto r = run("tolerance " + study.string() + " --samples 1e1 --seed 1e19 --json -");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(nlohmann::json::parse(r.out).at("seed").get<std::uint64_t>() == 10000000000000000000ull);
  // --shard by the same grammar: 0/1e9 is shard 0 of a billion.
  const auto part = cli_test::scratch_dir() / "billion.json";
  r = run("tolerance " + study.string() + " --samples 10 --shard 0/1e9 --json " + part.string());
  INFO(r.err);
  CHECK(r.status == 0);
  CHECK(nlohmann::json::parse(slurp(part)).at("shard_count") == 1000000000);
  refused(study.string() + " --shard 1e9/1e9", "--shard I must be a whole number from 0 to 999999999");
  refused(study.string() + " --shard 0/0", "--shard N must be a whole number from 1 to 4294967296");

  // The study file: a seed up to 2^64 - 1 as TOML writes it (TOML's integers stop at 2^63 - 1)
  // or as a string of the grammar; samples as an integer, a whole float or a string.
  for (const auto& [lines, samples, seed] :
       {std::tuple{"seed = 18446744073709551615  # 2^64 - 1\nsamples = 30", 30ull, 18446744073709551615ull},
        std::tuple{"seed = \"1e19\"\nsamples = 30", 30ull, 10000000000000000000ull},
        std::tuple{"seed = 9223372036854775807\nsamples = 1e1", 10ull, 9223372036854775807ull},
        std::tuple{"seed = 5\nsamples = \"2e1\"", 20ull, 5ull}}) {
    std::string text = kStudy;
    const std::string counts = "samples = 6000\nseed = 5\n";
    text.replace(text.find(counts), counts.size(), std::string(lines) + "\n");
    const auto file = write("counts-file.toml", text);
    r = run("tolerance " + file.string() + " --threads 2 --json -");
    INFO(lines << ": " << r.err);
    REQUIRE(r.status == 0);
    const auto j = nlohmann::json::parse(r.out);
    CHECK(j.at("samples").get<std::uint64_t>() == samples);
    CHECK(j.at("seed").get<std::uint64_t>() == seed);
  }
  // A bad count in the file is blamed on the file's key and line, not on --samples.
  expect_refused(with_line("samples", "samples = 0"),
                 "bad.toml:2: samples: must be a whole number from 1 to 9007199254740992 (2^53) (got 0)");
  expect_refused(with_line("samples", "samples = 18446744073709551616"),
                 "bad.toml:2: samples: must be a whole number from 1 to 9007199254740992 (2^53) (got '18446744073709551616')");
  expect_refused(with_line("samples", "samples = 2.5"), "bad.toml:2: samples: must be a whole number from 1 to");
  expect_refused(with_line("seed", "seed = -1"), "bad.toml:3: seed: must be a whole number from 0 to 18446744073709551615 (got -1)");
  expect_refused(with_line("seed", "seed = \"0x10\""), "bad.toml:3: seed: must be a number (got '0x10')");
  expect_refused(with_line("seed", "seed = 1e19"), "bad.toml:3: seed: the float 1e+19 is above 2^53");
  expect_refused(with_line("seed", "seed = true"), "bad.toml:3: seed: must be a whole number");
}

TEST_CASE("tolerance: a study with every input fixed: exact Wilson ends, and --svg/--png refused before the work") {
  const auto study = write("fixed.toml", "sp = 30.0\nsh = 30.0\nd = 10.0\nD = 10.01\nmu = 0.2\ndepth = 5.0\n");
  // Every sample is inserted (untilted, inside the fit): 0 of 100 has the Wilson
  // interval [0, z²/(100 + z²)] = [0, 3.841459/103.841459] = [0, 0.0369935]; 100 of 100
  // [100/103.841459, 1] = [0.963007, 1]. The lower end printed as 3.46945e-18.
  const auto r = run("tolerance " + study.string() + " --samples 100");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("does-not-enter                   0             0   [0, 0.0369935]\n"));
  CHECK_THAT(r.out, Catch::Contains("inserted                       100             1   [0.963007, 1]\n"));
  CHECK_THAT(r.out, !Catch::Contains("e-1"));
  // No figure can show a failure rate by input decile: said before the work, exit 2, no file.
  const auto dir = cli_test::scratch_dir();
  for (const char* ext : {"svg", "png"}) {
    const auto fig = dir / (std::string("fixed.") + ext);
    const auto depth = dir / (std::string("fixed-depth.") + ext);
    const auto b = run("tolerance " + study.string() + " --samples 10 --" + ext + " " + fig.string());
    INFO(b.err);
    CHECK(b.status == 2);
    CHECK_THAT(b.err, Catch::Contains(std::string("--") + ext + ": every input of the study is fixed"));
    CHECK(std::count(b.err.begin(), b.err.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(fig));
    CHECK_FALSE(std::filesystem::exists(depth));
  }
  // The same after merging its shards.
  const auto p0 = dir / "fixed-p0.json", p1 = dir / "fixed-p1.json";
  REQUIRE(run("tolerance " + study.string() + " --samples 10 --shard 0/2 --json " + p0.string()).status == 0);
  REQUIRE(run("tolerance " + study.string() + " --samples 10 --shard 1/2 --json " + p1.string()).status == 0);
  const auto m = run("tolerance merge " + p0.string() + " " + p1.string() + " --svg " + (dir / "fm.svg").string());
  CHECK(m.status == 2);
  CHECK_THAT(m.err, Catch::Contains("--svg: every input of the study is fixed"));
  CHECK_FALSE(std::filesystem::exists(dir / "fm.svg"));
}

TEST_CASE("tolerance merge: every part is checked against the schema and its own counts before adding") {
  const auto dir = cli_test::scratch_dir();
  const auto study = write("merge-check.toml", kStudy);
  std::vector<std::filesystem::path> parts;
  for (int i = 0; i < 2; ++i) {
    parts.push_back(dir / ("mc" + std::to_string(i) + ".json"));
    const auto r = run("tolerance " + study.string() + " --samples 600 --shard " + std::to_string(i) +
                       "/2 --json " + parts.back().string());
    INFO(r.err);
    REQUIRE(r.status == 0);
  }
  const auto good = nlohmann::json::parse(slurp(parts[1]));
  REQUIRE(good.at("tally").at("samples") == 300);
  REQUIRE(good.at("tally").at("two_points") > 0);
  const auto out = dir / "mc-merged.json";
  REQUIRE(run("tolerance merge " + parts[0].string() + " " + parts[1].string() + " --json " + out.string()).status == 0);
  std::filesystem::remove(out);
  // Each broken part: exit 2, one line naming the part file and the key, no report.
  using J = nlohmann::json;
  const std::vector<std::pair<std::string, std::function<void(J&)>>> broken = {
      {"tally.outcomes[1] must be a whole number from 0 to 300 (got -1)", [](J& j) { j["tally"]["outcomes"][1] = -1; }},
      {"tally.outcomes[1] must be a whole number from 0 to 300 (got 1e+300)", [](J& j) { j["tally"]["outcomes"][1] = 1e300; }},
      {"tally.outcomes[1] must be a whole number from 0 to 300 (got \"7\")", [](J& j) { j["tally"]["outcomes"][1] = "7"; }},
      {"tally.outcomes: the counts add up to 301", [](J& j) { j["tally"]["outcomes"][1] = j["tally"]["outcomes"][1].get<int>() + 1; }},
      {"tally.two_point_min/max: min -1", [](J& j) { j["tally"]["two_point_min"] = -1.0; }},
      {"tally.by_bin[0][3][1] must be a whole number from 0 to 300 (got 301)", [](J& j) { j["tally"]["by_bin"][0][3][1] = 301; }},
      {"partial: unknown key 'comment'", [](J& j) { j["comment"] = "hi"; }},
      {"tally: unknown key 'extra'", [](J& j) { j["tally"]["extra"] = 0; }},
      {"tally: missing key 'no_entry'", [](J& j) { j["tally"].erase("no_entry"); }},
      {"partial: missing key 'seed'", [](J& j) { j.erase("seed"); }},
      {"study_toml:1: malformed TOML", [](J& j) { j["study_toml"] = "sp = ["; }},
      {"study_toml:10: mu: friction must be > 0", [](J& j) {
         std::string t = j["study_toml"];
         const std::string law = "mean = 0.2, sd = 0.03, truncate = [0.05, 0.5]";
         t.replace(t.find(law), law.size(), "mean = 0.2, sd = 0.1");
         j["study_toml"] = t;
       }},
      {"version: must be 1 (got 2)", [](J& j) { j["version"] = 2; }},
      {"shards: shard 1 is listed twice", [](J& j) { j["shards"] = {1, 1}; }},
      {"shards[0] must be a whole number from 0 to 1 (got 2)", [](J& j) { j["shards"] = {2}; }},
  };
  for (const auto& [needle, breaks] : broken) {
    J j = good;
    breaks(j);
    const auto bad = write("mc-bad.json", j.dump());
    const auto r = run("tolerance merge " + parts[0].string() + " " + bad.string() + " --json " + out.string());
    INFO(needle << ": " << r.err);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains(bad.string() + ": " + needle));
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(out));
  }
  // Consistent counts, but not those of its shard: shard 1 of 3 (200 samples)
  // relabelled shard 1 of 2 (300 samples).
  const auto third = dir / "mc-third.json";
  REQUIRE(run("tolerance " + study.string() + " --samples 600 --shard 1/3 --json " + third.string()).status == 0);
  J j = J::parse(slurp(third));
  j["shard_count"] = 2;
  const auto bad = write("mc-bad.json", j.dump());
  const auto r = run("tolerance merge " + parts[0].string() + " " + bad.string() + " --json " + out.string());
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains(bad.string() + ": tally.samples: 200, but its shards of 600 samples in 2 hold 300"));
  CHECK_FALSE(std::filesystem::exists(out));
}

TEST_CASE("tolerance: --samples, --seed and --threads use the number grammar; the seed spans uint64") {
  const auto study = write("seed.toml", kStudy);
  const auto r = run("tolerance " + study.string() + " --samples 1e2 --seed 18446744073709551615 --json -");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j.at("seed").get<std::uint64_t>() == 18446744073709551615ull);
  CHECK(j.at("samples") == 100);
  for (const char* bad : {"--seed 0x10", "--seed 18446744073709551616", "--seed -1", "--seed 1.5",
                          "--samples 12abc", "--threads 0", "--threads 2.5", "--threads 1e9"}) {
    const auto b = run("tolerance " + study.string() + " " + bad + " --json -");
    INFO(bad << ": " << b.err);
    CHECK(b.status == 2);
    CHECK_THAT(b.err, Catch::Contains(std::string(bad).substr(0, std::string(bad).find(' '))));
    CHECK(b.out.empty());
  }
}
