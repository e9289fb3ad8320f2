// dualpeg diagram — the jamming diagram of one contact mode: both tilts'
// sliding lines from the equilibrium model, the paper's printed line beside
// them with its deviation, and the slide region (figures 4, 6, 8, 10, 12).
//
// With --parts FILE --depth L instead (any number of pegs, row_diagram.hpp):
// the diagram of the state the row reaches at L for --tilt-sign, its lines
// from the same equilibrium model over the state's sites (the other tilt's over
// the mirrored sites), the region and the wedging of the exact contacts.
#include <cmath>
#include <fmt/format.h>
#include <iostream>

#include "dualpeg/diagram.hpp"
#include "dualpeg/errors.hpp"
#include "dualpeg/io/json.hpp"
#include "dualpeg/io/states_run.hpp"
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
  std::string parts;
  std::optional<double> depth;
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

// The lines' end points at X = ±1/μ and the region's vertices.
std::string to_csv(const SlidingLine& plus, const SlidingLine& minus, const Region& region, double mu) {
  std::string s = "series,x,y\n";
  const double xl = 1.0 / mu;
  for (auto [name, line] : {std::pair{"line+", plus}, std::pair{"line-", minus}}) {
    if (line.vertical) continue;
    for (double X : {-xl, xl}) s += fmt::format("{},{},{}\n", name, X, line.at(X));
  }
  for (const auto& v : region.vertices) s += fmt::format("region,{},{}\n", v.x(), v.y());
  return s;
}

std::string to_csv(const Diagram& d) { return to_csv(d.plus, d.minus, d.region, d.g.friction.mu); }

// "  tilt +: Y = m X +c   for a <= X <= b" (or "X = x"); `sites` after the sign when given.
std::string line_text(Tilt t, const SlidingLine& line, const std::string& sites = "") {
  const std::string head = sites.empty() ? fmt::format("  tilt {}", tilt_sign(t))
                                         : fmt::format("  tilt {} ({})", tilt_sign(t), sites);
  if (line.vertical) return fmt::format("{}: X = {:.10g}\n", head, line.x);
  return fmt::format("{}: Y = {:.10g} X {:+.10g}   for {:.6g} <= X <= {:.6g}\n", head, line.slope,
                     line.intercept, line.x_min, line.x_max);
}

std::string region_text(const Region& region, double mu) {
  if (!region.bounded) return fmt::format("  slide region: the strip |X| <= {:.6g} (unbounded in Y)\n", 1 / mu);
  if (region.empty()) return "  slide region: empty (every wrench jams)\n";
  return fmt::format("  slide region: {} vertices, area {:.6g}\n", region.vertices.size(), region.area);
}

std::string summary(const Diagram& d) {
  std::string s = fmt::format("{} contact (paper §{}, eq. {})\n", mode_name(d.mode),
                              mode_section(d.mode), mode_equation(d.mode));
  s += fmt::format("  geometry: mu={} l={} r1={} r2={} sp={} sh={}  (r={}, lambda={:.6g})\n",
                   d.g.friction.mu, d.g.l, d.g.r1, d.g.r2, d.g.sp, d.g.sh, d.g.r(), d.g.lambda());
  if (mode_uses_k(d.mode))
    s += fmt::format("  ratios: k={}{}\n", d.kq.k, mode_uses_q(d.mode) ? fmt::format(" q={}", d.kq.q) : "");
  s += line_text(Tilt::Plus, d.plus) + line_text(Tilt::Minus, d.minus);
  s += fmt::format("  paper eq. ({}): max |deviation| = {:.3g}\n", mode_equation(d.mode),
                   d.paper_deviation);
  s += region_text(d.region, d.g.friction.mu);
  if (d.holes) s += fmt::format("  {}\n", d.state_text);
  s += fmt::format("  {} ({})\n", wedging_words(d.wedging, false), d.wedging.reason());
  return s;
}

// What a plot draws: both lines, the region, X = ±1/μ; lambda = l/(2 r μ) sets
// the height for vertical lines.
struct PlotInput {
  std::string title;
  SlidingLine plus, minus;
  Region region;
  double mu = 0, lambda = 0;
};

