// dualpeg CLI — diagrams through gnuplot (driven through a pipe).
//
// A Plot collects layers in the normalised plane (X = Fx/Fz, Y = M/(r·Fz)) and
// renders them to SVG, PNG or PDF. gnuplot draws into a private temporary
// directory; the image is then written like every other output (output.hpp).
//
//   Plot p("Two-point inner contact (eq. 7)");
//   p.polygon(region.vertices, "slide region");
//   p.line(-5, 5, m, c, "tilt +");  p.vertical(-5, "X = -1/mu");
//   p.label(0, c, "lambda = 2.5");
//   p.render("fig4.svg");
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "support/output.hpp"

namespace dualpeg::cli {

class Plot {
 public:
  explicit Plot(std::string title);
  // A filled polygon (by default the slide region's green; `fill` replaces the
  // fill and border style, e.g. "fc rgb '#f4c7c3' fs solid 0.6 noborder").
  void polygon(const std::vector<Eigen::Vector2d>& vertices, const std::string& title,
               const std::string& fill = "");
  // The segment of Y = m·X + c between x0 and x1.
  void line(double x0, double x1, double m, double c, const std::string& title,
            const std::string& style = "");
  // A vertical line X = x over the plot's Y range.
  void vertical(double x, const std::string& title, const std::string& style = "");
  // A polyline through points (one point: a dot).
  void curve(const std::vector<Eigen::Vector2d>& points, const std::string& title,
             const std::string& style = "");
  // A marked point with a text label (to its left when label_left, e.g. for a
  // point on the plot's right edge).
  void point(double x, double y, const std::string& text, bool label_left = false);
  // A text label at (x, y).
  void label(double x, double y, const std::string& text);
  void set_range(double x0, double x1, double y0, double y1);
  void set_axis_labels(std::string x, std::string y);
  // Renders in the format to path ("-" for stdout), through write_output.
  // gnuplot is started with an argument vector (no shell), reads the script
  // on a pipe and draws into a private temporary directory under a fixed
  // name; no path reaches it. Throws SolverError when gnuplot fails,
  // InputError when path cannot be written. A text holding control characters
  // is drawn with them escaped (\x1b, as echo shows them). `naming`: who chose
  // the path (output.hpp; a sibling figure is Naming::Derived).
  void render(const std::string& path, PlotFormat format, Naming naming = Naming::User) const;
  // The same, the format taken from path's extension (.svg, .png or .pdf;
  // InputError for another).
  void render(const std::string& path) const;

 private:
  struct Layer {
    std::string kind, title, style;
    std::vector<Eigen::Vector2d> points;
  };
  std::string title_;
  std::string xlabel_ = "F_x / F_z", ylabel_ = "M / (r F_z)";
  std::vector<Layer> layers_;
  struct Text {
    double x, y;
    std::string text;
    bool mark;
    bool left = false;
  };
  std::vector<Text> texts_;
  bool has_range_ = false;
  double x0_ = 0, x1_ = 0, y0_ = 0, y1_ = 0;
};

}  // namespace dualpeg::cli
