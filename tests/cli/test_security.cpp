// Issue 9, the hostile user: one regression test per item. The command is run
// with an argument vector (run_argv), so the hostile strings reach it as
// typed, without a shell of ours in between.
#include <catch2/catch.hpp>
#include <chrono>
#include <csignal>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sys/stat.h>
#include <thread>

#include "dualpeg/parse.hpp"
#include "run.hpp"

using cli_test::run_argv;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

// A fresh directory per test case (the scratch dir is shared).
fs::path fresh_dir(const std::string& name) {
  const fs::path d = cli_test::scratch_dir() / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Everything in a directory, dot files included.
std::vector<std::string> listing(const fs::path& d) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(d)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

void write_text(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

}  // namespace

TEST_CASE("item 1: no output path reaches a shell or the gnuplot script") {
  const fs::path d = fresh_dir("inject");
  const std::string shell = (d / "x$(touch PWNED).svg").string();
  auto r = run_argv({"diagram", "--mode", "one-point", "--svg", shell});
  REQUIRE(r.status == 0);
  REQUIRE(fs::exists(shell));
  REQUIRE_FALSE(fs::exists("PWNED"));
  REQUIRE_FALSE(fs::exists(d / "PWNED"));
  // A newline and a quote would start a new gnuplot command.
  const std::string script = (d / "a\"\n!touch PWNED2\n\".svg").string();
  r = run_argv({"diagram", "--mode", "one-point", "--svg", script});
  REQUIRE(r.status == 0);
  REQUIRE(fs::exists(script));
  REQUIRE_FALSE(fs::exists("PWNED2"));
  REQUIRE_THAT(cli_test::slurp(script), Contains("<svg"));
  // Nothing left behind: no temporary next to the file, none in TMPDIR's plot dirs.
  for (const auto& name : listing(d)) REQUIRE(name.find(".tmp") == std::string::npos);
}

TEST_CASE("item 2: special files are written, never replaced; a symlink's target is") {
  const fs::path d = fresh_dir("special");
  // A FIFO with a reader: written through, still a FIFO afterwards.
  const fs::path fifo = d / "fifo";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  std::string got;
  std::thread reader([&] { got = cli_test::slurp(fifo); });
  auto r = run_argv({"diagram", "--mode", "one-point", "--json", fifo.string()});
  reader.join();
  REQUIRE(r.status == 0);
  REQUIRE(fs::is_fifo(fifo));
  REQUIRE(nlohmann::json::parse(got)["mode"] == "one-point");
  // A character device: /dev/null stays a device.
  r = run_argv({"diagram", "--mode", "one-point", "--json", "/dev/null"});
  REQUIRE(r.status == 0);
  REQUIRE(fs::is_character_file("/dev/null"));
  // /dev/full: a direct write that fails is exit 2 with the reason, and the node stays.
  r = run_argv({"diagram", "--mode", "one-point", "--json", "/dev/full"});
  REQUIRE(r.status == 2);
  REQUIRE_THAT(r.err, Contains("cannot write /dev/full: No space left on device"));
  REQUIRE(fs::is_character_file("/dev/full"));
  // A symlink: the link stays, its target gets the new content atomically.
  write_text(d / "target.json", "old");
  fs::create_symlink("target.json", d / "link.json");
  r = run_argv({"diagram", "--mode", "one-point", "--json", (d / "link.json").string()});
  REQUIRE(r.status == 0);
  REQUIRE(fs::is_symlink(d / "link.json"));
  REQUIRE(nlohmann::json::parse(cli_test::slurp(d / "target.json"))["mode"] == "one-point");
  // A dangling symlink creates its target.
  fs::create_symlink("new.json", d / "dangling.json");
  r = run_argv({"diagram", "--mode", "one-point", "--json", (d / "dangling.json").string()});
  REQUIRE(r.status == 0);
  REQUIRE(fs::is_symlink(d / "dangling.json"));
  REQUIRE(fs::is_regular_file(d / "new.json"));
  // A replaced regular file keeps its permissions.
  write_text(d / "mode.json", "old");
  fs::permissions(d / "mode.json", fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  r = run_argv({"diagram", "--mode", "one-point", "--json", (d / "mode.json").string()});
  REQUIRE(r.status == 0);
  REQUIRE((fs::status(d / "mode.json").permissions() & fs::perms::all) ==
          (fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read));
  // A directory is refused.
  r = run_argv({"diagram", "--mode", "one-point", "--json", d.string()});
  REQUIRE(r.status == 2);
  REQUIRE_THAT(r.err, Contains("it is a directory"));
}

TEST_CASE("item 4: an unwritable plot is exit 2 with the reason, before any work") {
  const fs::path d = fresh_dir("unwritable");
  for (const char* opt : {"--svg", "--png", "--pdf"}) {
    const std::string ext = std::string(".") + (opt + 2);
    const auto r = run_argv({"diagram", "--mode", "one-point", opt, "nodir/x" + ext});
    INFO(opt);
    REQUIRE(r.status == 2);
    REQUIRE_THAT(r.err, Contains("cannot write nodir/x" + ext + ": No such file or directory"));
    REQUIRE(r.out.empty());  // no summary half-printed before the error
  }
  for (const char* opt : {"--svg", "--ratio-png"}) {
    const std::string ext = std::string(opt).find("svg") != std::string::npos ? ".svg" : ".png";
    const auto r = run_argv({"envelope", "--mode", "three-point-outer", "--k-range", "0:1", opt, "nodir/x" + ext});
    REQUIRE(r.status == 2);
    REQUIRE_THAT(r.err, Contains("No such file or directory"));
  }
  // A file where a directory is expected, for verify --report.
  write_text(d / "a.csv", "x");
  auto r = run_argv({"verify", "--samples", "10", "--report", (d / "a.csv").string()});
  REQUIRE(r.status == 2);
  REQUIRE_THAT(r.err, Contains("is not a directory"));
  r = run_argv({"verify", "--samples", "10", "--report", (d / "nodir" / "sub").string()});
  REQUIRE(r.status == 2);
  REQUIRE_THAT(r.err, Contains("--report: cannot create directory"));
  if (::geteuid() != 0) {  // root writes anywhere: the read-only case only means something for others
    fs::create_directories(d / "ro");
    fs::permissions(d / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    r = run_argv({"diagram", "--mode", "one-point", "--svg", (d / "ro" / "x.svg").string()});
    REQUIRE(r.status == 2);
    REQUIRE_THAT(r.err, Contains("Permission denied"));
    fs::permissions(d / "ro", fs::perms::owner_all);
  }
}

TEST_CASE("item 5: unbounded inputs stop with a message; the CSV is streamed from stdin") {
  auto r = run_argv({"diagram", "--mode", "one-point", "--geometry", "/dev/zero"});
  REQUIRE(r.status == 2);
  REQUIRE_THAT(r.err, Contains("cannot read /dev/zero: larger than"));
  r = run_argv({"classify", "--mode", "two-point-inner", "--csv", "/dev/zero"});
  REQUIRE(r.status == 2);
  REQUIRE_THAT(r.err, Contains("/dev/zero:1: line longer than 65536 bytes"));
  // "-" reads standard input.
  const fs::path d = fresh_dir("stdin");
  write_text(d / "w.csv", "fx,fz,m\n0,10,0\n1,10,300\n");
  r = run_argv({"classify", "--mode", "two-point-inner", "--csv", "-"}, "", (d / "w.csv").string());
  REQUIRE(r.status == 0);
  // Default two-point inner, eq. (7) by hand: edges Y = -0.1 X ± 2.5. The
  // origin is 2.5/sqrt(1.01) = 2.487592976 inside; (X, Y) = (0.1, 6) is
  // (0.01 + 6 - 2.5)/sqrt(1.01) = 3.492580538 beyond the upper edge.
  REQUIRE(r.out == "fx,fz,m,x,y,status,margin\n0,10,0,0,0,slide,2.487592976\n1,10,300,0.1,6,jam,-3.492580538\n");
}

TEST_CASE("item 5: classify --csv answers each row as it arrives on a pipe") {
  // Write one row into a pipe, and read its verdict back before closing the input.
  int in[2], out[2];
  REQUIRE(::pipe(in) == 0);
  REQUIRE(::pipe(out) == 0);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, in[0], 0);
  posix_spawn_file_actions_adddup2(&fa, out[1], 1);
  posix_spawn_file_actions_addclose(&fa, in[1]);
  posix_spawn_file_actions_addclose(&fa, out[0]);
  std::vector<std::string> args = {DUALPEG_CLI, "classify", "--mode", "two-point-inner", "--csv", "-"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  REQUIRE(posix_spawn(&pid, DUALPEG_CLI, &fa, nullptr, argv.data(), ::environ) == 0);
  posix_spawn_file_actions_destroy(&fa);
  ::close(in[0]);
  ::close(out[1]);
  const std::string row = "0,10,0\n";
  REQUIRE(::write(in[1], row.data(), row.size()) == static_cast<ssize_t>(row.size()));
  std::string got;
  char buf[256];
  while (got.find("slide") == std::string::npos) {  // blocks until the verdict is written
    const ssize_t n = ::read(out[0], buf, sizeof buf);
    REQUIRE(n > 0);
    got.append(buf, static_cast<std::size_t>(n));
  }
  ::close(in[1]);  // only now does the input end
  while (::read(out[0], buf, sizeof buf) > 0) {
  }
  ::close(out[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 0);
}

TEST_CASE("item 6: SIGTERM during a plot leaves no temporary and no gnuplot") {
  // A large envelope plot takes a while in gnuplot; stop it half-way.
  const fs::path d = fresh_dir("sigterm");
  const fs::path tmp = fresh_dir("sigterm-tmpdir");
  std::vector<std::string> args = {DUALPEG_CLI, "envelope", "--mode", "three-point-outer", "--k-range", "0:inf",
                                   "--samples", "200000", "--png", (d / "e.png").string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_strings = {"TMPDIR=" + tmp.string(), "PATH=" + std::string(std::getenv("PATH"))};
  std::vector<char*> envp;
  for (auto& e : env_strings) envp.push_back(e.data());
  envp.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  REQUIRE(posix_spawn(&pid, DUALPEG_CLI, &fa, nullptr, argv.data(), envp.data()) == 0);
  posix_spawn_file_actions_destroy(&fa);
  // Wait until gnuplot's private directory exists (the plot is being drawn).
  bool drawing = false;
  for (int i = 0; i < 600 && !drawing; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    drawing = !listing(tmp).empty();
  }
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  REQUIRE(WIFSIGNALED(status));
  REQUIRE(WTERMSIG(status) == SIGTERM);
  if (drawing) {
    REQUIRE(listing(tmp).empty());  // the private directory and its image are gone
  } else {
    WARN("the plot finished before it could be interrupted");
  }
  const auto left = listing(d);
  REQUIRE((left.empty() || left == std::vector<std::string>{"e.png"}));
  // No gnuplot is left: it ran in the private directory (its working
  // directory), and no process has its working directory there any more.
  for (const auto& proc : fs::directory_iterator("/proc")) {
    std::error_code ec;
    const auto cwd = fs::read_symlink(proc.path() / "cwd", ec).string();
    if (!ec) REQUIRE(cwd.rfind(tmp.string(), 0) != 0);
  }
}

TEST_CASE("item 8: a full or closed stdout is exit 2 with 'cannot write standard output'") {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"diagram", "--mode", "one-point"},
        std::vector<std::string>{"--help"},
        std::vector<std::string>{"classify", "--mode", "two-point-inner", "--wrench", "1,10,3"},
        std::vector<std::string>{"envelope", "--mode", "three-point-outer", "--k-range", "0:1"},
        std::vector<std::string>{"diagram", "--mode", "one-point", "--json", "-"}}) {
    INFO(args[0]);
    const auto r = run_argv(args, "/dev/full");
    REQUIRE(r.status == 2);
    REQUIRE_THAT(r.err, Contains("cannot write standard output: No space left on device"));
  }
  // Closed: what a shell's >&- does.
  const auto r = run_argv({"diagram", "--mode", "one-point"}, cli_test::kClosed);
  REQUIRE(r.status == 2);
  REQUIRE_THAT(r.err, Contains("cannot write standard output: it is closed"));
}

TEST_CASE("item 9: bad input is 2, and the valid tiny range is solved") {
  auto r = run_argv({"envelope", "--mode", "three-point-outer", "--k-range", "0:1", "--mu-range", "0.1:1e300"});
  REQUIRE(r.status == 2);
  REQUIRE_THAT(r.err, Contains("mu range end 1e+300") && Contains("mu = 1e+300"));
  r = run_argv({"envelope", "--mode", "three-point-outer", "--k-range", "1e-300:1e-299", "--json", "-"});
  REQUIRE(r.status == 0);
  // k ≈ 0: the line at k = 0 (three-point outer, eq. 15, apex at (-1/mu, alpha)).
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["samples"].size() == 201);
  // Ipopt does not converge here (issue 9); NLopt answers, with a note.
  r = run_argv({"envelope", "--mode", "four-point", "--k-range", "0:inf", "--q-range", "0:inf", "--mu-range",
                "0.01:10", "--solver", "ipopt", "--json", "-"});
  REQUIRE(r.status == 0);
  const auto jf = nlohmann::json::parse(r.out);
  if (!jf["notes"].empty()) {
    REQUIRE_THAT(r.err, Contains("note: Ipopt failed"));
    REQUIRE(jf["solvers"].contains("nlopt"));
  } else {
    REQUIRE(jf["solvers"].contains("ipopt"));
  }
  r = run_argv({"envelope", "--mode", "three-point-outer", "--k-range", "1e-320:1e-319"});
  REQUIRE(r.status == 2);
  REQUIRE_THAT(r.err, Contains("too small for a double"));
}

TEST_CASE("item 10: messages name the field; --version; unknown subcommand; long echoes cut") {
  auto r = run_argv({"--version"});
  REQUIRE(r.status == 0);
  REQUIRE_THAT(r.out, Contains("dualpeg 0."));
  r = run_argv({"bogus"});
  REQUIRE(r.status == 2);
  REQUIRE_THAT(r.err, Contains("unknown subcommand 'bogus'") && Contains("diagram"));
  const std::string g[] = {"--l", "5", "--d", "10", "--sp", "30", "--sh", "30.02"};
  for (const auto& [mu, field] : {std::pair{"1e-14", "mu = 1e-14"}, std::pair{"1e14", "mu = 1e+14"}}) {
    std::vector<std::string> args = {"diagram", "--mode", "two-point-inner", "--mu", mu};
    args.insert(args.end(), std::begin(g), std::end(g));
    r = run_argv(args);
    REQUIRE(r.status == 2);
    REQUIRE_THAT(r.err, Contains(field));
  }
  r = run_argv({"diagram", "--mode", "two-point-inner", "--mu", "0.2", "--l", "1e308", "--d", "10", "--sp", "30", "--sh", "30.02"});
  REQUIRE_THAT(r.err, Contains("l/r"));
  r = run_argv({"diagram", "--mode", "two-point-inner", "--mu", "0.2", "--l", "5", "--d", "10", "--sp", "1e20", "--sh", "1e21"});
  REQUIRE_THAT(r.err, Contains("sp/r"));
  r = run_argv({"diagram", "--mode", "two-point-inner", "--mu", "0.2", "--l", "5", "--d", "10", "--sp", "30", "--sh", "30.00000001"});
  REQUIRE(r.status == 2);
  REQUIRE_THAT(r.err, Contains("within a relative 1e-9 count as equal"));
  r = run_argv({"diagram", "--mode", "one-point", "--k", std::string(100000, '7')});
  REQUIRE(r.status == 2);
  REQUIRE(r.err.size() < 400);
  // Control characters in an echo are shown, not sent to the terminal.
  r = run_argv({"diagram", "--mode", "\x1b[31mred"});
  REQUIRE(r.status == 2);
  REQUIRE(r.err.find('\x1b') == std::string::npos);
}

TEST_CASE("item 11: options that would be ignored are refused") {
  const fs::path d = fresh_dir("ignored");
  write_text(d / "w.csv", "0,10,0\n");
  const std::string csv = (d / "w.csv").string();
  const std::pair<std::vector<std::string>, const char*> cases[] = {
      {{"diagram", "--mode", "one-point", "--json", ""}, "--json: the value is empty"},
      {{"diagram", "--mode", "one-point", "--svg", ""}, "--svg: the value is empty"},
      {{"diagram", "--mode", "one-point", "--geometry", ""}, "--geometry: the value is empty"},
      {{"verify", "--report", ""}, "--report: the value is empty"},
      {{"classify", "--mode", "two-point-inner", "--csv", csv, "--json", (d / "j.json").string()}, "--json is for --wrench"},
      {{"classify", "--mode", "two-point-inner", "--wrench", "0,10,0", "--out", (d / "o.csv").string()}, "--out is for --csv"},
      {{"diagram", "--mode", "two-point-inner", "--k", "2"}, "--k: two-point-inner contact has no force ratio k"},
      {{"diagram", "--mode", "three-point-outer", "--q", "2"}, "--q: three-point-outer contact has no force ratio q"},
      {{"envelope", "--mode", "three-point-outer", "--k-range", "0:1", "--solver", "ipopt", "--nlopt-global", "mlsl"},
       "--nlopt-global sets NLopt's global stage"},
      {{"diagram", "--mode", "one-point", "--json", "-", "--csv", "-"}, "--json and --csv write to the same destination"},
      {{"diagram", "--mode", "one-point", "--json", (d / "a").string(), "--csv", (d / "." / "a").string()},
       "write to the same destination"},
      {{"diagram", "--mode", "one-point", "--svg", (d / "x.png").string()}, "--svg writes svg images: the file name must end in .svg"},
      {{"diagram", "--mode", "three-point-outer", "--k", "1e999"}, "--k is too large for a double"},
      {{"diagram", "--mode", "three-point-outer", "--k", "infinity"}, "--k must be a number >= 0 or 'inf'"},
  };
  for (const auto& [args, says] : cases) {
    INFO(args[0] << " " << args[args.size() - 1]);
    const auto r = run_argv(args);
    REQUIRE(r.status == 2);
    REQUIRE_THAT(r.err, Contains(says));
  }
  REQUIRE(listing(d) == std::vector<std::string>{"w.csv"});  // nothing written by any of them
  // inf where spelled inf.
  const auto r = run_argv({"diagram", "--mode", "three-point-outer", "--k", "inf", "--json", "-"});
  REQUIRE(r.status == 0);
}

TEST_CASE("item 13: spreadsheet CSV: BOM, CRLF, quotes, short rows, duplicate columns, tiny Fz") {
  const fs::path d = fresh_dir("spreadsheet");
  write_text(d / "w.csv",
             "\xEF\xBB\xBF" "fx,fz,m\r\n\"0\",10,0\r\n1,2\r\n1,1e-305,0\r\n=cmd|' /c calc'!A0,10,0\r\n");
  auto r = run_argv({"classify", "--mode", "two-point-inner", "--csv", (d / "w.csv").string()});
  REQUIRE(r.status == 0);
  std::istringstream lines(r.out);
  std::string line;
  std::vector<std::string> rows;
  while (std::getline(lines, line)) rows.push_back(line);
  REQUIRE(rows.size() == 5);
  for (const auto& row : rows) REQUIRE(std::count(row.begin(), row.end(), ',') == 6);  // 7 columns each
  REQUIRE(rows[1] == "0,10,0,0,0,slide,2.487592976");  // 2.5/sqrt(1.01), as in item 5
  REQUIRE(rows[2] == "1,2,,,,invalid,");  // short row: the fields read, the columns kept
  REQUIRE(rows[3] == "1,1e-305,0,,,invalid,");
  REQUIRE(rows[4] == ",10,0,,,invalid,");  // no input text reaches a cell
  REQUIRE_THAT(r.err, Contains("w.csv:3: has 2 field(s), expected at least 3"));
  REQUIRE_THAT(r.err, Contains("w.csv:4: |fz| = 1e-305 is below the floor 1e-300"));
  write_text(d / "dup.csv", "fx,fz,FX,m\n1,2,3,4\n");
  r = run_argv({"classify", "--mode", "two-point-inner", "--csv", (d / "dup.csv").string(), "--out", (d / "o.csv").string()});
  REQUIRE(r.status == 2);
  REQUIRE_THAT(r.err, Contains("header names column 'fx' twice"));
  REQUIRE_FALSE(fs::exists(d / "o.csv"));
  r = run_argv({"classify", "--mode", "two-point-inner", "--wrench", "1e10,1e-300,0"});
  REQUIRE(r.status == 2);
  REQUIRE_THAT(r.err, Contains("--wrench: fz = 1e-300 is too small"));
}

TEST_CASE("item 15: one number grammar, checked against strtod") {
  using dualpeg::NumberStatus;
  using dualpeg::read_number;
  for (const char* ok : {"1", "-1", "+1", "1.", ".5", "1e3", "1E-3", "-0", "0.000", "2.5e+10"}) {
    INFO(ok);
    const auto n = read_number(ok);
    REQUIRE(n.status == NumberStatus::Ok);
    REQUIRE(n.value == std::strtod(ok, nullptr));
  }
  for (const char* bad : {"", " 1", "1 ", "0x10", "0x1p3", "nan", "NaN", "Inf", "infinity", "1e", "e3", ".", "-",
                          "1,5", "1e3.5", "++1", "1_000", "١"}) {
    INFO(bad);
    REQUIRE(read_number(bad).status == NumberStatus::Malformed);
  }
  REQUIRE(read_number("1e999").status == NumberStatus::Overflow);
  REQUIRE(read_number("-1e999").status == NumberStatus::Overflow);
  REQUIRE(read_number("1e-320").status == NumberStatus::Underflow);
  REQUIRE(read_number("1e-999").status == NumberStatus::Underflow);
  REQUIRE(read_number("0e-999").status == NumberStatus::Ok);
  REQUIRE(std::isinf(read_number("inf").value));
  REQUIRE_FALSE(dualpeg::parse_double("inf"));
  // The same grammar in flags, ranges and CSV fields.
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"diagram", "--mode", "two-point-inner", "--mu", " 0.2", "--l", "5", "--d", "10", "--sp", "30", "--sh", "30.02"},
        std::vector<std::string>{"diagram", "--mode", "two-point-inner", "--mu", "0x1p-3", "--l", "5", "--d", "10", "--sp", "30", "--sh", "30.02"},
        std::vector<std::string>{"envelope", "--mode", "three-point-outer", "--k-range", "0x0:1"},
        std::vector<std::string>{"envelope", "--mode", "three-point-outer", "--k-range", " 0:1"},
        std::vector<std::string>{"envelope", "--mode", "three-point-outer", "--k-range", "0:1", "--samples", "0x10"},
        std::vector<std::string>{"envelope", "--mode", "three-point-outer", "--k-range", "0:1", "--fan-k", "1,,2"},
        std::vector<std::string>{"classify", "--mode", "two-point-inner", "--wrench", "0x1,10,0"}}) {
    INFO(args[3] << " " << args[4]);
    REQUIRE(run_argv(args).status == 2);
  }
  REQUIRE(cli_test::run("classify --mode two-point-inner --wrench ' 0 , 10 , 0 '").status == 0);  // CSV-style blanks
}

