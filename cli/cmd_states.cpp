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
#include "dualpeg/io/json.hpp"
#include "dualpeg/io/states_run.hpp"
#include "dualpeg/state_wedging.hpp"
#include "dualpeg/states.hpp"
#include "support/command.hpp"
#include "support/options.hpp"
#include "support/output.hpp"
#include "support/plot.hpp"
#include "support/progress.hpp"

namespace dualpeg::cli {
namespace {

struct StatesOptions {
  GeometryOptions geometry;
  std::string parts;  // --parts FILE: any number of pegs (row.hpp)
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

// Where pegs at the --tilt get stuck (the pair's forming_state or a row's).
std::string forming_text(double tilt, bool exists, double l, double x0, const std::string& name,
                         const StateWedging& w, const std::string& reason) {
  if (!exists) return fmt::format("  pegs at tilt {}: {}\n", tilt, reason);
  return fmt::format("  pegs at tilt {} get stuck at depth {:.6g} (x0 = {:.6g}): {}; wedging {}\n", tilt, l, x0,
                     name, wedging_text(w));
}

double parse_positive(const std::string& text, const char* what) {
  const double v = parse_number(text, what);
  if (!(v > 0)) throw InputError(fmt::format("{} must be > 0 (got '{}')", what, text));
  return v;
}

// The sweep's depth range from --depth-range A:B.
std::pair<double, double> parse_depth_range(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos)
    throw InputError(fmt::format("--depth-range must be A:B (got '{}')", text));
  const double lo = parse_positive(text.substr(0, colon), "--depth-range A");
  const double hi = parse_positive(text.substr(colon + 1), "--depth-range B");
  if (!(hi > lo)) throw InputError(fmt::format("--depth-range needs A < B (got '{}')", text));
  return {lo, hi};
}

// The parts with their holes; the depth stands in for the geometry's l.
PartsSpec parts_of(const StatesOptions& o, double depth) {
  PartsSpec parts = resolve_parts(o.geometry, Mode::TwoPointOuter, depth);
  if (!parts.holes)
    throw InputError(
        "states needs the holes: give --D (or --R1 and --R2), or D (or R1, R2) in the geometry "
        "file");
  return parts;
}

std::string csv_header() {
  return "depth,tilt,theta_max,offset,active,mode,name,limit,wedging_possible\n";
}

// A row's CSV line: the same columns, the general site names.
std::string row_csv_row(double depth, const RowTiltState& t) {
  return fmt::format("{:.12g},{},{:.12g},{:.12g},{},{},\"{}\",{},{}\n", depth, tilt_sign(t.largest.tilt),
                     t.largest.theta, t.largest.x0, site_names(t.largest.active, ";"),
                     t.state.mode ? mode_name(*t.state.mode) : "", t.name, tilt_limit_name(t.largest.limit),
                     t.wedging.result.possible ? "true" : "false");
}

std::string csv_rows(const DepthResult& d) {
  std::string s;
  for (const auto& t : d.tilts)
    s += fmt::format("{:.12g},{},{:.12g},{:.12g},{},{},\"{}\",{},{}\n", d.depth,
                     tilt_sign(t.largest.tilt), t.largest.theta, t.largest.x0,
                     site_names(t.largest.active, ";"), t.state.mode ? mode_name(*t.state.mode) : "",
                     t.state.name, tilt_limit_name(t.largest.limit),
                     t.wedging.result.possible ? "true" : "false");
  return s;
}

std::string parts_line(const Geometry& g, const Holes& h) {
  return fmt::format(
      "parts: mu={} r1={} r2={} sp={} | holes R1={} R2={} sh={}  (c1={:.6g}, c2={:.6g})\n", g.friction.mu,
      g.r1, g.r2, g.sp, h.R1, h.R2, g.sh, clearance_left(g, h), clearance_right(g, h));
}

std::string summary(const StatesResult& r) {
  std::string s = parts_line(r.g, r.h);
  const auto tilt_line = [](const TiltResult& t) {
    return fmt::format("  tilt {}: theta_max = {:.6g} rad at x0 = {:.6g}: {}\n"
                       "          wedging {}\n",
                       tilt_sign(t.largest.tilt), t.largest.theta, t.largest.x0, t.state.name,
                       wedging_text(t.wedging));
  };
  s += fmt::format("depth {}:\n", r.at.depth);
  for (const auto& t : r.at.tilts) s += tilt_line(t);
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
    s += forming_text(r.tilt, f.depth.exists, f.depth.l, f.depth.x0, f.state.name, f.wedging, f.depth.reason);
  }
  for (const auto& per_tilt : r.onsets)
    for (const auto& on : per_tilt)
      s += on.found ? fmt::format("  tilt {}: {} can wedge for |theta| > {:.6g} rad (small angle "
                                  "{:.6g}), where it forms at depth {:.6g}{}\n",
                                  on.theta_small_angle >= 0 ? '+' : '-', on.name,
                                  std::abs(on.theta_exact), std::abs(on.theta_small_angle),
                                  on.depth_at_onset,
                                  on.forms_first ? "" : " (another state forms first there)")
                    : fmt::format("  tilt {}: {} cannot wedge with both pegs in their holes\n",
                                  on.theta_small_angle >= 0 ? '+' : '-', on.name);
  return s;
}

// What the sweep's summary and map take of a depth's tilt, for two pegs or a row.
struct TiltView {
  double theta = 0;
  const std::string* name = nullptr;
  std::optional<Mode> mode;
  bool wedges = false;
};
std::array<TiltView, 2> views(const DepthResult& d) {
  std::array<TiltView, 2> v;
  for (std::size_t ti = 0; ti < 2; ++ti) {
    const TiltResult& t = d.tilts[ti];
    v[ti] = {t.largest.theta, &t.state.name, t.state.mode, t.wedging.result.possible};
  }
  return v;
}
std::array<TiltView, 2> views(const RowDepthStates& d) {
  std::array<TiltView, 2> v;
  for (std::size_t ti = 0; ti < 2; ++ti) {
    const RowTiltState& t = d.tilts[ti];
    v[ti] = {t.largest.theta, &t.name, t.state.mode, t.wedging.result.possible};
  }
  return v;
}

// The sweep's summary, one line per run of equal states (name and wedging),
// built as the depths come; tilt "+" lines first.
class RunSummary {
 public:
  void add(double depth, const std::array<TiltView, 2>& tilts) {
    for (std::size_t ti = 0; ti < 2; ++ti) {
      Run& run = runs_[ti];
      const TiltView& t = tilts[ti];
      if (run.open && (*t.name != run.name || t.wedges != run.wedges)) close(ti);
      if (!run.open) run = {true, depth, depth, *t.name, t.wedges};
      run.last = depth;
    }
  }
  std::string text() {
    for (std::size_t ti = 0; ti < 2; ++ti)
      if (runs_[ti].open) close(ti);
    return lines_[0] + lines_[1];
  }

