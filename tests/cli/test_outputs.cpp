// Issue 20, items 1-4: where the command's outputs go. A name the command
// derives is never followed through a link; no output may be one of the run's
// inputs; /dev/stdout and /dev/fd/N are the streams they name; a user's text
// reaches the terminal with its control characters escaped. The command is
// run with an argument vector (no shell), its standard output on a file
// opened for appending or on a pipe where the item needs one.
#include <catch2/catch.hpp>
#include <fcntl.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <sys/stat.h>
#include <thread>

#include "run.hpp"

using cli_test::run_argv;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d = cli_test::scratch_dir() / ("outputs-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write_text(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

std::string example(const std::string& path) { return std::string(DUALPEG_SOURCE_DIR) + "/" + path; }

// Runs the command with `out_fd` as its standard output (stdin /dev/null,
// stderr captured); returns the status and stderr.
cli_test::Result run_on_fd(const std::vector<std::string>& args, int out_fd) {
  const auto err_file = cli_test::scratch_dir() / "outputs-stderr.txt";
  std::vector<std::string> all = {DUALPEG_CLI};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, out_fd, 1);
  posix_spawn_file_actions_addopen(&fa, 2, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, DUALPEG_CLI, &fa, nullptr, argv.data(), ::environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return {-2, "", "spawn failed"};
  int raw = 0;
  while (waitpid(pid, &raw, 0) < 0 && errno == EINTR) {
  }
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw), "", cli_test::slurp(err_file)};
}

// Standard output appended to `log` (a shell's >> log).
cli_test::Result run_appending(const std::vector<std::string>& args, const fs::path& log) {
  const int fd = ::open(log.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  REQUIRE(fd >= 0);
  auto r = run_on_fd(args, fd);
  ::close(fd);
  return r;
}

// Standard output on a pipe (a shell's | cat); out holds what came through.
cli_test::Result run_piped(const std::vector<std::string>& args) {
  int p[2];
  REQUIRE(::pipe2(p, O_CLOEXEC) == 0);
  std::string got;
  std::thread reader([&] {
    char buf[4096];
    ssize_t n;
    while ((n = ::read(p[0], buf, sizeof buf)) > 0) got.append(buf, static_cast<std::size_t>(n));
  });
  auto r = run_on_fd(args, p[1]);
  ::close(p[1]);
  reader.join();
  ::close(p[0]);
  r.out = got;
  return r;
}

ino_t inode(const fs::path& p) {
  struct stat st {};
  REQUIRE(::stat(p.c_str(), &st) == 0);
  return st.st_ino;
}

const std::vector<std::string> kInsert = {"insert", "--D", "10.05", "--chamfer", "0.5", "--compliance",
                                          "10,1e4,50", "--error", "0.3,0.002", "--depth-max", "4",
                                          "--steps", "20"};

std::vector<std::string> with(std::vector<std::string> argv, const std::vector<std::string>& more) {
  argv.insert(argv.end(), more.begin(), more.end());
  return argv;
}

}  // namespace

