// dualpeg states — which contact state the parts reach, and can it wedge.
//
// For real parts (pegs and holes, parts.hpp) at a depth: per tilt sign the
// largest tilt at which the pair fits, the offset there, the touching sites,
// the paper's mode they form (or a name from the sites), its sliding line and
// whether it can wedge (states.hpp, state_wedging.hpp). --tilt adds the fit
// interval at that tilt; --depth-range A:B --samples N sweeps the depth and can
// draw the mode map (largest tilt against depth, coloured by state, wedging
// zone shaded).
#include <fmt/format.h>
#include <iostream>
#include <map>

#include <numbers>

#include "dualpeg/errors.hpp"
#include "dualpeg/state_wedging.hpp"
#include "dualpeg/states.hpp"
#include "support/command.hpp"
#include "support/json.hpp"
#include "support/options.hpp"
#include "support/output.hpp"
#include "support/plot.hpp"
#include "states_run.hpp"

namespace dualpeg::cli {
namespace {

struct StatesOptions {
  GeometryOptions geometry;
  std::optional<double> depth, tilt;
  std::string depth_range;
  int samples = 200;
  std::string json, csv, svg, png;
};

std::string wedging_text(const StateWedging& w) {
  if (w.result.possible)
    return "possible: a self-balanced set of contact forces exists (no applied wrench frees it)";
  return w.result.reason.empty() ? "not possible" : "not possible (" + w.result.reason + ")";
}

double parse_positive(const std::string& text, const char* what) {
  const double v = parse_number(text, what);
  if (!(v > 0)) throw InputError(fmt::format("{} must be > 0 (got '{}')", what, text));
  return v;
}

StatesResult compute(StatesOptions o) {
  if (o.geometry.l)
    throw InputError("states takes the depth from --depth or --depth-range, not --l");
  if (o.depth && !o.depth_range.empty())
    throw InputError("give either --depth or --depth-range, not both");
  if (!o.depth && o.depth_range.empty()) throw InputError("give --depth L or --depth-range A:B");
  if (o.tilt && !o.depth) throw InputError("--tilt needs --depth (not --depth-range)");
  StatesResult res;
  double first_depth = 0;
  if (o.depth) {
    if (!(*o.depth > 0)) throw InputError(fmt::format("--depth must be > 0 (got {})", *o.depth));
    first_depth = *o.depth;
  } else {
    const auto colon = o.depth_range.find(':');
    if (colon == std::string::npos)
      throw InputError(fmt::format("--depth-range must be A:B (got '{}')", o.depth_range));
    res.range = true;
    res.range_lo = parse_positive(o.depth_range.substr(0, colon), "--depth-range A");
    res.range_hi = parse_positive(o.depth_range.substr(colon + 1), "--depth-range B");
    if (!(res.range_hi > res.range_lo))
      throw InputError(fmt::format("--depth-range needs A < B (got '{}')", o.depth_range));
    if (o.samples < 2 || o.samples > 10'000'000)
      throw InputError(fmt::format("--samples must be 2 ... 10000000 (got {})", o.samples));
    first_depth = res.range_lo;
  }
  if (o.tilt) {
    if (!(std::abs(*o.tilt) < std::numbers::pi / 2))
      throw InputError(fmt::format("--tilt must satisfy |THETA| < pi/2 (got {})", *o.tilt));
    res.tilt = *o.tilt;
  }
  // The depth stands in for the geometry's l.
  const PartsSpec parts = resolve_parts(o.geometry, Mode::TwoPointOuter, first_depth);
  if (!parts.holes)
    throw InputError(
        "states needs the holes: give --D (or --R1 and --R2), or D (or R1, R2) in the geometry "
        "file");
  return res.range ? states_over(parts.g, *parts.holes, res.range_lo, res.range_hi, o.samples)
                   : states_at(parts.g, *parts.holes, first_depth, o.tilt);
}

std::string to_csv(const StatesResult& r) {
  std::string s = "depth,tilt,theta_max,offset,active,mode,name,limit,wedging_possible\n";
  for (const auto& d : r.depths)
    for (const auto& t : d.tilts)
      s += fmt::format("{:.12g},{},{:.12g},{:.12g},{},{},\"{}\",{},{}\n", d.depth,
                       tilt_sign(t.largest.tilt), t.largest.theta, t.largest.x0,
                       site_names(t.largest.active, ";"),
                       t.state.mode ? mode_name(*t.state.mode) : "", t.state.name,
                       tilt_limit_name(t.largest.limit), t.wedging.result.possible ? "true" : "false");
  return s;
}

std::string summary(const StatesResult& r) {
  std::string s = fmt::format(
      "parts: mu={} r1={} r2={} sp={} | holes R1={} R2={} sh={}  (c1={:.6g}, c2={:.6g})\n", r.g.mu,
      r.g.r1, r.g.r2, r.g.sp, r.h.R1, r.h.R2, r.g.sh, clearance_left(r.g, r.h),
      clearance_right(r.g, r.h));
  const auto tilt_line = [](const TiltResult& t) {
    return fmt::format("  tilt {}: theta_max = {:.6g} rad at x0 = {:.6g}: {}\n"
                       "          wedging {}\n",
                       tilt_sign(t.largest.tilt), t.largest.theta, t.largest.x0, t.state.name,
                       wedging_text(t.wedging));
  };
  if (!r.range) {
    s += fmt::format("depth {}:\n", r.depths[0].depth);
    for (const auto& t : r.depths[0].tilts) s += tilt_line(t);
    if (r.fit) {
      const FitInterval& f = *r.fit;
      if (f.empty)
        s += fmt::format("  at tilt {}: no fit: {}\n", r.tilt, f.reason);
      else
        s += fmt::format("  at tilt {}: fits for {:.10g} <= x0 <= {:.10g} (touching {} | {}){}\n",
                         r.tilt, f.lo, f.hi, site_names(f.at_lo), site_names(f.at_hi),
                         f.in_hole ? "" : "; " + f.reason);
    }
    if (r.forming) {
      const FormingState& f = *r.forming;
      if (f.depth.exists)
        s += fmt::format("  pegs at tilt {} get stuck at depth {:.6g} (x0 = {:.6g}): {}; wedging {}\n",
                         r.tilt, f.depth.l, f.depth.x0, f.state.name, wedging_text(f.wedging));
      else
        s += fmt::format("  pegs at tilt {}: {}\n", r.tilt, f.depth.reason);
    }
    for (const auto& per_tilt : r.onsets)
      for (const auto& on : per_tilt)
        s += on.found ? fmt::format("  tilt {}: {} can wedge for |theta| > {:.6g} rad (small angle "
                                    "{:.6g}), where it forms at depth {:.6g}{}\n",
                                    on.theta_small_angle >= 0 ? '+' : '-', on.name,
                                    std::abs(on.theta_exact),
                                    std::abs(on.theta_small_angle), on.depth_at_onset,
                                    on.forms_first ? "" : " (another state forms first there)")
                      : fmt::format("  tilt {}: {} cannot wedge with both pegs in their holes\n",
                                    on.theta_small_angle >= 0 ? '+' : '-', on.name);
  } else {
    // One line per run of equal states.
    for (int ti = 0; ti < 2; ++ti) {
      std::size_t start = 0;
      for (std::size_t i = 1; i <= r.depths.size(); ++i) {
        const auto& a = r.depths[start].tilts[static_cast<std::size_t>(ti)];
        if (i < r.depths.size()) {
          const auto& b = r.depths[i].tilts[static_cast<std::size_t>(ti)];
          if (b.state.name == a.state.name && b.wedging.result.possible == a.wedging.result.possible) continue;
        }
        s += fmt::format("  tilt {}: depth {:.6g} ... {:.6g}: {}{}\n", ti == 0 ? '+' : '-',
                         r.depths[start].depth, r.depths[i - 1].depth, a.state.name,
                         a.wedging.result.possible ? "; can wedge" : "");
        start = i;
      }
    }
  }
  return s;
}

// The mode map: |theta_max| (mrad) against depth, one colour per state, the
// depths where the state can wedge shaded, tilt "-" drawn below the axis.
void plot_map(const StatesResult& r, const std::string& path, PlotFormat format) {
  Plot p(fmt::format("Largest tilt and contact state: r_1 = {}, r_2 = {}, S_p = {}, R_1 = {}, "
                     "R_2 = {}, S_h = {}, μ = {}",
                     r.g.r1, r.g.r2, r.g.sp, r.h.R1, r.h.R2, r.g.sh, r.g.mu));
  p.set_axis_labels("depth l", "largest tilt θ (mrad; tilt − below the axis)");
  static const char* palette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                  "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};
  std::map<std::string, int> colour_of;
  double ymax = 0;
  for (const auto& d : r.depths)
    for (const auto& t : d.tilts) ymax = std::max(ymax, 1e3 * std::abs(t.largest.theta));
  ymax = ymax > 0 ? 1.1 * ymax : 1;
  p.set_range(r.range_lo, r.range_hi, -ymax, ymax);
  bool wedging_titled = false;  // the legend names the shaded zone once
  for (int ti = 0; ti < 2; ++ti) {
    const auto at = [&](std::size_t i) -> const TiltResult& {
      return r.depths[i].tilts[static_cast<std::size_t>(ti)];
    };
    // Wedging zone: the area under the curve where the state can wedge.
    for (std::size_t start = 0; start < r.depths.size();) {
      std::size_t end = start;
      while (end < r.depths.size() && at(end).wedging.result.possible == at(start).wedging.result.possible) ++end;
      if (at(start).wedging.result.possible) {
        std::vector<Eigen::Vector2d> poly;
        for (std::size_t i = start; i < end; ++i)
          poly.emplace_back(r.depths[i].depth, 1e3 * at(i).largest.theta);
        poly.emplace_back(r.depths[end - 1].depth, 0.0);
        poly.emplace_back(r.depths[start].depth, 0.0);
        p.polygon(poly, wedging_titled ? "" : "wedging possible", "fc rgb '#f4c7c3' fs solid 0.6 noborder");
        wedging_titled = true;
      }
      start = end;
    }
    // The curve in runs of one state.
    for (std::size_t start = 0; start < r.depths.size();) {
      std::size_t end = start;
      while (end < r.depths.size() && at(end).state.name == at(start).state.name) ++end;
      const std::string& name = at(start).state.name;
      const bool first = !colour_of.contains(name);
      if (first) colour_of[name] = static_cast<int>(colour_of.size());
      std::vector<Eigen::Vector2d> pts;
      for (std::size_t i = start; i < std::min(end + 1, r.depths.size()); ++i)
        pts.emplace_back(r.depths[i].depth, 1e3 * at(i).largest.theta);
      p.curve(pts, first ? name : "",
              fmt::format("lw 2.6 lc rgb '{}'", palette[colour_of[name] % 10]));
      if (at(start).state.mode) {
        const std::size_t mid = (start + end) / 2;
        p.label(r.depths[mid].depth, 1e3 * at(mid).largest.theta * (ti == 0 ? 1.04 : 0.96),
                std::string(mode_name(*at(start).state.mode)));
      }
      start = end;
    }
  }
  p.render(path, format);
}

void add_states(CLI::App& app) {
  auto o = std::make_shared<StatesOptions>();
  auto* cmd = app.add_subcommand(
      "states", "which contact state the pegs reach in their holes, and can it wedge");
  add_geometry_options(*cmd, o->geometry);
  cmd->add_option_function<std::string>(
         "--depth", [o](const std::string& s) { o->depth = parse_number(s, "--depth"); },
         "insertion depth of the tips' midpoint below the mouths (> 0; it stands in for a geometry file's l)")
      ->type_name("L");
  cmd->add_option_function<std::string>(
         "--tilt", [o](const std::string& s) { o->tilt = parse_number(s, "--tilt"); },
         "also the fit interval of offsets at this tilt (rad, |THETA| < pi/2)")
      ->type_name("THETA");
  cmd->add_option("--depth-range", o->depth_range, "sweep the depth from A to B")
      ->type_name("A:B");
  cmd->add_option_function<std::string>(
         "--samples",
         [o](const std::string& s) { o->samples = static_cast<int>(parse_samples(s, "--samples", 2, 10'000'000)); },
         "number of depths of the sweep, 2 to 10000000 (default 200)")
      ->type_name("N");
  cmd->add_option("--json", o->json, "write the result as JSON (- for stdout)")->type_name("FILE|-");
  cmd->add_option("--csv", o->csv, "one row per depth and tilt")->type_name("FILE|-");
  cmd->add_option("--svg", o->svg, "draw the mode map (needs --depth-range)")->type_name("FILE");
  cmd->add_option("--png", o->png, "draw the mode map (needs --depth-range)")->type_name("FILE");
  cmd->callback([o] {
    if ((!o->svg.empty() || !o->png.empty()) && o->depth_range.empty())
      throw InputError("--svg and --png draw the mode map: they need --depth-range A:B");
    OutputPlan plan;  // every destination checked before the work: no partial output
    plan.add_input("--geometry", o->geometry.file);
    plan.add("--json", o->json);
    plan.add("--csv", o->csv);
    plan.add_plot("--svg", o->svg, PlotFormat::Svg);
    plan.add_plot("--png", o->png, PlotFormat::Png);
    plan.check();
    const StatesResult r = compute(*o);
    if (!o->svg.empty()) plot_map(r, o->svg, PlotFormat::Svg);
    if (!o->png.empty()) plot_map(r, o->png, PlotFormat::Png);
    if (!o->csv.empty()) write_output(o->csv, to_csv(r));
    if (!o->json.empty()) write_output(o->json, states_json(r).dump(2) + "\n");
    if (!is_standard_output(o->json) && !is_standard_output(o->csv)) std::cout << summary(r);
  });
}
DUALPEG_COMMAND(add_states);

}  // namespace
}  // namespace dualpeg::cli