 private:
  struct Run {
    bool open = false;
    double first = 0, last = 0;
    std::string name;
    bool wedges = false;
  };
  void close(std::size_t ti) {
    const Run& run = runs_[ti];
    lines_[ti] += fmt::format("  tilt {}: depth {:.6g} ... {:.6g}: {}{}\n", ti == 0 ? '+' : '-',
                              run.first, run.last, run.name, run.wedges ? "; can wedge" : "");
    runs_[ti].open = false;
  }
  std::array<Run, 2> runs_;
  std::array<std::string, 2> lines_;
};

// What the mode map draws of each depth and tilt (kept only when a map is asked
// for: a few bytes a depth instead of the whole states).
struct MapPoint {
  double depth = 0, theta = 0;
  std::size_t state = 0;  // index into ModeMap::names
  std::optional<Mode> mode;
  bool wedges = false;
};
struct ModeMap {
  std::vector<std::string> names;
  std::map<std::string, std::size_t> index;
  std::array<std::vector<MapPoint>, 2> points;  // per tilt
  void add(double depth, const std::array<TiltView, 2>& tilts) {
    for (std::size_t ti = 0; ti < 2; ++ti) {
      const TiltView& t = tilts[ti];
      const auto [it, fresh] = index.try_emplace(*t.name, names.size());
      if (fresh) names.push_back(*t.name);
      points[ti].push_back({depth, t.theta, it->second, t.mode, t.wedges});
    }
  }
};

// The mode map: |theta_max| (mrad) against depth, one colour per state, the
// depths where the state can wedge shaded, tilt "-" drawn below the axis.
void plot_map(const ModeMap& m, const std::string& parts, double lo, double hi,
              const std::string& path, PlotFormat format) {
  Plot p("Largest tilt and contact state: " + parts);
  p.set_axis_labels("depth l", "largest tilt θ (mrad; tilt − below the axis)");
  static const char* palette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                  "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};
  std::map<std::string, int> colour_of;
  double ymax = 0;
  for (const auto& per_tilt : m.points)
    for (const auto& pt : per_tilt) ymax = std::max(ymax, 1e3 * std::abs(pt.theta));
  ymax = ymax > 0 ? 1.1 * ymax : 1;
  p.set_range(lo, hi, -ymax, ymax);
  bool wedging_titled = false;  // the legend names the shaded zone once
  for (int ti = 0; ti < 2; ++ti) {
    const auto& pts_of = m.points[static_cast<std::size_t>(ti)];
    const std::size_t n = pts_of.size();
    // Wedging zone: the area under the curve where the state can wedge.
    for (std::size_t start = 0; start < n;) {
      std::size_t end = start;
      while (end < n && pts_of[end].wedges == pts_of[start].wedges) ++end;
      if (pts_of[start].wedges) {
        std::vector<Eigen::Vector2d> poly;
        for (std::size_t i = start; i < end; ++i)
          poly.emplace_back(pts_of[i].depth, 1e3 * pts_of[i].theta);
        poly.emplace_back(pts_of[end - 1].depth, 0.0);
        poly.emplace_back(pts_of[start].depth, 0.0);
        p.polygon(poly, wedging_titled ? "" : "wedging possible", "fc rgb '#f4c7c3' fs solid 0.6 noborder");
        wedging_titled = true;
      }
      start = end;
    }
    // The curve in runs of one state.
    for (std::size_t start = 0; start < n;) {
      std::size_t end = start;
      while (end < n && pts_of[end].state == pts_of[start].state) ++end;
      const std::string& name = m.names[pts_of[start].state];
      const bool first = !colour_of.contains(name);
      if (first) colour_of[name] = static_cast<int>(colour_of.size());
      std::vector<Eigen::Vector2d> pts;
      for (std::size_t i = start; i < std::min(end + 1, n); ++i)
        pts.emplace_back(pts_of[i].depth, 1e3 * pts_of[i].theta);
      p.curve(pts, first ? name : "",
              fmt::format("lw 2.6 lc rgb '{}'", palette[colour_of[name] % 10]));
      if (pts_of[start].mode) {
        const std::size_t mid = (start + end) / 2;
        p.label(pts_of[mid].depth, 1e3 * pts_of[mid].theta * (ti == 0 ? 1.04 : 0.96),
                std::string(mode_name(*pts_of[start].mode)));
      }
      start = end;
    }
  }
  p.render(path, format);
}

void check_depth_and_tilt(const StatesOptions& o) {
  if (!(*o.depth > 0)) throw InputError(fmt::format("--depth must be > 0 (got {})", *o.depth));
  if (o.tilt && !(std::abs(*o.tilt) < std::numbers::pi / 2))
    throw InputError(fmt::format("--tilt must satisfy |THETA| < pi/2 (got {})", *o.tilt));
}

// `dualpeg states --depth`: computed, then written.
void run_at_depth(const StatesOptions& o) {
  check_depth_and_tilt(o);
  const PartsSpec parts = parts_of(o, *o.depth);
  const StatesResult r = states_at(parts.g, *parts.holes, *o.depth, o.tilt);
  if (!o.csv.empty()) write_output(o.csv, csv_header() + csv_rows(r.at));
  if (!o.json.empty()) write_output(o.json, states_json(r).dump(2) + "\n");
  if (!is_standard_output(o.json) && !is_standard_output(o.csv)) std::cout << summary(r);
}

// `dualpeg states --depth-range`: streamed. Each depth goes to the JSON and
// CSV as it is computed and is then dropped (the map keeps a few numbers of
// it), so memory does not grow with --samples; the files appear only once all
// is written (output.hpp), and Ctrl-C leaves none behind (the signal guard).
template <class Source>
void stream_sweep(const StatesOptions& o, const Source& src, double lo, double hi) {
  std::optional<OutputFile> json, csv;
  if (!o.json.empty()) json.emplace(o.json), json->write(src.json_head(lo, hi));
  if (!o.csv.empty()) csv.emplace(o.csv), csv->write(csv_header());
  const bool draw = !o.svg.empty() || !o.png.empty();
  RunSummary runs;
  ModeMap map;
  const auto progress = progress_bar();
  const auto total = static_cast<std::uint64_t>(o.samples);
  const std::uint64_t every = std::max<std::uint64_t>(1, total / 200);
  std::uint64_t done = 0;
  src.sweep(lo, hi, o.samples, [&](const auto& d) {
    if (json) json->write(src.json_sample(d, done == 0));
    if (csv) csv->write(src.csv(d));
    runs.add(d.depth, views(d));
    if (draw) map.add(d.depth, views(d));
    ++done;
    if (progress && (done % every == 0 || done == total)) progress(done, total);
  });
  if (!o.svg.empty()) plot_map(map, src.title(), lo, hi, o.svg, PlotFormat::Svg);
  if (!o.png.empty()) plot_map(map, src.title(), lo, hi, o.png, PlotFormat::Png);
  if (csv) csv->commit();
  if (json) json->write(std::string(kSweepJsonTail) + "\n"), json->commit();
  if (!is_standard_output(o.json) && !is_standard_output(o.csv)) std::cout << src.line() << runs.text();
}

// Two pegs given by the dual-peg options.
struct PairSource {
  Geometry g;
  Holes h;
  std::string json_head(double lo, double hi) const { return sweep_json_head(g, h, lo, hi); }
  std::string json_sample(const DepthResult& d, bool first) const { return sweep_json_sample(d, first); }
  std::string csv(const DepthResult& d) const { return csv_rows(d); }
  void sweep(double lo, double hi, int n, const std::function<void(const DepthResult&)>& each) const {
    sweep_depths(g, h, g.friction, lo, hi, n, each);
  }
  std::string title() const {
    return fmt::format("r_1 = {}, r_2 = {}, S_p = {}, R_1 = {}, R_2 = {}, S_h = {}, μ = {}", g.r1, g.r2,
                       g.sp, h.R1, h.R2, g.sh, g.friction.mu);
  }
  std::string line() const { return parts_line(g, h); }
};

void run_sweep(const StatesOptions& o) {
  const auto [lo, hi] = parse_depth_range(o.depth_range);
  const PartsSpec parts = parts_of(o, lo);
  stream_sweep(o, PairSource{parts.g, *parts.holes}, lo, hi);
}

// ---- --parts: any number of pegs in a row (row.hpp) ----

std::string row_summary(const RowStatesResult& r) {
  std::string s = parts_summary(r.parts);
  s += fmt::format("depth {}:\n", r.at.depth);
  for (const auto& t : r.at.tilts)
    s += fmt::format("  tilt {}: theta_max = {:.6g} rad at x0 = {:.6g}: {}\n"
                     "          wedging {}\n",
                     tilt_sign(t.largest.tilt), t.largest.theta, t.largest.x0, t.name,
                     wedging_text(t.wedging));
  if (r.fit) {
    const RowFit& f = *r.fit;
    if (f.empty)
      s += fmt::format("  at tilt {}: no fit: {} and {} cross ({:.10g} > {:.10g})\n", r.tilt,
                       site_name(f.lo_site), site_name(f.hi_site), f.lo, f.hi);
    else
      s += fmt::format("  at tilt {}: fits for {:.10g} <= x0 <= {:.10g} (touching {} | {}){}\n", r.tilt,
                       f.lo, f.hi, site_names(f.at_lo), site_names(f.at_hi),
                       f.in_hole ? "" : "; a tip corner is above the mouths' plane");
  }
  if (r.forming) {
    const RowFormingState& f = *r.forming;
    s += forming_text(r.tilt, f.depth.exists, f.depth.l, f.depth.x0, f.name, f.wedging, f.depth.reason);
  }
  return s;
}

// "μ = 0.2, 3 pegs: r = 3, 2.5, 2 at x = -12, 0, 9; R = 3.02, 2.53, 2.03 at x = -12, 0.01, 9".
std::string row_parts_title(const PartsFile& p) {
  const auto list = [](const auto& items, auto value) {
    std::string s;
    for (const auto& it : items) s += fmt::format("{}{}", s.empty() ? "" : ", ", value(it));
    return s;
  };
  return fmt::format("μ = {}, {} peg{}: r = {} at x = {}; R = {} at x = {}", p.friction.mu, p.row.size(),
                     p.row.size() == 1 ? "" : "s", list(p.row.pegs, [](const RowPeg& g) { return g.r; }),
                     list(p.row.pegs, [](const RowPeg& g) { return g.x; }),
                     list(p.row.holes, [](const RowHole& h) { return h.R; }),
                     list(p.row.holes, [](const RowHole& h) { return h.x; }));
}

// Any number of pegs from --parts.
struct RowSource {
  PartsFile parts;
  std::string json_head(double lo, double hi) const { return row_sweep_json_head(parts, lo, hi); }
  std::string json_sample(const RowDepthStates& d, bool first) const { return row_sweep_json_sample(d, first); }
  std::string csv(const RowDepthStates& d) const {
    std::string s;
    for (const auto& t : d.tilts) s += row_csv_row(d.depth, t);
    return s;
  }
  void sweep(double lo, double hi, int n, const std::function<void(const RowDepthStates&)>& each) const {
    sweep_depths(parts.row, parts.friction, lo, hi, n, each);
  }
  std::string title() const { return row_parts_title(parts); }
  std::string line() const { return parts_summary(parts); }
};

void run_row_at_depth(const StatesOptions& o, const PartsFile& parts) {
  const RowStatesResult r = row_states_at(parts, *o.depth, o.tilt);
  if (!o.csv.empty()) write_output(o.csv, csv_header() + RowSource{parts}.csv(r.at));
  if (!o.json.empty()) write_output(o.json, row_states_json(r).dump(2) + "\n");
  if (!is_standard_output(o.json) && !is_standard_output(o.csv)) std::cout << row_summary(r);
}

void add_states(CLI::App& app) {
  auto o = std::make_shared<StatesOptions>();
  auto* cmd = app.add_subcommand(
      "states", "which contact state the pegs reach in their holes, and can it wedge");
  add_geometry_options(*cmd, o->geometry);
  add_parts_option(*cmd, o->parts);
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
         [o](const std::string& s) {
           o->samples = static_cast<int>(parse_samples(s, "--samples", kMinSweepSamples, kMaxSweepSamples));
         },
         fmt::format("number of depths of the sweep, {} to {} (default 200)", kMinSweepSamples,
                     kMaxSweepSamples))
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
    plan.add_input("--parts", o->parts);
    plan.add("--json", o->json);
    plan.add("--csv", o->csv);
    plan.add_plot("--svg", o->svg, PlotFormat::Svg);
    plan.add_plot("--png", o->png, PlotFormat::Png);
    plan.check();
    if (o->geometry.l)
      throw InputError("states takes the depth from --depth or --depth-range, not --l");
    if (o->depth && !o->depth_range.empty())
      throw InputError("give either --depth or --depth-range, not both");
    if (!o->depth && o->depth_range.empty()) throw InputError("give --depth L or --depth-range A:B");
    if (o->tilt && !o->depth) throw InputError("--tilt needs --depth (not --depth-range)");
    if (!o->parts.empty()) {
      const PartsFile parts = resolve_row(o->parts, o->geometry);
      if (o->depth) check_depth_and_tilt(*o), run_row_at_depth(*o, parts);
      else {
        const auto [lo, hi] = parse_depth_range(o->depth_range);
        stream_sweep(*o, RowSource{parts}, lo, hi);
      }
      return;
    }
    if (o->depth) run_at_depth(*o);
    else run_sweep(*o);
  });
}
DUALPEG_COMMAND(add_states);

}  // namespace
}  // namespace dualpeg::cli