TEST_CASE("issue 20 item 1: a figure name the command derives never follows a planted link") {
  const fs::path d = fresh_dir("derived");
  const fs::path victim = d / "victim", study = d / "study.toml";
  write_text(victim, "precious\n");
  fs::copy_file(example("examples/tolerance/dowel-pins-h7h6.toml"), study);
  struct Case {
    std::vector<std::string> argv;
    std::string sibling;
  };
  const std::vector<Case> cases = {
      {with(kInsert, {"--svg", (d / "l.svg").string()}), "l-diagram.svg"},
      {{"tolerance", study.string(), "--samples", "40", "--svg", (d / "t.svg").string()}, "t-depth.svg"},
      {{"verify", "--samples", "10", "--report", (d / "rep").string()}, "rep/REPORT.md"},
  };
  fs::create_directories(d / "rep");
  for (const auto& c : cases) {
    INFO(c.sibling);
    fs::create_symlink(victim, d / c.sibling);
    auto r = run_argv(c.argv);
    REQUIRE(r.status == 2);
    REQUIRE_THAT(r.err, Contains(c.sibling) && Contains("symbolic link"));
    REQUIRE(cli_test::slurp(victim) == "precious\n");
    REQUIRE(fs::is_symlink(d / c.sibling));
    // Refused before the work: the figure the user named is not written either.
    REQUIRE_FALSE(fs::exists(d / (c.argv[1] == "--D" ? "l.svg" : "t.svg")));
    fs::remove(d / c.sibling);
  }
  // A FIFO planted there is refused too (writing it would block or feed a stranger).
  REQUIRE(::mkfifo((d / "l-diagram.svg").c_str(), 0600) == 0);
  auto r = run_argv(with(kInsert, {"--svg", (d / "l.svg").string()}));
  REQUIRE(r.status == 2);
  REQUIRE_THAT(r.err, Contains("l-diagram.svg") && Contains("not a regular file"));
  fs::remove(d / "l-diagram.svg");
  // A regular file there is an earlier run's figure: replaced, as before.
  write_text(d / "l-diagram.svg", "old");
  r = run_argv(with(kInsert, {"--svg", (d / "l.svg").string()}));
  REQUIRE(r.status == 0);
  REQUIRE_THAT(cli_test::slurp(d / "l-diagram.svg"), Contains("<svg"));
  // The name the user gave may still be a link: its target is written.
  fs::create_symlink("real.svg", d / "u.svg");
  r = run_argv(with(kInsert, {"--svg", (d / "u.svg").string()}));
  REQUIRE(r.status == 0);
  REQUIRE_THAT(cli_test::slurp(d / "real.svg"), Contains("<svg"));
  REQUIRE(fs::is_regular_file(d / "u-diagram.svg"));
}

TEST_CASE("issue 20 item 2: control characters from a user's file reach the terminal escaped") {
  const fs::path d = fresh_dir("escapes");
  // The study's name: ESC [31m (red) and BEL, written as TOML escapes.
  std::string study = cli_test::slurp(example("examples/tolerance/dowel-pins-h7h6.toml"));
  const auto at = study.find("\nname = ");
  REQUIRE(at != std::string::npos);
  study.replace(at + 1, study.find('\n', at + 1) - at - 1, "name = \"evil\\u001b[31mRED\\u0007\"");
  write_text(d / "s.toml", study);
  auto r = run_argv({"tolerance", (d / "s.toml").string(), "--samples", "20"});
  REQUIRE(r.status == 0);
  REQUIRE(r.out.find('\x1b') == std::string::npos);
  REQUIRE(r.out.find('\x07') == std::string::npos);
  REQUIRE_THAT(r.out, Contains("tolerance study 'evil\\x1b[31mRED\\x07'"));

  // A contact set's name and a contact's name (wedge and derive print them).
  std::string contacts = cli_test::slurp(example("examples/contacts/two-point-outer.toml"));
  const auto name = contacts.find("name = \"");
  REQUIRE(name != std::string::npos);
  contacts.insert(name + 8, "\\u001b[2J");
  const auto contact = contacts.find("name = \"", contacts.find("[[contact]]"));
  contacts.insert(contact + 8, "\\u001b]0;x\\u0007");
  write_text(d / "c.toml", contacts);
  for (const std::string cmd : {"wedge", "derive"}) {
    INFO(cmd);
    r = run_argv({cmd, "--contacts", (d / "c.toml").string()});
    REQUIRE(r.status == 0);
    REQUIRE(r.out.find('\x1b') == std::string::npos);
    REQUIRE_THAT(r.out, Contains("\\x1b[2J"));
  }
  r = run_argv({"wedge", "--contacts", (d / "c.toml").string()});
  REQUIRE_THAT(r.out, Contains("\\x1b]0;x\\x07"));

  // A path in an error message: escaped, on one line.
  r = run_argv({"diagram", "--mode", "one-point", "--geometry", (d / "no\x1b[2Jfile.toml").string()});
  REQUIRE(r.status == 2);
  REQUIRE(r.err.find('\x1b') == std::string::npos);
  REQUIRE_THAT(r.err, Contains("no\\x1b[2Jfile.toml"));

  // verify's text report (REPORT.md) from a derivation folder with hostile titles.
  fs::copy(example("derivations"), d / "dv", fs::copy_options::recursive);
  fs::remove_all(d / "dv" / "states");
  std::string one = cli_test::slurp(d / "dv" / "2.1-one-point.toml");
  const auto title = one.find("title = \"one-point contact\"");
  REQUIRE(title != std::string::npos);
  one.replace(title, 27, "title = \"one\\u001b]0;pwn\\u0007point\"");
  write_text(d / "dv" / "2.1-one-point.toml", one);
  r = run_argv({"verify", "--samples", "10", "--derivations", (d / "dv").string(), "--report",
                (d / "rep").string()});
  REQUIRE(r.status == 0);
  const std::string report = cli_test::slurp(d / "rep" / "REPORT.md");
  REQUIRE(report.find('\x1b') == std::string::npos);
  REQUIRE_THAT(report, Contains("one\\x1b]0;pwn\\x07point"));
}

