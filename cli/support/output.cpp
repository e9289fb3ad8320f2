#include "support/output.hpp"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fmt/format.h>
#include <iostream>
#include <limits.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "dualpeg/errors.hpp"
#include "dualpeg/parse.hpp"

namespace dualpeg::cli {
namespace fs = std::filesystem;
namespace {

// ---------------------------------------------------------------------------
// Signal guard: a fixed table the handler can read without locks or allocation.

constexpr int kSlots = 32;
struct Slot {
  std::atomic<bool> used{false};
  char path[PATH_MAX];
};
Slot g_slots[kSlots];
std::atomic<pid_t> g_child{0};
bool g_stdout_closed = false;

extern "C" void on_fatal_signal(int sig) {
  // Only async-signal-safe calls here.
  const pid_t child = g_child.load();
  if (child > 0) {
    ::kill(child, SIGKILL);
    ::waitpid(child, nullptr, 0);
  }
  for (int i = kSlots - 1; i >= 0; --i)
    if (g_slots[i].used.load(std::memory_order_acquire))
      if (::unlink(g_slots[i].path) != 0) ::rmdir(g_slots[i].path);
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

std::string quote(const std::string& path) { return echo(path, 200); }

[[noreturn]] void cannot_write(const std::string& path, const std::string& why) {
  if (path == "-") throw InputError(fmt::format("cannot write standard output: {}", why));
  throw InputError(fmt::format("cannot write {}: {}", quote(path), why));
}

// The final target of path: symbolic links followed (at most 40), each
// relative link resolved against the directory holding it.
std::string resolve_links(const std::string& path) {
  std::string p = path;
  for (int hop = 0; hop < 40; ++hop) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
    std::error_code ec;
    const fs::path link = fs::read_symlink(p, ec);
    if (ec) return p;
    p = link.is_absolute() ? link.string() : (fs::path(p).parent_path() / link).string();
  }
  cannot_write(path, "too many levels of symbolic links");
}

std::string parent_of(const std::string& target) {
  const fs::path parent = fs::path(target).parent_path();
  return parent.empty() ? "." : parent.string();
}

// What a destination is, after resolving links.
enum class Kind { Stdout, NewFile, RegularFile, Direct };

Kind classify_destination(const std::string& path, std::string& target, struct stat& st) {
  if (path == "-") return Kind::Stdout;
  if (path.empty()) cannot_write(path, "the path is empty");
  target = resolve_links(path);
  if (::stat(target.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) cannot_write(path, "it is a directory");
    if (S_ISBLK(st.st_mode)) cannot_write(path, "it is a block device (refusing to write a disk)");
    if (S_ISSOCK(st.st_mode)) cannot_write(path, "it is a socket");
    if (::access(target.c_str(), W_OK) != 0) cannot_write(path, std::strerror(errno));
    if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) return Kind::Direct;
    // A regular file is replaced: its directory must take a new entry.
    if (::access(parent_of(target).c_str(), W_OK | X_OK) != 0) cannot_write(path, std::strerror(errno));
    return Kind::RegularFile;
  }
  if (errno != ENOENT) cannot_write(path, std::strerror(errno));
  const std::string parent = parent_of(target);
  struct stat pst {};
  if (::stat(parent.c_str(), &pst) != 0) cannot_write(path, std::strerror(errno));
  if (!S_ISDIR(pst.st_mode)) cannot_write(path, std::strerror(ENOTDIR));
  if (::access(parent.c_str(), W_OK | X_OK) != 0) cannot_write(path, std::strerror(errno));
  return Kind::NewFile;
}

mode_t new_file_mode() {
  const mode_t mask = ::umask(0);
  ::umask(mask);
  return static_cast<mode_t>(0666 & ~mask);
}

bool ends_with(std::string_view s, std::string_view tail) {
  return s.size() >= tail.size() && s.substr(s.size() - tail.size()) == tail;
}

}  // namespace

// ---------------------------------------------------------------------------
// Reading

std::string read_file(const std::string& path, std::size_t max_bytes) {
  if (path.empty()) throw InputError("cannot read '': the path is empty");
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(fmt::format("cannot read {}: {}", quote(path), std::strerror(errno)));
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
    ::close(fd);
    throw InputError(fmt::format("cannot read {}: it is a directory", quote(path)));
  }
  std::string text;
  char buf[65536];
  while (true) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      throw InputError(fmt::format("cannot read {}: {}", quote(path), std::strerror(e)));
    }
    if (n == 0) break;
    if (text.size() + static_cast<std::size_t>(n) > max_bytes) {
      ::close(fd);
      throw InputError(fmt::format("cannot read {}: larger than {} bytes (the limit for this file)",
                                   quote(path), max_bytes));
    }
    text.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return text;
}