TEST_CASE("items 5, 11, 15: the checker's readers are capped, its counts use the one grammar, derive checks --out first") {
  // A derivation folder with one step file over the 4 MiB cap.
  const fs::path d = fresh_dir("capped");
  fs::copy(fs::path(DUALPEG_SOURCE_DIR) / "derivations", d / "derivations", fs::copy_options::recursive);
  write_text(d / "derivations/2.1-one-point.toml", std::string(5u << 20, '#'));
  auto r = run_argv({"verify", "--derivations", (d / "derivations").string()});
  REQUIRE(r.status == 2);
  REQUIRE_THAT(r.err, Contains("larger than 4 MiB"));
  r = run_argv({"wedge", "--contacts", "/dev/zero"});
  REQUIRE(r.status == 2);
  REQUIRE_THAT(r.err, Contains("larger than 4 MiB"));
  // Counts: the number grammar (no hex, no blanks), a whole number in range.
  for (const char* bad : {"0x10", " 10", "2.5", "0"}) {
    r = run_argv({"verify", "--samples", bad});
    REQUIRE(r.status == 2);
    REQUIRE_THAT(r.err, Contains("--samples"));
  }
  r = run_argv({"states", "--D", "10.05", "--depth-range", "1:5", "--samples", "0x10"});
  REQUIRE(r.status == 2);
  REQUIRE_THAT(r.err, Contains("--samples must be a number"));
  // derive refuses an unwritable --out before reading the contacts (which here do not exist).
  r = run_argv({"derive", "--contacts", "no-such.toml", "--out", "nodir/x.txt"});
  REQUIRE(r.status == 2);
  REQUIRE_THAT(r.err, Contains("cannot write nodir/x.txt"));
}