TEST_CASE("issue 20 item 3: an output that is one of the run's inputs is refused, the input kept") {
  const fs::path d = fresh_dir("same");
  const auto p = [&](const char* name) { return (d / name).string(); };
  write_text(d / "w.csv", "fx,fz,m\n0,10,0\n1,10,300\n");
  fs::copy_file(example("examples/sensor/insertion.csv"), d / "x.csv");
  write_text(d / "g.toml", "mu = 0.2\nl = 5\nd = 10\nsp = 30\nsh = 30.02\n");
  fs::copy_file(example("examples/tolerance/dowel-pins-h7h6.toml"), d / "s.toml");
  fs::copy_file(example("examples/contacts/two-point-outer.toml"), d / "c.toml");
  fs::create_symlink("g.toml", d / "g-link.toml");
  fs::create_hard_link(d / "g.toml", d / "g-hard.toml");
  for (int i = 0; i < 3; ++i)
    REQUIRE(run_argv({"tolerance", p("s.toml"), "--samples", "30", "--shard", fmt::format("{}/3", i), "--json",
                      p(fmt::format("part{}.json", i).c_str())})
                .status == 0);
  struct Case {
    std::vector<std::string> argv;
    std::string input, says;
  };
  const std::vector<Case> cases = {
      {{"tolerance", p("s.toml"), "--samples", "30", "--json", p("s.toml")}, "s.toml", "the study"},
      {{"tolerance", p("s.toml"), "--samples", "30", "--csv", p("s.toml")}, "s.toml", "the study"},
      {{"tolerance", "merge", p("part0.json"), p("part1.json"), p("part2.json"), "--json", p("part0.json")},
       "part0.json", "the part"},
      {{"classify", "--mode", "two-point-inner", "--csv", p("w.csv"), "--out", p("w.csv")}, "w.csv", "--csv"},
      {{"classify", "--mode", "two-point-inner", "--sensor", p("x.csv"), "--sensor-offset", "120", "--out",
        p("x.csv")},
       "x.csv", "--sensor"},
      {{"diagram", "--mode", "two-point-inner", "--geometry", p("g.toml"), "--json", p("g.toml")}, "g.toml",
       "--geometry"},
      // After links: a symbolic and a hard link to the input are the input.
      {{"diagram", "--mode", "two-point-inner", "--geometry", p("g.toml"), "--csv", p("g-link.toml")}, "g.toml",
       "--geometry"},
      {{"states", "--geometry", p("g-hard.toml"), "--D", "10.05", "--depth", "5", "--json", p("g.toml")},
       "g.toml", "--geometry"},
      {{"wedge", "--contacts", p("c.toml"), "--json", p("c.toml")}, "c.toml", "--contacts"},
      {{"derive", "--contacts", p("c.toml"), "--out", p("c.toml")}, "c.toml", "--contacts"},
      {{"verify", "--samples", "10", "--paper", p("c.toml"), "--json", p("c.toml")}, "c.toml", "--paper"},
  };
  for (const auto& c : cases) {
    INFO(c.argv[0] << " " << c.says);
    const std::string before = cli_test::slurp(d / c.input);
    const ino_t ino = inode(d / c.input);
    const auto r = run_argv(c.argv);
    REQUIRE(r.status == 2);
    REQUIRE_THAT(r.err, Contains("is the same file as " + c.says));
    REQUIRE(cli_test::slurp(d / c.input) == before);
    REQUIRE(inode(d / c.input) == ino);
  }
  // Standard input is an input too: --csv - read from w.csv, --out w.csv.
  const std::string csv = cli_test::slurp(d / "w.csv");
  auto r = run_argv({"classify", "--mode", "two-point-inner", "--csv", "-", "--out", p("w.csv")}, "", p("w.csv"));
  REQUIRE(r.status == 2);
  REQUIRE_THAT(r.err, Contains("--out") && Contains("(standard input)"));
  REQUIRE(cli_test::slurp(d / "w.csv") == csv);
  // And standard output appended to the input (>> w.csv) would read its own rows for ever.
  r = run_appending({"classify", "--mode", "two-point-inner", "--csv", p("w.csv")}, d / "w.csv");
  REQUIRE(r.status == 2);
  REQUIRE_THAT(r.err, Contains("--out (standard output) is the same file as --csv"));
  REQUIRE(cli_test::slurp(d / "w.csv") == csv);
  // Reading and writing a terminal or /dev/null at once is no loss: allowed.
  r = run_argv({"classify", "--mode", "two-point-inner", "--csv", "/dev/null", "--out", "/dev/null"});
  REQUIRE(r.status == 0);
}