// ---------------------------------------------------------------------------
// Checking destinations

std::string_view plot_extension(PlotFormat f) {
  switch (f) {
    case PlotFormat::Svg: return ".svg";
    case PlotFormat::Png: return ".png";
    case PlotFormat::Pdf: return ".pdf";
  }
  return "";
}

void check_output_path(const std::string& path, const std::string& option) {
  (void)option;
  std::string target;
  struct stat st {};
  (void)classify_destination(path, target, st);
}

void OutputPlan::add(std::string option, std::string path) {
  if (!path.empty()) entries_.push_back({std::move(option), std::move(path)});
}

void OutputPlan::add_plot(std::string option, std::string path, PlotFormat format) {
  if (path.empty()) return;
  std::string lower = path;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  // A device or FIFO has no extension to match (e.g. /dev/null, a pipe).
  struct stat st {};
  const bool special = ::stat(path.c_str(), &st) == 0 && (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode));
  if (path != "-" && !special && !ends_with(lower, plot_extension(format)))
    throw InputError(fmt::format("{} writes {} images: the file name must end in {} (got {})", option,
                                 plot_extension(format).substr(1), plot_extension(format),
                                 quote(path)));
  add(std::move(option), std::move(path));
}

std::string sibling_path(const std::string& path, std::string_view suffix) {
  const auto dot = path.rfind('.');
  const auto slash = path.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
    return path + std::string(suffix);
  return path.substr(0, dot) + std::string(suffix) + path.substr(dot);
}

void OutputPlan::add_plot_set(const std::string& option, const std::string& path, PlotFormat format,
                              const std::vector<std::string>& suffixes) {
  if (path.empty()) return;
  struct stat st {};
  const bool special = path == "-" || (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode));
  if (special) {
    std::string names = "FILE";
    for (const auto& s : suffixes) names += ", FILE" + s;
    throw InputError(fmt::format("{} draws {} figures ({}): give a file name, not {}", option,
                                 suffixes.size() + 1, names, path == "-" ? "standard output" : quote(path)));
  }
  add_plot(option, path, format);
  for (const auto& s : suffixes) add_plot(option, sibling_path(path, s), format);
}

void OutputPlan::check() const {
  struct Seen {
    std::string option, key;
  };
  std::vector<Seen> seen;
  for (const auto& e : entries_) {
    std::string target;
    struct stat st {};
    const Kind kind = classify_destination(e.path, target, st);
    // Two outputs into one place would overwrite each other. A character
    // device (/dev/null) may take several.
    std::string key;
    if (kind == Kind::Stdout) key = "stdout";
    else if (kind == Kind::NewFile) {
      std::error_code ec;
      key = "path:" + fs::weakly_canonical(fs::absolute(target, ec), ec).string();
    } else if (!S_ISCHR(st.st_mode))
      key = fmt::format("inode:{}:{}", st.st_dev, st.st_ino);
    if (key.empty()) continue;
    for (const auto& s : seen)
      if (s.key == key)
        throw InputError(fmt::format("{} and {} write to the same destination ({}): give each its own",
                                     s.option, e.option, e.path == "-" ? "standard output" : quote(e.path)));
    seen.push_back({e.option, key});
  }
}

void prepare_output_directory(const std::string& dir, const std::string& option) {
  if (dir.empty()) throw InputError(fmt::format("{}: the directory name is empty", option));
  struct stat st {};
  if (::stat(dir.c_str(), &st) == 0) {
    if (!S_ISDIR(st.st_mode))
      throw InputError(fmt::format("{}: cannot write into {}: it exists and is not a directory",
                                   option, quote(dir)));
  } else if (errno != ENOENT || ::mkdir(dir.c_str(), 0777) != 0) {
    throw InputError(fmt::format("{}: cannot create directory {}: {}", option, quote(dir),
                                 std::strerror(errno)));
  }
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw InputError(fmt::format("{}: cannot write into {}: {}", option, quote(dir), std::strerror(errno)));
}

// ---------------------------------------------------------------------------
// Writing

