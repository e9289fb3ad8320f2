#include "support/plot.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fmt/format.h>
#include <limits>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "dualpeg/errors.hpp"
#include "dualpeg/io/files.hpp"
#include "dualpeg/parse.hpp"
#include "support/output.hpp"

extern char** environ;

namespace dualpeg::cli {
namespace {

// A gnuplot string literal. Single quotes: gnuplot substitutes backquoted
// commands and macros inside double quotes, never inside single quotes, where
// the only special character is the quote itself (written twice). A control
// character (a line break would end the command; ESC is a user's file's
// business, not the figure's) is drawn escaped, as echo shows it.
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : echo(s, s.size())) {
    out += c;
    if (c == '\'') out += '\'';
  }
  return out + "'";
}

std::string terminal_for(PlotFormat f) {
  switch (f) {
    case PlotFormat::Svg:
      return "svg size 960,680 dynamic enhanced font 'Helvetica,14' background rgb 'white'";
    case PlotFormat::Png:
      return "pngcairo size 1280,900 enhanced font 'Helvetica,14' background rgb 'white'";
    case PlotFormat::Pdf: return "pdfcairo size 8in,5.6in enhanced font 'Helvetica,11'";
  }
  return "";
}

// Closes a descriptor once.
void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

// Runs gnuplot in dir (argument vector, no shell; found on PATH), feeds it the
// script on stdin and returns what it wrote on stderr (at most 64 KiB).
// Throws SolverError when it cannot be started or does not exit with 0.
void run_gnuplot(const std::string& dir, const std::string& script) {
  int in[2], err[2];
  if (::pipe2(in, O_CLOEXEC) != 0) throw SolverError(fmt::format("cannot start gnuplot: {}", std::strerror(errno)));
  if (::pipe2(err, O_CLOEXEC) != 0) {
    ::close(in[0]), ::close(in[1]);
    throw SolverError(fmt::format("cannot start gnuplot: {}", std::strerror(errno)));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in[0], STDIN_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, err[1], STDERR_FILENO);
  posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t defaults, none;
  sigemptyset(&defaults);
  for (int sig : {SIGPIPE, SIGINT, SIGTERM, SIGHUP}) sigaddset(&defaults, sig);
  sigemptyset(&none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
  char arg0[] = "gnuplot";
  char* argv[] = {arg0, nullptr};
  pid_t pid = 0;
  const int spawned = ::posix_spawnp(&pid, "gnuplot", &actions, &attr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  ::close(in[0]);
  ::close(err[1]);
  if (spawned != 0) {
    ::close(in[1]), ::close(err[0]);
    throw SolverError(fmt::format("cannot start gnuplot: {} (install gnuplot-nox)", std::strerror(spawned)));
  }
  register_child(pid);
  // Feed the script and drain stderr together, so neither pipe can fill up
  // and stall the other.
  std::string messages;
  std::size_t sent = 0;
  int to_child = in[1], from_child = err[0];
  ::fcntl(to_child, F_SETFL, O_NONBLOCK);
  while (to_child >= 0 || from_child >= 0) {
    pollfd fds[2];
    nfds_t n = 0;
    if (to_child >= 0) fds[n++] = {to_child, POLLOUT, 0};
    if (from_child >= 0) fds[n++] = {from_child, POLLIN, 0};
    if (::poll(fds, n, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (nfds_t i = 0; i < n; ++i) {
      if (fds[i].fd == to_child && (fds[i].revents & (POLLOUT | POLLERR | POLLHUP))) {
        const ssize_t w = ::write(to_child, script.data() + sent, script.size() - sent);
        if (w > 0) sent += static_cast<std::size_t>(w);
        if ((w < 0 && errno != EAGAIN && errno != EINTR) || sent == script.size()) close_fd(to_child);
      } else if (fds[i].fd == from_child && (fds[i].revents & (POLLIN | POLLERR | POLLHUP))) {
        char buf[4096];
        const ssize_t r = ::read(from_child, buf, sizeof buf);
        if (r > 0 && messages.size() < 65536) messages.append(buf, static_cast<std::size_t>(r));
        if (r == 0 || (r < 0 && errno != EINTR && errno != EAGAIN)) close_fd(from_child);
      }
    }
  }
  close_fd(to_child);
  close_fd(from_child);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  register_child(0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    // gnuplot's own words, one line, cut.
    std::string why = messages;
    std::replace(why.begin(), why.end(), '\n', ' ');
    throw SolverError(fmt::format("gnuplot failed ({}): {}",
                                  WIFEXITED(status) ? fmt::format("exit status {}", WEXITSTATUS(status))
                                                    : fmt::format("signal {}", WTERMSIG(status)),
                                  echo(why, 300)));
  }
}

// A private directory for gnuplot to draw in, removed with what is in it
// (also on SIGINT/SIGTERM, through the signal guard).
class ScratchDir {
 public:
  ScratchDir() {
    const char* base = std::getenv("TMPDIR");
    std::string templ = std::string(base && *base ? base : "/tmp") + "/dualpeg-plot-XXXXXX";
    if (!::mkdtemp(templ.data()))
      throw SolverError(fmt::format("cannot make a temporary directory for gnuplot: {}", std::strerror(errno)));
    dir_ = templ;
    dir_slot_ = register_temporary(dir_);
  }
  ~ScratchDir() {
    for (auto& [file, slot] : files_) {
      ::unlink(file.c_str());
      unregister_temporary(slot);
    }
    ::rmdir(dir_.c_str());
    unregister_temporary(dir_slot_);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::string& path() const { return dir_; }
  // A file in the directory, registered for removal.
  std::string file(const std::string& name) {
    const std::string p = dir_ + "/" + name;
    files_.push_back({p, register_temporary(p)});
    return p;
  }

 private:
  std::string dir_;
  int dir_slot_ = -1;
  std::vector<std::pair<std::string, int>> files_;
};

}  // namespace

Plot::Plot(std::string title) : title_(std::move(title)) {}

void Plot::polygon(const std::vector<Eigen::Vector2d>& vertices, const std::string& title,
                   const std::string& fill) {
  layers_.push_back({"polygon", title, fill, vertices});
}

void Plot::line(double x0, double x1, double m, double c, const std::string& title,
                const std::string& style) {
  layers_.push_back({"line", title, style, {{x0, m * x0 + c}, {x1, m * x1 + c}}});
}

void Plot::vertical(double x, const std::string& title, const std::string& style) {
  layers_.push_back({"vertical", title, style, {{x, 0}}});
}

void Plot::curve(const std::vector<Eigen::Vector2d>& points, const std::string& title,
                 const std::string& style) {
  layers_.push_back({"line", title, style, points});
}

void Plot::point(double x, double y, const std::string& text, bool label_left) {
  texts_.push_back({x, y, text, true, label_left});
}
void Plot::label(double x, double y, const std::string& text) { texts_.push_back({x, y, text, false}); }

void Plot::set_range(double x0, double x1, double y0, double y1) {
  has_range_ = true;
  x0_ = x0, x1_ = x1, y0_ = y0, y1_ = y1;
}

void Plot::set_axis_labels(std::string x, std::string y) {
  xlabel_ = std::move(x);
  ylabel_ = std::move(y);
}

void Plot::render(const std::string& path) const {
  const std::string lower = std::filesystem::path(path).extension().string();
  for (PlotFormat f : {PlotFormat::Svg, PlotFormat::Png, PlotFormat::Pdf})
    if (lower == plot_extension(f)) return render(path, f);
  throw InputError(fmt::format("cannot plot to {}: the extension must be .svg, .png or .pdf", echo(path, 200)));
}

void Plot::render(const std::string& path, PlotFormat format, Naming naming) const {
  const std::string terminal = terminal_for(format);
  // The plot's range: given, or the data's bounding box with a margin.
  double x0 = x0_, x1 = x1_, y0 = y0_, y1 = y1_;
  if (!has_range_) {
    x0 = y0 = std::numeric_limits<double>::infinity();
    x1 = y1 = -x0;
    for (const auto& layer : layers_)
      for (const auto& p : layer.points) {
        x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x());
        if (layer.kind != "vertical") y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
      }
    if (!(y1 > y0)) y0 = -1, y1 = 1;
    const double mx = 0.08 * (x1 - x0 + 1e-12), my = 0.1 * (y1 - y0);
    x0 -= mx, x1 += mx, y0 -= my, y1 += my;
  }
  ScratchDir scratch;
  const std::string image_name = fmt::format("plot{}", plot_extension(format));
  const std::string image = scratch.file(image_name);
  std::string s;
  s += fmt::format("set terminal {}\nset output {}\n", terminal, quoted(image_name));
  s += fmt::format("set title {}\nset xlabel {}\nset ylabel {}\n", quoted(title_), quoted(xlabel_),
                   quoted(ylabel_));
  s += "set grid lc rgb '#dddddd'\nset xzeroaxis lt 1 lc rgb '#888888'\nset yzeroaxis lt 1 lc rgb '#888888'\n";
  s += "set key outside bottom center horizontal box opaque height 1\nset border lw 1.2\n";
  s += fmt::format("set xrange [{}:{}]\nset yrange [{}:{}]\n", x0, x1, y0, y1);
  for (const auto& t : texts_)
    s += t.mark ? fmt::format("set label {} at {},{} {} point pt 7 ps 1.3 lc rgb '#c0392b' offset {},0.8 front\n",
                              quoted(t.text), t.x, t.y, t.left ? "right" : "left", t.left ? -0.8 : 0.8)
                : fmt::format("set label {} at {},{} front\n", quoted(t.text), t.x, t.y);
  std::vector<std::string> plots;
  static const char* palette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                  "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};
  int color = 0;
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    const auto& layer = layers_[i];
    s += fmt::format("$d{} << EOD\n", i);
    if (layer.kind == "vertical") {
      s += fmt::format("{} {}\n{} {}\n", layer.points[0].x(), y0, layer.points[0].x(), y1);
    } else {
      for (const auto& p : layer.points) s += fmt::format("{} {}\n", p.x(), p.y());
      if (layer.kind == "polygon" && !layer.points.empty())
        s += fmt::format("{} {}\n", layer.points[0].x(), layer.points[0].y());
    }
    s += "EOD\n";
    const std::string title = layer.title.empty() ? "notitle" : "title " + quoted(layer.title);
    if (layer.kind == "polygon") {
      const std::string fill = !layer.style.empty()
                                   ? layer.style
                                   : "fc rgb '#bfe3bf' fs solid 0.7 border lc rgb '#3c8d3c'";
      plots.push_back(fmt::format("$d{} with filledcurves closed {} {}", i, fill, title));
    } else {
      const std::string style = !layer.style.empty()
                                    ? layer.style
                                    : fmt::format("lw 2.2 lc rgb '{}'", palette[color++ % 10]);
      // A polyline of one point draws nothing: show it as a dot.
      const char* with = layer.kind == "line" && layer.points.size() == 1 ? "points pt 7 ps 1.2" : "lines";
      plots.push_back(fmt::format("$d{} with {} {} {}", i, with, style, title));
    }
  }
  if (plots.empty()) plots.push_back("NaN notitle");
  s += "plot ";
  for (std::size_t i = 0; i < plots.size(); ++i) s += (i ? ", \\\n     " : "") + plots[i];
  s += "\nunset output\n";

  run_gnuplot(scratch.path(), s);
  std::string bytes;
  try {
    bytes = io::read_file(image, std::size_t{1} << 30);
  } catch (const InputError& e) {
    throw SolverError(fmt::format("gnuplot drew nothing for {}: {}", echo(path, 200), e.what()));
  }
  if (bytes.empty()) throw SolverError(fmt::format("gnuplot drew an empty file for {}", echo(path, 200)));
  write_output(path, bytes, naming);
}

}  // namespace dualpeg::cli