TEST_CASE("issue 20 item 4: /dev/stdout, /dev/stderr and /dev/fd/N are the streams they name") {
  const fs::path d = fresh_dir("streams");
  const std::vector<std::string> diagram = {"diagram", "--mode", "one-point"};
  // The reference: the same JSON through "-".
  const auto reference = run_argv(with(diagram, {"--json", "-"}));
  REQUIRE(reference.status == 0);
  REQUIRE(nlohmann::json::parse(reference.out)["mode"] == "one-point");
  // Appended to a log: the log keeps its lines and its inode, the JSON follows.
  for (const std::string name : {"/dev/stdout", "/proc/self/fd/1", "/dev/fd/1"}) {
    INFO(name);
    const fs::path log = d / "log.txt";
    write_text(log, "earlier line\n");
    const ino_t ino = inode(log);
    const auto r = run_appending(with(diagram, {"--json", name}), log);
    REQUIRE(r.status == 0);
    REQUIRE(cli_test::slurp(log) == "earlier line\n" + reference.out);
    REQUIRE(inode(log) == ino);
  }
  // Through a pipe (it used to be "No such file or directory"); a figure too.
  auto r = run_piped(with(diagram, {"--json", "/dev/stdout"}));
  REQUIRE(r.status == 0);
  REQUIRE(r.out == reference.out);
  r = run_piped(with(diagram, {"--svg", "/proc/self/fd/1"}));
  REQUIRE(r.status == 0);
  REQUIRE_THAT(r.out, Contains("<svg"));
  // A link the user made to /dev/stdout is the stream as well.
  fs::create_symlink("/dev/stdout", d / "out-link");
  r = run_piped(with(diagram, {"--json", (d / "out-link").string()}));
  REQUIRE(r.status == 0);
  REQUIRE(r.out == reference.out);
  // /dev/stderr: the JSON on standard error, nothing on standard output.
  const auto e = run_argv(with(diagram, {"--json", "/dev/stderr"}));
  REQUIRE(e.status == 0);
  REQUIRE(e.err == reference.out);
  // Standard output given twice is one destination; several figures cannot share it.
  r = run_piped(with(diagram, {"--json", "/dev/stdout", "--csv", "-"}));
  REQUIRE(r.status == 2);
  REQUIRE_THAT(r.err, Contains("--json and --csv write to the same destination (standard output)"));
  REQUIRE(r.out.empty());
  r = run_piped(with(kInsert, {"--svg", "/dev/stdout"}));
  REQUIRE(r.status == 2);
  REQUIRE_THAT(r.err, Contains("--svg draws 2 figures") && Contains("not standard output"));
  // A descriptor that is not open is refused before any work.
  r = run_piped(with(diagram, {"--json", "/dev/fd/7"}));
  REQUIRE(r.status == 2);
  REQUIRE_THAT(r.err, Contains("cannot write /dev/fd/7: descriptor 7 is not open"));
  // Write errors are reported as for "-": /dev/full as standard output.
  const int full = ::open("/dev/full", O_WRONLY | O_CLOEXEC);
  REQUIRE(full >= 0);
  r = run_on_fd(with(diagram, {"--json", "/dev/stdout"}), full);
  ::close(full);
  REQUIRE(r.status == 2);
  REQUIRE_THAT(r.err, Contains("cannot write /dev/stdout: No space left on device"));
}
