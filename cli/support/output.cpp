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
#include <optional>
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

// The descriptor a path names as a stream: "-" and /dev/stdout are 1,
// /dev/stderr 2, /dev/stdin 0, /dev/fd/N and /proc/self/fd/N (or this
// process's /proc/PID/fd/N) are N. Opening such a name would open the file
// behind the descriptor anew (replacing an appended file, failing for a pipe);
// the descriptor is the stream the user meant.
std::optional<int> stream_descriptor(const std::string& path) {
  if (path == "-" || path == "/dev/stdout") return 1;
  if (path == "/dev/stderr") return 2;
  if (path == "/dev/stdin") return 0;
  std::string_view rest = path;
  const std::string own = fmt::format("/proc/{}/fd/", ::getpid());
  bool prefixed = false;
  for (std::string_view prefix : {std::string_view("/dev/fd/"), std::string_view("/proc/self/fd/"),
                                  std::string_view("/proc/thread-self/fd/"), std::string_view(own)})
    if (rest.substr(0, prefix.size()) == prefix) {
      rest.remove_prefix(prefix.size());
      prefixed = true;
      break;
    }
  if (!prefixed || rest.empty() || rest.size() > 9 || rest.find_first_not_of("0123456789") != std::string_view::npos)
    return std::nullopt;
  return std::stoi(std::string(rest));
}

