// dualpeg states on the command line: the JSON contract, CSV, the sweep, and
// bad input (exit 2 naming the field, no output file).
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <fcntl.h>
#include <pty.h>
#include <spawn.h>
#include <sstream>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace {

struct Result {
  int status = -1;
  std::string out, err;
};

// Runs DUALPEG_CLI with an argument vector (no shell), capturing stdout and
// stderr through files.
Result run(std::vector<std::string> args) {
  const auto dir = std::filesystem::temp_directory_path() / "dualpeg_states_cli";
  std::filesystem::create_directories(dir);
  const auto out = dir / ("out" + std::to_string(::getpid()));
  const auto err = dir / ("err" + std::to_string(::getpid()));
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  args.insert(args.begin(), DUALPEG_CLI);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  Result r;
  if (posix_spawn(&pid, DUALPEG_CLI, &fa, nullptr, argv.data(), environ) == 0) {
    int st = 0;
    waitpid(pid, &st, 0);
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  }
  posix_spawn_file_actions_destroy(&fa);
  const auto slurp = [](const std::filesystem::path& p) {
    std::ifstream f(p);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  };
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

// Runs DUALPEG_CLI with its data segment (heap) limited to `data_bytes`
// (RLIMIT_DATA), stdout and stderr to /dev/null; the exit status, or -1 when
// it died (std::bad_alloc aborts).
int run_with_memory_limit(std::vector<std::string> args, rlim_t data_bytes) {
  args.insert(args.begin(), DUALPEG_CLI);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const rlimit lim{data_bytes, data_bytes};
    const int null = ::open("/dev/null", O_WRONLY);
    if (::setrlimit(RLIMIT_DATA, &lim) != 0 || null < 0) ::_exit(100);
    ::dup2(null, 1), ::dup2(null, 2);
    ::execve(DUALPEG_CLI, argv.data(), environ);
    ::_exit(101);
  }
  int st = 0;
  ::waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// Runs DUALPEG_CLI with stderr on a pseudo-terminal (stdout to /dev/null) and
// returns what it wrote there.
std::string stderr_on_terminal(std::vector<std::string> args) {
  int master = -1, slave = -1;
  if (::openpty(&master, &slave, nullptr, nullptr, nullptr) != 0) return "openpty failed";
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, slave, 2);
  posix_spawn_file_actions_addclose(&fa, master);
  args.insert(args.begin(), DUALPEG_CLI);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const bool spawned = posix_spawn(&pid, DUALPEG_CLI, &fa, nullptr, argv.data(), environ) == 0;
  posix_spawn_file_actions_destroy(&fa);
  ::close(slave);
  std::string text;
  char buf[4096];
  // Read until the child's end of the terminal closes (EIO), so it never blocks on a full one.
  for (ssize_t n; spawned && (n = ::read(master, buf, sizeof buf)) > 0;)
    text.append(buf, static_cast<std::size_t>(n));
  ::close(master);
  if (spawned) ::waitpid(pid, nullptr, 0);
  return text;
}

}  // namespace

TEST_CASE("states --json: the contract of issue 10", "[cli][states]") {
  const auto r = run({"states", "--D", "10.05", "--depth", "5", "--tilt", "0.004", "--json", "-"});
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["depth"] == 5.0);
  CHECK(j["geometry"]["R1"] == 5.025);
  REQUIRE(j["tilts"].size() == 2);
  const auto& plus = j["tilts"][0];
  CHECK(plus["tilt"] == "+");
  CHECK(plus["mode"] == "two-point-outer");
  CHECK(plus["active"] == nlohmann::json({"left.outer.mouth", "right.outer.tip"}));
  CHECK(plus["theta_max"].get<double>() == Approx(0.006).epsilon(1e-3));
  CHECK(plus["offset"].is_number());
  CHECK(plus["name"].is_string());
  CHECK(plus["wedging"]["possible"] == true);
  CHECK(plus["wedging"]["witness"].size() == 2);
  const auto& minus = j["tilts"][1];
  CHECK(minus["tilt"] == "-");
  CHECK(minus["active"] == nlohmann::json({"left.outer.tip", "right.outer.mouth"}));
  CHECK(minus["theta_max"].get<double>() < 0);
  // --tilt: the fit interval with the touching sites at each end.
  CHECK(j["fit"]["empty"] == false);
  CHECK(j["fit"]["lo"].get<double>() < j["fit"]["hi"].get<double>());
  CHECK(j["fit"]["at_lo"] == nlohmann::json({"left.outer.mouth"}));
  CHECK(j["fit"]["at_hi"] == nlohmann::json({"right.outer.tip"}));
  // Where pegs at that tilt get stuck: θ·l ≈ 0.03 (docs eq. 6).
  CHECK(j["forming"]["depth"].get<double>() == Approx(0.03 / 0.004).epsilon(1e-3));
}