TEST_CASE("item 4: insert, states and tolerance check every destination before the work: no partial output") {
  const fs::path d = fresh_dir("partial");
  const std::string svg = (d / "f.svg").string(), bad = (d / "nodir" / "x.json").string();
  const std::string study = std::string(DUALPEG_SOURCE_DIR) + "/examples/tolerance/dowel-pins-h7h6.toml";
  const std::vector<std::vector<std::string>> runs = {
      {"insert", "--D", "10.05", "--chamfer", "0.5", "--compliance", "10,1e4,50", "--error", "0.3,0.002",
       "--depth-max", "2", "--steps", "10", "--svg", svg, "--json", bad},
      {"states", "--D", "10.05", "--depth-range", "1:5", "--samples", "50", "--svg", svg, "--json", bad},
      {"tolerance", study, "--samples", "200", "--svg", svg, "--json", bad},
  };
  for (const auto& argv : runs) {
    INFO(argv[0]);
    const auto r = run_argv(argv);
    REQUIRE(r.status == 2);
    REQUIRE_THAT(r.err, Contains("No such file or directory"));
    REQUIRE(r.out.empty());
    REQUIRE(listing(d).empty());  // the figure was not drawn before the JSON failed
  }
  // Several figures from one flag need a file name: a device, a FIFO or stdout
  // cannot hold them (states draws one, so /dev/null is fine there).
  for (const auto& argv : std::vector<std::vector<std::string>>{
           {"insert", "--D", "10.05", "--chamfer", "0.5", "--compliance", "10,1e4,50", "--depth-max", "2",
            "--svg", "/dev/null"},
           {"tolerance", study, "--samples", "200", "--png", "-"}}) {
    INFO(argv[0]);
    const auto r = run_argv(argv);
    REQUIRE(r.status == 2);
    REQUIRE_THAT(r.err, Contains("figures (FILE, FILE-"));
  }
  REQUIRE(run_argv({"states", "--D", "10.05", "--depth-range", "1:5", "--samples", "50", "--svg", "/dev/null"}).status == 0);
  // The further figures go beside the first; a dot in a directory is not an extension.
  fs::create_directories(d / "run.v2");
  const auto r = run_argv({"insert", "--D", "10.05", "--chamfer", "0.5", "--compliance", "10,1e4,50",
                           "--depth-max", "2", "--steps", "10", "--svg", (d / "run.v2" / "f.svg").string()});
  REQUIRE(r.status == 0);
  REQUIRE(listing(d / "run.v2") == std::vector<std::string>{"f-diagram.svg", "f.svg"});
}
