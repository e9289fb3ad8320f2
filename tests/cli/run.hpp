// Runs the dualpeg binary (DUALPEG_CLI) with posix_spawn (never a shell) and
// captures its exit status, stdout and stderr.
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
#include <stdexcept>
#include <sys/wait.h>
#include <unistd.h>
#include <utility>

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

// stdout_path for a standard output that is closed (a shell's >&-).
inline const std::string kClosed = "<closed>";

// Runs the command with an argument vector (no shell: the arguments may hold
// any bytes). stdout goes to stdout_path when given (e.g. "/dev/full", or
// kClosed), or to the open descriptor stdout_fd (a pipe, a file opened for
// appending), otherwise it is captured; stdin comes from stdin_path (default /dev/null).
inline Result run_argv(const std::vector<std::string>& args, const std::string& stdout_path = "",
                       const std::string& stdin_path = "/dev/null", int stdout_fd = -1) {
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
  if (stdout_fd >= 0)
    posix_spawn_file_actions_adddup2(&fa, stdout_fd, 1);
  else if (stdout_path == kClosed)
    posix_spawn_file_actions_addclose(&fa, 1);
  else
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
          stdout_path.empty() && stdout_fd < 0 ? slurp(out_file) : "", slurp(err_file)};
}

// Splits a command line written in a test into words, as a POSIX shell would for
// blanks and quotes ('...', "...", backslash) and nothing else: no expansion,
// no redirection (a word that is a redirection operator is a test bug).
inline std::vector<std::string> split_words(const std::string& line) {
  std::vector<std::string> words;
  std::string word;
  bool in_word = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == ' ' || c == '\t' || c == '\n') {
      if (in_word) words.push_back(std::exchange(word, {}));
      in_word = false;
      continue;
    }
    in_word = true;
    if (c == '\'' || c == '"') {
      const std::size_t end = line.find(c, i + 1);
      if (end == std::string::npos) throw std::invalid_argument("unbalanced quote in: " + line);
      word += line.substr(i + 1, end - i - 1);
      i = end;
    } else if (c == '\\' && i + 1 < line.size()) {
      word += line[++i];
    } else {
      word += c;
    }
  }
  if (in_word) words.push_back(word);
  for (const auto& w : words)
    if (w == "<" || w == ">" || w == "|" || w == "2>" || w == "2>&1")
      throw std::invalid_argument("run() takes no shell redirection: " + line);
  return words;
}

// Runs the command on a line of words (split_words), without a shell.
inline Result run(const std::string& args) { return run_argv(split_words(args)); }

}  // namespace cli_test