TEST_CASE("states: a deep insertion does not wedge", "[cli][states]") {
  const auto r = run({"states", "--D", "10.05", "--depth", "12", "--json", "-"});
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["tilts"][0]["mode"] == "two-point-outer");
  CHECK(j["tilts"][0]["wedging"]["possible"] == false);  // l = 12 > μ(Sp + d) = 8
}

TEST_CASE("states --depth-range: samples and CSV", "[cli][states]") {
  const auto dir = std::filesystem::temp_directory_path() / "dualpeg_states_cli";
  std::filesystem::create_directories(dir);
  const auto csv = (dir / "sweep.csv").string();
  const auto r = run({"states", "--D", "10.05", "--depth-range", "0.5:10", "--samples", "20",
                      "--json", "-", "--csv", csv});
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["samples"].size() == 20);
  CHECK(j["samples"][0]["depth"] == 0.5);
  CHECK(j["samples"][19]["depth"] == 10.0);
  CHECK(j["samples"][19]["tilts"][0]["mode"] == "two-point-outer");
  std::ifstream f(csv);
  std::string line;
  int rows = 0;
  std::getline(f, line);
  CHECK(line.rfind("depth,tilt,theta_max,offset,active,mode,name", 0) == 0);
  while (std::getline(f, line)) ++rows;
  CHECK(rows == 40);
}

// Issue 20, item 6: the sweep kept every depth's states and their JSON tree
// (846 MB at 10^5 depths). It is streamed now: 10^4 depths run in a 48 MiB
// heap, which the kept sweep (about 90 MB there) does not survive.
TEST_CASE("states --depth-range streams: memory does not grow with --samples", "[cli][states]") {
  const auto dir = std::filesystem::temp_directory_path() / "dualpeg_states_cli";
  std::filesystem::create_directories(dir);
  const auto json = (dir / "stream.json").string(), csv = (dir / "stream.csv").string();
  const rlim_t heap = rlim_t{48} << 20;
  REQUIRE(run_with_memory_limit({"states", "--D", "10.05", "--depth-range", "0.5:12", "--samples",
                                 "10000", "--json", json, "--csv", csv},
                                heap) == 0);
  std::ifstream f(json);
  std::stringstream text;
  text << f.rdbuf();
  // The streamed text is what nlohmann's dump(2) of the whole object gives.
  const auto j = nlohmann::json::parse(text.str());
  CHECK(text.str() == j.dump(2) + "\n");
  REQUIRE(j["samples"].size() == 10000);
  CHECK(j["samples"][0]["depth"] == 0.5);
  CHECK(j["samples"][9999]["depth"] == 12.0);
  CHECK(j["depth_range"] == nlohmann::json::array({0.5, 12.0}));
  std::ifstream c(csv);
  CHECK(std::count(std::istreambuf_iterator<char>(c), {}, '\n') == 1 + 2 * 10000);
}

// Issue 20, item 6: one range of sample counts, stated in the message (the
// same words as Python's states(samples=...), tests/python/test_states.py).
TEST_CASE("states --samples beyond 100000 is refused with the range", "[cli][states]") {
  for (const char* n : {"100001", "3000000", "10000000", "1e7"}) {
    const auto r = run({"states", "--D", "10.05", "--depth-range", "1:5", "--samples", n});
    INFO(n << ": " << r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find("--samples must be a whole number from 2 to 100000") != std::string::npos);
    CHECK(r.out.empty());
  }
  CHECK(run({"states", "--D", "10.05", "--depth-range", "1:5", "--samples", "2"}).status == 0);
}

// Issue 20, item 6: progress on stderr when it is a terminal, and only then.
TEST_CASE("states --depth-range: progress only on a terminal", "[cli][states]") {
  const std::vector<std::string> sweep = {"states", "--D", "10.05", "--depth-range", "1:5",
                                          "--samples", "400"};
  const std::string shown = stderr_on_terminal(sweep);
  INFO(shown);
  CHECK(shown.find("100.0% 400/400") != std::string::npos);
  const auto r = run(sweep);  // stderr is a file
  CHECK(r.status == 0);
  CHECK(r.err.empty());
}

