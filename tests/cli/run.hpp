// Runs the dualpeg binary (DUALPEG_CLI) and captures its exit status, stdout
// and stderr.
#pragma once

#include <array>
#include <cerrno>
#include <fcntl.h>
#include <spawn.h>
#include <vector>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace cli_test {

struct Result {
  int status;
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::filesystem::path scratch_dir() {
  auto dir = std::filesystem::temp_directory_path() / ("dualpeg-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

inline Result run(const std::string& args) {
  const auto err = scratch_dir() / "stderr.txt";
  const std::string cmd = std::string(DUALPEG_CLI) + " " + args + " 2>" + err.string();
  FILE* pipe = ::popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  const int raw = ::pclose(pipe);
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, out, slurp(err)};
}

// Runs the command with an argument vector (no shell: the arguments may hold
// any bytes). stdout goes to stdout_path when given (e.g. "/dev/full"),
// otherwise it is captured; stdin comes from stdin_path (default /dev/null).
inline Result run_argv(const std::vector<std::string>& args, const std::string& stdout_path = "",
                       const std::string& stdin_path = "/dev/null") {
  const auto out_file = scratch_dir() / "argv-stdout.txt";
  const auto err_file = scratch_dir() / "argv-stderr.txt";
  std::vector<std::string> all = {DUALPEG_CLI};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, stdin_path.c_str(), O_RDONLY, 0);
  const std::string out = stdout_path.empty() ? out_file.string() : stdout_path;
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, DUALPEG_CLI, &fa, nullptr, argv.data(), ::environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return {-2, "", "spawn failed"};
  int raw = 0;
  while (waitpid(pid, &raw, 0) < 0 && errno == EINTR) {
  }
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw),
          stdout_path.empty() ? slurp(out_file) : "", slurp(err_file)};
}

}  // namespace cli_test