void plot(const PlotInput& d, const std::string& path, PlotFormat format) {
  const double xl = 1.0 / d.mu;
  Plot p(d.title);
  p.set_axis_labels("F_x / F_z", "M / (r F_z)");
  double ymax = 1;
  for (const auto& line : {d.plus, d.minus})
    if (!line.vertical)
      ymax = std::max({ymax, std::abs(line.at(-xl)), std::abs(line.at(xl))});
  if (d.plus.vertical) ymax = 2 * d.lambda + 2;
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

PlotInput plot_input(const Diagram& d) {
  std::string title = fmt::format("{} contact, eq. ({}): μ = {}, l = {}, r_1 = {}, r_2 = {}, S_p = {}",
                                  mode_title(d.mode), mode_equation(d.mode), d.g.friction.mu, d.g.l, d.g.r1,
                                  d.g.r2, d.g.sp);
  if (mode_uses_k(d.mode)) title += fmt::format(", k = {}", d.kq.k);
  if (mode_uses_q(d.mode)) title += fmt::format(", q = {}", d.kq.q);
  return {title, d.plus, d.minus, d.region, d.g.friction.mu, d.g.lambda()};
}

// --- --parts: a row's state (row_diagram.hpp) ---

std::string sites_of_line(const ResolvedRow& r, Tilt t) {
  return site_names(t == Tilt::Plus ? r.diagram.sites_plus : r.diagram.sites_minus);
}

nlohmann::json row_json(const ResolvedRow& r) {
  const RowStateDiagram& d = r.diagram;
  nlohmann::json j;
  j["parts"] = row_parts_json(r.parts);
  j["depth"] = r.depth;
  j["tilt"] = std::string(1, tilt_sign(r.tilt));
  j["state"] = r.state_text;
  j["mode"] = d.mode ? nlohmann::json(mode_name(*d.mode)) : nlohmann::json(nullptr);
  if (d.mode) {
    j["section"] = mode_section(*d.mode);
    j["ratios"] = ratios_json(r.kq);
  }
  j["r"] = d.r;
  nlohmann::json lines = nlohmann::json::array();
  for (auto [t, line, sites] : {std::tuple{Tilt::Plus, d.plus, d.sites_plus}, std::tuple{Tilt::Minus, d.minus, d.sites_minus}}) {
    nlohmann::json l = line_json(line, t);
    l["sites"] = row_sites_json(sites);
    lines.push_back(std::move(l));
  }
  j["lines"] = lines;
  j["region"] = region_json(d.region);
  j["other_tilt_state"] = r.other_tilt().name;
  j["other_tilt_drawn"] = r.other_tilt_drawn();
  j["wedging"] = wedging_json(r.exact_wedging);
  j["wedging"]["contacts"] = "exact";
  return j;
}

std::string row_summary(const ResolvedRow& r) {
  const RowStateDiagram& d = r.diagram;
  std::string s = parts_summary(r.parts);
  s += fmt::format("{}\n", r.state_text);
  if (d.mode && mode_uses_k(*d.mode))
    s += fmt::format("  ratios: k={}{}\n", r.kq.k, mode_uses_q(*d.mode) ? fmt::format(" q={}", r.kq.q) : "");
  s += fmt::format("  M normalised by r = {:.6g} (the pegs' mean radius), at P's origin\n", d.r);
  s += line_text(Tilt::Plus, d.plus, sites_of_line(r, Tilt::Plus));
  s += line_text(Tilt::Minus, d.minus, sites_of_line(r, Tilt::Minus));
  s += region_text(d.region, r.parts.friction.mu);
  if (!r.other_tilt_drawn()) {
    const char other = tilt_sign(r.tilt == Tilt::Plus ? Tilt::Minus : Tilt::Plus);
    s += fmt::format("  note: tilt {}'s line is the mirror image's; at this depth tilt {} reaches {} "
                     "(--tilt-sign {} draws its diagram)\n",
                     other, other, r.other_tilt().name, other);
  }
  s += fmt::format("  {} ({})\n", wedging_words(r.exact_wedging, false), r.exact_wedging.reason());
  return s;
}

PlotInput plot_input(const ResolvedRow& r) {
  const RowStateDiagram& d = r.diagram;
  const double mu = r.parts.friction.mu;
  std::string title = fmt::format("{} peg{} at depth {}, tilt {}: {}", r.parts.row.size(),
                                  r.parts.row.size() == 1 ? "" : "s", r.depth,
                                  tilt_sign(r.tilt), site_names(r.tilt == Tilt::Plus ? d.sites_plus : d.sites_minus));
  if (d.mode && mode_uses_k(*d.mode)) title += fmt::format(", k = {}", r.kq.k);
  if (d.mode && mode_uses_q(*d.mode)) title += fmt::format(", q = {}", r.kq.q);
  return {title, d.plus, d.minus, d.region, mu, r.depth / (2 * d.r * mu)};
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
  add_parts_options(*cmd, o->parts, o->depth);
  cmd->callback([o] {
    OutputPlan plan;
    plan.add_input("--geometry", o->geometry.file);
    plan.add_input("--parts", o->parts);
    plan.add("--json", o->json);
    plan.add("--csv", o->csv);
    const std::pair<const std::string*, PlotFormat> plots[] = {
        {&o->svg, PlotFormat::Svg}, {&o->png, PlotFormat::Png}, {&o->pdf, PlotFormat::Pdf}};
    for (const auto& [path, format] : plots) plan.add_plot(fmt::format("--{}", plot_extension(format).substr(1)), *path, format);
    plan.check();  // every destination writable, none twice, before the work
    const auto emit = [&](const PlotInput& drawn, const std::string& csv, const auto& json, const std::string& text) {
      // Everything is computed; render plots first (they can fail), then text.
      bool stdout_taken = is_standard_output(o->json) || is_standard_output(o->csv);
      for (const auto& [path, format] : plots)
        if (!path->empty()) plot(drawn, *path, format), stdout_taken |= is_standard_output(*path);
      if (!o->csv.empty()) write_output(o->csv, csv);
      if (!o->json.empty()) write_output(o->json, json().dump(2) + "\n");
      if (!stdout_taken) std::cout << text;
    };
    if (!o->parts.empty()) {
      const ResolvedRow r = resolve_row_state(o->mode, o->parts, o->geometry, o->depth, o->ratios);
      const RowStateDiagram& d = r.diagram;
      return emit(plot_input(r), to_csv(d.plus, d.minus, d.region, r.parts.friction.mu), [&] { return row_json(r); },
                  row_summary(r));
    }
    if (o->depth) throw InputError("--depth goes with --parts (the dual-peg options take the depth from --l)");
    const Diagram d = compute(*o);
    emit(plot_input(d), to_csv(d), [&] { return to_json(d); }, summary(d));
  });
}
DUALPEG_COMMAND(add_diagram);

}  // namespace
}  // namespace dualpeg::cli