TEST_CASE("states: bad input exits 2 naming the field, no output written", "[cli][states]") {
  const auto dir = std::filesystem::temp_directory_path() / "dualpeg_states_cli";
  std::filesystem::create_directories(dir);
  const auto out = (dir / "never.json").string();
  std::filesystem::remove(out);
  struct Case {
    std::vector<std::string> args;
    const char* field;
  };
  const std::vector<Case> cases = {
      {{"--D", "9.99", "--depth", "5"}, "R1"},                      // hole not larger than its peg
      {{"--R1", "5.1", "--R2", "4.9", "--depth", "5"}, "R2"},
      {{"--mu", "0.2", "--d", "10", "--sp", "10.5", "--sh", "10.5", "--D", "10.6", "--depth", "5"},
       "overlap"},
      {{"--D", "10.05", "--depth", "0"}, "--depth"},
      {{"--D", "10.05", "--depth", "-1"}, "--depth"},
      {{"--D", "10.05", "--depth", "nan"}, "--depth"},
      {{"--D", "nan", "--depth", "5"}, "--D"},
      {{"--D", "10.05", "--depth", "5", "--tilt", "1.6"}, "--tilt"},
      {{"--D", "10.05", "--depth", "5", "--tilt", "nan"}, "--tilt"},
      {{"--D", "10.05", "--depth", "5", "--mu", "nan"}, "--mu"},
      {{"--D", "10.05", "--depth-range", "5:1"}, "--depth-range"},
      {{"--D", "10.05", "--depth-range", "1:5", "--samples", "1"}, "--samples"},
      {{"--depth", "5"}, "holes"},
      {{"--D", "10.05", "--depth", "5", "--l", "5"}, "--l"},
      {{"--D", "10.2", "--mu", "0.2", "--d", "10", "--sp", "30", "--sh", "30.3", "--depth", "5"},
       "do not fit"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> args = {"states"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    args.insert(args.end(), {"--json", out});
    const auto r = run(args);
    INFO(c.field << ": " << r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find(c.field) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(out));
  }
}

TEST_CASE("diagram and classify with holes: --mode auto from the parts", "[cli][states]") {
  const std::string outer = std::string(DUALPEG_SOURCE_DIR) + "/geometries/outer.toml";
  // auto is the default with holes: the state at l = 5 is two-point outer.
  auto r = run({"diagram", "--geometry", outer, "--D", "10.05", "--json", "-"});
  REQUIRE(r.status == 0);
  auto j = nlohmann::json::parse(r.out);
  CHECK(j["mode"] == "two-point-outer");
  CHECK(j["wedging"]["contacts"] == "exact");
  CHECK(j["wedging"]["possible"] == true);
  // A --mode that contradicts the parts is refused with both named.
  r = run({"diagram", "--geometry", outer, "--D", "10.05", "--mode", "two-point-inner"});
  CHECK(r.status == 2);
  CHECK(r.err.find("two-point-inner") != std::string::npos);
  CHECK(r.err.find("two-point outer") != std::string::npos);
  // The same --mode as the parts is accepted.
  r = run({"classify", "--geometry", outer, "--D", "10.05", "--mode", "two-point-outer",
           "--wrench", "0,10,0", "--json", "-"});
  REQUIRE(r.status == 0);
  j = nlohmann::json::parse(r.out);
  CHECK(j["status"] == "slide");
  CHECK(j["wedging"]["possible"] == true);
  // A state that is not a paper mode is named and refused.
  r = run({"diagram", "--mu", "0.2", "--l", "0.8", "--d", "10", "--sp", "30", "--sh", "29.98",
           "--D", "10.05"});
  CHECK(r.status == 2);
  CHECK(r.err.find("left peg's own two-point contact") != std::string::npos);
  CHECK(r.err.find("at depth 0.8, tilt +: ") != std::string::npos);  // the state named, not "the parts reach the …"
  // Without holes nothing changes: --mode is required, auto needs holes.
  r = run({"diagram"});
  CHECK(r.status == 2);
  CHECK(r.err.find("--mode") != std::string::npos);
  r = run({"diagram", "--mode", "auto"});
  CHECK(r.status == 2);
  CHECK(r.err.find("holes") != std::string::npos);
  // Commands that do not use holes refuse them.
  r = run({"envelope", "--mode", "two-point-inner", "--k-range", "0:1", "--D", "10.05"});
  CHECK(r.status == 2);
  CHECK(r.err.find("holes") != std::string::npos);
}
