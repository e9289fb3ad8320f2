// dualpeg diagram — the jamming diagram of one contact mode: both tilts'
// sliding lines from the equilibrium model, the paper's printed line beside
// them with its deviation, and the slide region (figures 4, 6, 8, 10, 12).
#include <cmath>
#include <fmt/format.h>
#include <iostream>

#include "dualpeg/diagram.hpp"
#include "dualpeg/io/json.hpp"
#include "dualpeg/io/wedging_report.hpp"
#include "dualpeg/paper.hpp"
#include "support/command.hpp"
#include "support/options.hpp"
#include "support/output.hpp"
#include "support/parts_mode.hpp"
#include "support/plot.hpp"

namespace dualpeg::cli {
namespace {

struct DiagramOptions {
  ModeOptions mode;
  GeometryOptions geometry;
  RatioOptions ratios;
  std::string json, csv, svg, png, pdf;
};

struct Diagram {
  Mode mode;
  Geometry g;
  ForceRatios kq;
  SlidingLine plus, minus;
  paper::PrintedLine paper_plus, paper_minus;
  double paper_deviation;
  Region region;
  ModeWedging wedging;  // small-angle contacts, both tilts; with holes the exact ones
  std::optional<Holes> holes;
  std::string state_text;  // with holes: the state found (parts_mode.hpp)
};

// Largest |Y_model − Y_paper| over the model line's valid X-range (both are
// lines, so the ends suffice); for the vertical lines, the distance in X.
double deviation(const SlidingLine& model, const paper::PrintedLine& printed) {
  if (model.vertical || printed.vertical)
    return model.vertical && printed.vertical ? std::abs(model.x - printed.x)
                                              : std::numeric_limits<double>::infinity();
  double worst = 0;
  for (double X : {model.x_min, model.x_max})
    worst = std::max(worst, std::abs(model.at(X) - (printed.slope * X + printed.intercept)));
  return worst;
}

Diagram compute(const DiagramOptions& o) {
  Diagram d;
  const ResolvedParts parts = resolve_mode_and_parts(o.mode, o.geometry);
  d.mode = parts.mode;
  d.g = parts.g;
  d.holes = parts.holes;
  d.state_text = parts.state_text;
  d.kq = resolve_ratios(o.ratios, d.mode);
  d.plus = mode_line(d.mode, Tilt::Plus, d.g, d.kq);
  d.minus = mode_line(d.mode, Tilt::Minus, d.g, d.kq);
  d.paper_plus = paper::printed_line(d.mode, d.g, d.kq);
  d.paper_minus = paper::printed_other_tilt(d.paper_plus);
  d.paper_deviation =
      std::max(deviation(d.plus, d.paper_plus), deviation(d.minus, d.paper_minus));
  const SlidingLine lines[] = {d.plus, d.minus};
  d.region = region_of_lines(lines, 1.0 / d.g.friction.mu);
  d.wedging = parts.exact_wedging ? *parts.exact_wedging : mode_wedging(d.mode, d.g);
  return d;
}

nlohmann::json to_json(const Diagram& d) {
  nlohmann::json j;
  j["mode"] = mode_name(d.mode);
  j["section"] = mode_section(d.mode);
  j["geometry"] = geometry_json(d.g);
  j["ratios"] = ratios_json(d.kq);
  j["lines"] = {line_json(d.plus, Tilt::Plus), line_json(d.minus, Tilt::Minus)};
  j["paper"] = {{"equation", mode_equation(d.mode)},
                {"lines", {printed_line_json(d.paper_plus, Tilt::Plus),
                           printed_line_json(d.paper_minus, Tilt::Minus)}},
                {"max_abs_deviation", number(d.paper_deviation)},
                {"assumes_equal_pegs", mode_assumes_equal_pegs(d.mode)}};
  j["region"] = region_json(d.region);
  j["wedging"] = wedging_json(d.wedging);
  if (d.holes) {
    j["wedging"]["contacts"] = "exact";
    j["holes"] = {{"R1", d.holes->R1}, {"R2", d.holes->R2}};
    j["state"] = d.state_text;
  }
  return j;
}

std::string to_csv(const Diagram& d) {
  std::string s = "series,x,y\n";
  const double xl = 1.0 / d.g.friction.mu;
  for (auto [name, line] : {std::pair{"line+", d.plus}, std::pair{"line-", d.minus}}) {
    if (line.vertical) continue;
    for (double X : {-xl, xl}) s += fmt::format("{},{},{}\n", name, X, line.at(X));
  }
  for (const auto& v : d.region.vertices) s += fmt::format("region,{},{}\n", v.x(), v.y());
  return s;
}

std::string summary(const Diagram& d) {
  std::string s = fmt::format("{} contact (paper §{}, eq. {})\n", mode_name(d.mode),
                              mode_section(d.mode), mode_equation(d.mode));
  s += fmt::format("  geometry: mu={} l={} r1={} r2={} sp={} sh={}  (r={}, lambda={:.6g})\n",
                   d.g.friction.mu, d.g.l, d.g.r1, d.g.r2, d.g.sp, d.g.sh, d.g.r(), d.g.lambda());
  if (mode_uses_k(d.mode))
    s += fmt::format("  ratios: k={}{}\n", d.kq.k, mode_uses_q(d.mode) ? fmt::format(" q={}", d.kq.q) : "");
  for (auto [t, line] : {std::pair{Tilt::Plus, d.plus}, std::pair{Tilt::Minus, d.minus}}) {
    if (line.vertical)
      s += fmt::format("  tilt {}: X = {:.10g}\n", tilt_sign(t), line.x);
    else
      s += fmt::format("  tilt {}: Y = {:.10g} X {:+.10g}   for {:.6g} <= X <= {:.6g}\n",
                       tilt_sign(t), line.slope, line.intercept, line.x_min, line.x_max);
  }
  s += fmt::format("  paper eq. ({}): max |deviation| = {:.3g}\n", mode_equation(d.mode),
                   d.paper_deviation);
  if (!d.region.bounded)
    s += fmt::format("  slide region: the strip |X| <= {:.6g} (unbounded in Y)\n", 1 / d.g.friction.mu);
  else if (d.region.empty())
    s += "  slide region: empty (every wrench jams)\n";
  else
    s += fmt::format("  slide region: {} vertices, area {:.6g}\n", d.region.vertices.size(),
                     d.region.area);
  if (d.holes) s += fmt::format("  {}\n", d.state_text);
  s += fmt::format("  {} ({})\n", wedging_words(d.wedging, false), d.wedging.reason());
  return s;
}

void plot(const Diagram& d, const std::string& path, PlotFormat format) {
  const double xl = 1.0 / d.g.friction.mu;
  std::string title = fmt::format("{} contact, eq. ({}): μ = {}, l = {}, r_1 = {}, r_2 = {}, S_p = {}",
                                  mode_title(d.mode), mode_equation(d.mode), d.g.friction.mu, d.g.l, d.g.r1,
                                  d.g.r2, d.g.sp);
  if (mode_uses_k(d.mode)) title += fmt::format(", k = {}", d.kq.k);
  if (mode_uses_q(d.mode)) title += fmt::format(", q = {}", d.kq.q);
  Plot p(title);
  p.set_axis_labels("F_x / F_z", "M / (r F_z)");
  double ymax = 1;
  for (const auto& line : {d.plus, d.minus})
    if (!line.vertical)
      ymax = std::max({ymax, std::abs(line.at(-xl)), std::abs(line.at(xl))});
  if (d.plus.vertical) ymax = 2 * d.g.lambda() + 2;
  ymax *= 1.15;
  p.set_range(-1.25 * xl, 1.25 * xl, -ymax, ymax);
  if (!d.region.bounded)
    p.polygon({{-xl, -ymax}, {xl, -ymax}, {xl, ymax}, {-xl, ymax}}, "slide region");
  else if (!d.region.empty())
    p.polygon(d.region.vertices, "slide region");
  p.vertical(-xl, "one-point boundaries X = ±1/μ (eq. 3)", "dt 2 lw 1.8 lc rgb '#555555'");
  p.vertical(xl, "", "dt 2 lw 1.8 lc rgb '#555555'");
  for (auto [t, line] : {std::pair{Tilt::Plus, d.plus}, std::pair{Tilt::Minus, d.minus}}) {
    if (line.vertical) continue;
    const std::string color = t == Tilt::Plus ? "#1f77b4" : "#d62728";
    p.line(-xl, xl, line.slope, line.intercept, fmt::format("tilt {}: Y = {:.4g} X {:+.4g}", tilt_sign(t), line.slope, line.intercept),
           fmt::format("lw 2.4 lc rgb '{}'", color));
    p.point(0, line.intercept, fmt::format("c = {:.4g}", line.intercept));
  }
  if (d.region.bounded && !d.region.empty()) {
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (const auto& v : d.region.vertices) centre += v / static_cast<double>(d.region.vertices.size());
    p.label(centre.x() - 0.06 * xl, centre.y() + 0.05 * ymax, "SLIDE");
    p.label(0.35 * xl, 0.85 * ymax, "JAM");
    p.label(-0.45 * xl, -0.85 * ymax, "JAM");
  }
  p.label(-xl, -0.93 * ymax, " X = -1/μ");
  p.label(xl, -0.93 * ymax, " X = 1/μ");
  p.render(path, format);
}

void add_diagram(CLI::App& app) {
  auto o = std::make_shared<DiagramOptions>();
  auto* cmd = app.add_subcommand("diagram", "jamming diagram of one contact mode (figures 4-12)");
  add_mode_options(*cmd, o->mode);
  add_geometry_options(*cmd, o->geometry);
  add_ratio_options(*cmd, o->ratios);
  cmd->add_option("--json", o->json, "write the diagram as JSON (- for stdout)")->type_name("FILE|-");
  cmd->add_option("--csv", o->csv, "write the lines' end points and the region's vertices")->type_name("FILE|-");
  cmd->add_option("--svg", o->svg, "draw the diagram as SVG")->type_name("FILE");
  cmd->add_option("--png", o->png, "draw the diagram as PNG")->type_name("FILE");
  cmd->add_option("--pdf", o->pdf, "draw the diagram as PDF")->type_name("FILE");
  cmd->callback([o] {
    OutputPlan plan;
    plan.add_input("--geometry", o->geometry.file);
    plan.add("--json", o->json);
    plan.add("--csv", o->csv);
    const std::pair<const std::string*, PlotFormat> plots[] = {
        {&o->svg, PlotFormat::Svg}, {&o->png, PlotFormat::Png}, {&o->pdf, PlotFormat::Pdf}};
    for (const auto& [path, format] : plots) plan.add_plot(fmt::format("--{}", plot_extension(format).substr(1)), *path, format);
    plan.check();  // every destination writable, none twice, before the work
    const Diagram d = compute(*o);
    // Everything is computed; render plots first (they can fail), then text.
    bool stdout_taken = is_standard_output(o->json) || is_standard_output(o->csv);
    for (const auto& [path, format] : plots)
      if (!path->empty()) plot(d, *path, format), stdout_taken |= is_standard_output(*path);
    if (!o->csv.empty()) write_output(o->csv, to_csv(d));
    if (!o->json.empty()) write_output(o->json, to_json(d).dump(2) + "\n");
    if (!stdout_taken) std::cout << summary(d);
  });
}
DUALPEG_COMMAND(add_diagram);

}  // namespace
}  // namespace dualpeg::cli
