#include "support/plot.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <limits>
#include <unistd.h>

#include "dualpeg/errors.hpp"
#include "support/output.hpp"

namespace dualpeg::cli {
namespace {

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string terminal_for(const std::string& path) {
  const auto ext = std::filesystem::path(path).extension().string();
  if (ext == ".svg") return "svg size 960,680 dynamic enhanced font 'Helvetica,14' background rgb 'white'";
  if (ext == ".png") return "pngcairo size 1280,900 enhanced font 'Helvetica,14' background rgb 'white'";
  if (ext == ".pdf") return "pdfcairo size 8in,5.6in enhanced font 'Helvetica,11'";
  throw InputError(fmt::format("cannot plot to {}: the extension must be .svg, .png or .pdf", path));
}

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
  const std::string terminal = terminal_for(path);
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
  const auto tmp = std::filesystem::path(path).parent_path() /
                   fmt::format(".{}.tmp-{}", std::filesystem::path(path).filename().string(), ::getpid());
  std::string s;
  s += fmt::format("set terminal {}\nset output {}\n", terminal, quoted(tmp.string()));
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
      plots.push_back(fmt::format("$d{} with lines {} {}", i, style, title));
    }
  }
  if (plots.empty()) plots.push_back("NaN notitle");
  s += "plot ";
  for (std::size_t i = 0; i < plots.size(); ++i) s += (i ? ", \\\n     " : "") + plots[i];
  s += "\nunset output\n";

  const auto err = tmp.string() + ".err";
  FILE* pipe = ::popen(fmt::format("gnuplot 2>{}", quoted(err)).c_str(), "w");
  if (!pipe) throw SolverError("cannot start gnuplot (install gnuplot-nox)");
  std::fwrite(s.data(), 1, s.size(), pipe);
  const int status = ::pclose(pipe);
  std::error_code ec;
  if (status != 0 || !std::filesystem::exists(tmp)) {
    std::string why;
    try {
      why = read_file(err);
    } catch (...) {
    }
    std::filesystem::remove(tmp, ec);
    std::filesystem::remove(err, ec);
    throw SolverError(fmt::format("gnuplot failed to draw {}: {}", path, why));
  }
  std::filesystem::remove(err, ec);
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw InputError(fmt::format("cannot write {}: {}", path, ec.message()));
}

}  // namespace dualpeg::cli