// The final target of path: symbolic links followed (at most 40), each
// relative link resolved against the directory holding it. A link to a stream
// (/dev/stdout, ...) stops there: the stream is the target.
std::string resolve_links(const std::string& path) {
  std::string p = path;
  for (int hop = 0; hop < 40; ++hop) {
    struct stat st {};
    if (stream_descriptor(p) || ::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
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
enum class Kind { Stream, NewFile, RegularFile, Direct };

struct Destination {
  Kind kind = Kind::NewFile;
  std::string target;  // where the bytes end up (links resolved)
  struct stat st {};   // of the target (of the descriptor for a stream), when it exists
  int fd = -1;         // Kind::Stream
  bool exists = false;
};

// A new name: its directory must exist and take a new entry.
void check_new_name(const std::string& path, const std::string& target) {
  const std::string parent = parent_of(target);
  struct stat pst {};
  if (::stat(parent.c_str(), &pst) != 0) cannot_write(path, std::strerror(errno));
  if (!S_ISDIR(pst.st_mode)) cannot_write(path, std::strerror(ENOTDIR));
  if (::access(parent.c_str(), W_OK | X_OK) != 0) cannot_write(path, std::strerror(errno));
}

Destination classify_destination(const std::string& path, Naming naming) {
  Destination d;
  if (path.empty()) cannot_write(path, "the path is empty");
  if (naming == Naming::Derived) {
    // Made up by the command: created new or replacing a regular file, the
    // name itself (never what a link there points to).
    d.target = path;
    if (::lstat(path.c_str(), &d.st) != 0) {
      if (errno != ENOENT) cannot_write(path, std::strerror(errno));
      check_new_name(path, path);
      return d;
    }
    d.exists = true;
    if (S_ISLNK(d.st.st_mode))
      cannot_write(path, "it is a symbolic link, and a name derived from yours is never followed "
                         "(remove it or choose another name)");
    if (!S_ISREG(d.st.st_mode))
      cannot_write(path, "it is not a regular file, and a name derived from yours is only ever a new "
                         "or a regular file (remove it or choose another name)");
    if (::access(parent_of(path).c_str(), W_OK | X_OK) != 0) cannot_write(path, std::strerror(errno));
    d.kind = Kind::RegularFile;
    return d;
  }
  d.target = resolve_links(path);
  if (const auto fd = stream_descriptor(d.target)) {
    d.kind = Kind::Stream;
    d.fd = *fd;
    // Standard output is checked when it is written (a closed one is
    // reported then, as "-" always was); another descriptor must be open for
    // writing now.
    if (d.fd != STDOUT_FILENO) {
      const int flags = ::fcntl(d.fd, F_GETFL);
      if (flags < 0) cannot_write(path, fmt::format("descriptor {} is not open", d.fd));
      if ((flags & O_ACCMODE) == O_RDONLY) cannot_write(path, fmt::format("descriptor {} is open for reading only", d.fd));
    }
    d.exists = ::fstat(d.fd, &d.st) == 0;
    return d;
  }
  if (::stat(d.target.c_str(), &d.st) == 0) {
    d.exists = true;
    const struct stat& st = d.st;
    if (S_ISDIR(st.st_mode)) cannot_write(path, "it is a directory");
    if (S_ISBLK(st.st_mode)) cannot_write(path, "it is a block device (refusing to write a disk)");
    if (S_ISSOCK(st.st_mode)) cannot_write(path, "it is a socket");
    if (::access(d.target.c_str(), W_OK) != 0) cannot_write(path, std::strerror(errno));
    if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) {
      d.kind = Kind::Direct;
      return d;
    }
    // A regular file is replaced: its directory must take a new entry.
    if (::access(parent_of(d.target).c_str(), W_OK | X_OK) != 0) cannot_write(path, std::strerror(errno));
    d.kind = Kind::RegularFile;
    return d;
  }
  if (errno != ENOENT) cannot_write(path, std::strerror(errno));
  check_new_name(path, d.target);
  return d;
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
// Checking destinations

std::string_view plot_extension(PlotFormat f) {
  switch (f) {
    case PlotFormat::Svg: return ".svg";
    case PlotFormat::Png: return ".png";
    case PlotFormat::Pdf: return ".pdf";
  }
  return "";
}

void check_output_path(const std::string& path, const std::string& option, Naming naming) {
  (void)option;
  (void)classify_destination(path, naming);
}

bool is_standard_output(const std::string& path) {
  if (path.empty()) return false;
  try {
    return stream_descriptor(resolve_links(path)) == STDOUT_FILENO;
  } catch (const InputError&) {
    return false;  // a link loop: not a stream (the plan's check says why)
  }
}

std::string printable_text(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if ((u < 0x20 && c != '\n' && c != '\t') || u == 0x7f) out += fmt::format("\\x{:02x}", u);
    else out += c;
  }
  return out;
}

namespace {

// A stream (standard output, /dev/fd/N), a character device or a FIFO: a
// destination that takes bytes as they come and has no file name of its own.
bool is_stream_or_device(const std::string& path) {
  if (path == "-") return true;
  struct stat st {};
  try {
    const std::string target = resolve_links(path);
    return stream_descriptor(target) ||
           (::stat(target.c_str(), &st) == 0 && (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)));
  } catch (const InputError&) {
    return false;
  }
}

std::string shown(const std::string& path) {
  return is_standard_output(path) ? "standard output" : quote(path);
}

}  // namespace

void OutputPlan::add(std::string option, std::string path, Naming naming) {
  if (!path.empty()) entries_.push_back({std::move(option), std::move(path), naming});
}

void OutputPlan::add_input(std::string option, std::string path) {
  if (!path.empty()) inputs_.push_back({std::move(option), std::move(path), Naming::User});
}

void OutputPlan::add_plot(std::string option, std::string path, PlotFormat format, Naming naming) {
  if (path.empty()) return;
  std::string lower = path;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  // A stream, device or FIFO has no extension to match (e.g. /dev/null, a pipe).
  if (!is_stream_or_device(path) && !ends_with(lower, plot_extension(format)))
    throw InputError(fmt::format("{} writes {} images: the file name must end in {} (got {})", option,
                                 plot_extension(format).substr(1), plot_extension(format),
                                 quote(path)));
  add(std::move(option), std::move(path), naming);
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
  if (is_stream_or_device(path)) {
    std::string names = "FILE";
    for (const auto& s : suffixes) names += ", FILE" + s;
    throw InputError(fmt::format("{} draws {} figures ({}): give a file name, not {}", option,
                                 suffixes.size() + 1, names, shown(path)));
  }
  add_plot(option, path, format);
  for (const auto& s : suffixes) add_plot(option, sibling_path(path, s), format, Naming::Derived);
}

void OutputPlan::check() const {
  // The inputs as files (links followed; "-" is standard input). A terminal
  // or /dev/null may be read and written at once.
  struct File {
    const Entry* entry;
    dev_t dev;
    ino_t ino;
  };
  std::vector<File> inputs;
  for (const auto& in : inputs_) {
    struct stat st {};
    const bool ok = in.path == "-" ? ::fstat(STDIN_FILENO, &st) == 0 : ::stat(in.path.c_str(), &st) == 0;
    if (ok && !S_ISCHR(st.st_mode)) inputs.push_back({&in, st.st_dev, st.st_ino});
  }
  struct Seen {
    std::string option, key;
  };
  std::vector<Seen> seen;
  for (const auto& e : entries_) {
    const Destination d = classify_destination(e.path, e.naming);
    const bool device = d.exists && S_ISCHR(d.st.st_mode);
    if (d.exists && !device)
      for (const auto& in : inputs)
        if (in.dev == d.st.st_dev && in.ino == d.st.st_ino)
          throw InputError(fmt::format(
              "{} {} is the same file as {} {}: writing it would destroy the input; give the output "
              "another name",
              e.option, is_standard_output(e.path) ? "(standard output)" : quote(e.path), in.entry->option,
              in.entry->path == "-" ? "(standard input)" : quote(in.entry->path)));
    // Two outputs into one place would overwrite each other: one stream, one
    // file under two names (or a stream and the file it is). A character
    // device (/dev/null, a terminal) may take several.
    std::vector<std::string> keys;
    if (d.kind == Kind::Stream) keys.push_back(fmt::format("fd:{}", d.fd));
    if (d.kind == Kind::NewFile) {
      std::error_code ec;
      keys.push_back("path:" + fs::weakly_canonical(fs::absolute(d.target, ec), ec).string());
    } else if (d.exists && !device) {
      keys.push_back(fmt::format("inode:{}:{}", d.st.st_dev, d.st.st_ino));
    }
    for (const auto& key : keys)
      for (const auto& s : seen)
        if (s.key == key)
          throw InputError(fmt::format("{} and {} write to the same destination ({}): give each its own",
                                       s.option, e.option, shown(e.path)));
    for (auto& key : keys) seen.push_back({e.option, std::move(key)});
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

OutputFile::OutputFile(const std::string& path, Naming naming) : path_(path) {
  const Destination d = classify_destination(path, naming);
  target_ = d.target;
  switch (d.kind) {
    case Kind::Stream:
      // What was printed before goes first.
      std::cout.flush();
      std::fflush(stdout);
      std::cerr.flush();
      if (d.fd == STDOUT_FILENO && g_stdout_closed) cannot_write(path, "it is closed");
      is_stream_ = true;
      fd_ = d.fd;
      return;
    case Kind::Direct:
      fd_ = ::open(target_.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
      if (fd_ < 0) cannot_write(path, std::strerror(errno));
      return;
    case Kind::RegularFile:
    case Kind::NewFile: {
      mode_ = d.kind == Kind::RegularFile ? static_cast<mode_t>(d.st.st_mode & 07777) : new_file_mode();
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
  if (!is_stream_ && fd_ >= 0) ::close(fd_);
  if (!temp_.empty() && !committed_) ::unlink(temp_.c_str());
  if (slot_ >= 0) unregister_temporary(slot_);
}

void OutputFile::fail(int error_number) {
  if (!is_stream_ && fd_ >= 0) ::close(fd_);
  const bool closed_stdout = is_stream_ && fd_ == STDOUT_FILENO && g_stdout_closed;
  fd_ = -1;
  if (!temp_.empty()) ::unlink(temp_.c_str());
  temp_.clear();
  if (closed_stdout) cannot_write(path_, "it is closed");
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
    if (!is_stream_ && fd_ >= 0 && ::close(fd_) != 0) {
      fd_ = -1;
      cannot_write(path_, std::strerror(errno));
    }
    if (!is_stream_) fd_ = -1;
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

void write_output(const std::string& path, const std::string& text, Naming naming) {
  OutputFile out(path, naming);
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