OutputFile::OutputFile(const std::string& path) : path_(path) {
  struct stat st {};
  const Kind kind = classify_destination(path, target_, st);
  switch (kind) {
    case Kind::Stdout:
      std::cout.flush();
      std::fflush(stdout);
      if (g_stdout_closed) cannot_write(path, "it is closed");
      is_stdout_ = true;
      fd_ = STDOUT_FILENO;
      return;
    case Kind::Direct:
      fd_ = ::open(target_.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
      if (fd_ < 0) cannot_write(path, std::strerror(errno));
      return;
    case Kind::RegularFile:
    case Kind::NewFile: {
      mode_ = kind == Kind::RegularFile ? static_cast<mode_t>(st.st_mode & 07777) : new_file_mode();
      std::string templ = fmt::format("{}/.{}.tmp-XXXXXX", parent_of(target_), fs::path(target_).filename().string());
      fd_ = ::mkostemp(templ.data(), O_CLOEXEC);
      if (fd_ < 0) cannot_write(path, std::strerror(errno));
      temp_ = templ;
      slot_ = register_temporary(temp_);
      return;
    }
  }
}

OutputFile::~OutputFile() {
  if (!is_stdout_ && fd_ >= 0) ::close(fd_);
  if (!temp_.empty() && !committed_) ::unlink(temp_.c_str());
  if (slot_ >= 0) unregister_temporary(slot_);
}

void OutputFile::fail(int error_number) {
  if (!is_stdout_ && fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!temp_.empty()) ::unlink(temp_.c_str());
  temp_.clear();
  if (is_stdout_ && g_stdout_closed) cannot_write(path_, "it is closed");
  cannot_write(path_, std::strerror(error_number));
}

void OutputFile::write_all(const char* data, std::size_t size) {
  if (fd_ < 0) cannot_write(path_, "already closed");
  while (size > 0) {
    const ssize_t n = ::write(fd_, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail(errno);
    if (n == 0) fail(EIO);
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

void OutputFile::write(std::string_view text) {
  buffer_.append(text);
  if (buffer_.size() >= (std::size_t{1} << 16)) flush();
}

void OutputFile::flush() {
  if (buffer_.empty()) return;
  write_all(buffer_.data(), buffer_.size());
  buffer_.clear();
}

void OutputFile::commit() {
  flush();
  if (temp_.empty()) {
    if (!is_stdout_ && fd_ >= 0 && ::close(fd_) != 0) {
      fd_ = -1;
      cannot_write(path_, std::strerror(errno));
    }
    if (!is_stdout_) fd_ = -1;
    committed_ = true;
    return;
  }
  if (::fchmod(fd_, mode_) != 0 || ::fsync(fd_) != 0) fail(errno);
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) fail(errno);
  if (::rename(temp_.c_str(), target_.c_str()) != 0) fail(errno);
  committed_ = true;
  // The rename itself durable: fsync the directory (best effort).
  const int dir = ::open(parent_of(target_).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    (void)::fsync(dir);
    ::close(dir);
  }
}

void write_output(const std::string& path, const std::string& text) {
  OutputFile out(path);
  out.write(text);
  out.commit();
}

// ---------------------------------------------------------------------------
// Process-wide guards

void install_signal_guard() {
  // Descriptors 0-2 must be taken before anything is opened.
  for (int fd = 0; fd <= 2; ++fd) {
    if (::fcntl(fd, F_GETFD) != -1 || errno != EBADF) continue;
    const int opened = ::open(fd == 1 ? "/dev/full" : "/dev/null", fd == 0 ? O_RDONLY : O_WRONLY);
    if (opened >= 0 && opened != fd) {
      ::dup2(opened, fd);
      ::close(opened);
    }
    if (fd == 1) g_stdout_closed = true;
  }
  ::signal(SIGPIPE, SIG_IGN);
  struct sigaction sa {};
  sa.sa_handler = on_fatal_signal;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(sig, &sa, nullptr);
}

int register_temporary(const std::string& path) {
  if (path.size() >= PATH_MAX) return -1;
  for (int i = 0; i < kSlots; ++i) {
    bool expected = false;
    // Claim the slot, fill it, then publish it to the handler.
    if (!g_slots[i].used.load() && g_slots[i].path[0] == '\0') {
      std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
      if (g_slots[i].used.compare_exchange_strong(expected, true, std::memory_order_release)) return i;
    }
  }
  return -1;
}

void unregister_temporary(int slot) {
  if (slot < 0 || slot >= kSlots) return;
  g_slots[slot].used.store(false, std::memory_order_release);
  g_slots[slot].path[0] = '\0';
}

void register_child(pid_t pid) { g_child.store(pid); }

void finish_standard_output() {
  std::cout.flush();
  const bool bad = !std::cout || std::fflush(stdout) != 0 || std::ferror(stdout);
  const int e = errno;
  if (!bad) return;
  std::cout.clear();
  std::clearerr(stdout);
  throw InputError(fmt::format("cannot write standard output: {}",
                               g_stdout_closed ? "it is closed" : std::strerror(e)));
}

}  // namespace dualpeg::cli
