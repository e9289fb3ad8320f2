// dualpeg insert — quasi-static insertion through a compliant support
// (insertion.hpp, Whitney 1982 carried to dual pegs): the pose, state and
// forces at every depth step, where it jams or wedges, and two figures. With
// --parts FILE: any number of pegs (row.hpp), each hole with its own chamfer.
#include <cmath>
#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <map>
#include <numbers>
#include <optional>

#include "dualpeg/errors.hpp"
#include "dualpeg/insertion.hpp"
#include "dualpeg/io/insertion_json.hpp"
#include "dualpeg/io/json.hpp"
#include "dualpeg/io/parts_file.hpp"
#include "dualpeg/row_diagram.hpp"
#include "insertion_options.hpp"
#include "support/command.hpp"
#include "support/options.hpp"
#include "support/output.hpp"
#include "support/plot.hpp"

namespace dualpeg::cli {
namespace {

struct InsertOptions {
  GeometryOptions geometry;
  std::string chamfer = "0", compliance, error = "0,0", depth_max, steps = "200";
  std::string parts;        // --parts FILE (a row)
  bool chamfer_given = false;
  std::string json, csv, svg, png;
  std::string solver_name = "active-set";
  bool solver_name_given = false;
  bool ipopt_every_step = false;
  std::optional<int> ipopt_max_iterations;
  InsertionOptions solver;
};

// --solver and the flags that belong to one solver; a flag that would be
// ignored is refused, naming it.
InsertionOptions solver_from(const InsertOptions& o) {
  InsertionOptions opt = o.solver;
  opt.solver = parse_step_solver(o.solver_name, "--solver");
  if (o.ipopt_every_step) {
    if (opt.solver != StepSolver::Ipopt && o.solver_name_given)
      throw InputError("--ipopt-every-step runs Ipopt: it cannot go with --solver active-set "
                       "(use --minimise-every-step)");
    opt.solver = StepSolver::Ipopt;
    opt.always_stage1 = true;
  }
  if (o.ipopt_max_iterations) {
    if (!o.solver_name_given) opt.solver = StepSolver::Ipopt;  // the flag names Ipopt, as --ipopt-every-step
    if (opt.solver != StepSolver::Ipopt)
      throw InputError("--ipopt-max-iterations sets Ipopt's limit: it needs --solver ipopt");
    opt.ipopt_max_iterations = *o.ipopt_max_iterations;
  }
  return opt;
}

// The support and the run, as either problem has them.
template <class Problem>
void read_support(const InsertOptions& o, Problem& p) {
  const auto k = parse_numbers(o.compliance, "--compliance", {"KX", "KTHETA", "LC"}, 3);
  p.compliance = {k[0], k[1], k[2]};
  const auto e = parse_numbers(o.error, "--error", {"EPS0", "THETA0"}, 2);
  p.error = {e[0], e[1]};
  p.steps = static_cast<int>(parse_count(o.steps, "--steps", 1, 1000000));
  validate(p);
}

InsertionProblem problem_from(const InsertOptions& o) {
  InsertionProblem p;
  p.depth_max = parse_number(o.depth_max, "--depth-max");
  const ChamferedParts parts = resolve_chamfered_parts(o.geometry, o.chamfer, "insert", p.depth_max);
  p.parts = parts.g;
  p.friction = parts.g.friction;
  p.holes = parts.holes;
  p.chamfer = parts.chamfer;
  read_support(o, p);
  return p;
}

RowInsertionProblem row_problem_from(const InsertOptions& o) {
  if (o.chamfer_given)
    throw InputError("--chamfer goes with the dual-peg options: with --parts each hole's chamfer is the file's "
                     "(chamfer = W, chamfer_angle under [[hole]])");
  RowInsertionProblem p;
  p.depth_max = parse_number(o.depth_max, "--depth-max");
  const PartsFile parts = resolve_row(o.parts, o.geometry);
  p.row = parts.row;
  p.friction = parts.friction;
  read_support(o, p);
  return p;
}

// What the figures need of either run: the moment radius r and a step's slide region.
double moment_r(const InsertionProblem& p) { return p.parts.r(); }
double moment_r(const RowInsertionProblem& p) { return moment_radius(p.row); }
std::optional<Region> slide_region(const InsertionProblem& p, const InsertionStep& s, double& lever) {
  if (!s.state.mode) return std::nullopt;
  const Geometry g = diagram_geometry(p, s.pose.l);
  lever = g.l;
  return jamming_region(*s.state.mode, g, s.ratios);
}
std::optional<Region> slide_region(const RowInsertionProblem& p, const RowInsertionStep& s, double& lever) {
  lever = diagram_depth(p.row, s.pose.l);
  try {
    return row_state_diagram(p.row, p.friction, lever, s.state, s.ratios).region;
  } catch (const InputError&) {
    return std::nullopt;  // a state without a line (three or more contacts, no paper mode)
  }
}

const char* kStateColours[] = {"#e8f1fa", "#fdebd0", "#e8f6e8", "#f5e6f5", "#fff8dc", "#eaeaea", "#fde2e2"};

// Figure 1: Fz, Fx and M/r against depth over bands coloured by state.
template <class Problem, class Result>
void plot_forces(const Problem& p, const Result& r, const std::string& path, PlotFormat format) {
  const double r_m = moment_r(p);
  Plot plot(fmt::format("Insertion: Kx = {}, Ktheta = {}, Lc = {}, eps0 = {}, theta0 = {} -> {} at l = {:.4g}",
                        p.compliance.kx, p.compliance.ktheta, p.compliance.lc, p.error.eps0,
                        p.error.theta0, outcome_name(r.outcome), r.depth));
  plot.set_axis_labels("depth l of the tips", "force (M / r in force units)");
  double lo = 0, hi = 0;
  for (const auto& s : r.steps) {
    const double fz = s.sliding ? s.wrench[1] : 0.0;  // a jam's last step has no Fz
    lo = std::min({lo, s.wrench[0], fz, s.wrench[2] / r_m});
    hi = std::max({hi, s.wrench[0], fz, s.wrench[2] / r_m});
  }
  if (!(hi > lo)) hi = lo + 1;
  const double pad = 0.08 * (hi - lo);
  lo -= pad, hi += pad;
  const double x0 = r.steps.front().pose.l, x1 = r.steps.back().pose.l;
  plot.set_range(x0, x1 > x0 ? x1 : x0 + 1, lo, hi);
  // Bands: one colour per state; a dense zig-zag of a wide light line fills the band.
  std::map<std::string, int> colour;
  std::map<std::string, bool> titled;
  const double width = std::max(x1 - x0, 1e-12);
  for (const Phase& ph : r.phases) {
    const int c = colour.emplace(ph.state, static_cast<int>(colour.size())).first->second;
    std::vector<Eigen::Vector2d> zig;
    const int n = std::max(2, static_cast<int>(400 * (ph.to - ph.from) / width));
    for (int i = 0; i <= n; ++i)
      zig.push_back({ph.from + (ph.to - ph.from) * i / n, i % 2 ? hi : lo});
    plot.curve(zig, titled[ph.state] ? "" : ph.state,
               fmt::format("lw 6 lc rgb '{}'", kStateColours[c % 7]));
    titled[ph.state] = true;
  }
  std::vector<Eigen::Vector2d> fz, fx, m;
  for (const auto& s : r.steps) {
    if (s.sliding) fz.push_back({s.pose.l, s.wrench[1]});
    fx.push_back({s.pose.l, s.wrench[0]});
    m.push_back({s.pose.l, s.wrench[2] / r_m});
  }
  plot.curve(fz, "F_z (insertion force)", "lw 2.6 lc rgb '#1f4e9c'");
  plot.curve(fx, "F_x", "lw 2.2 lc rgb '#c0392b'");
  plot.curve(m, "M / r", "lw 2.2 lc rgb '#2c7a2c'");
  if (r.outcome != InsertionOutcome::Inserted) {
    plot.vertical(r.depth, fmt::format("{} at l = {:.4g}", outcome_name(r.outcome), r.depth),
                  "dt 2 lw 2 lc rgb '#000000'");
    plot.point(r.depth, fz.empty() ? 0.0 : fz.back().y(),
               fmt::format("{} (F_z unbounded)", outcome_name(r.outcome)), true);
  }
  plot.render(path, format);
}

// Figure 2: the wrench point (X, Y) over the jamming diagram of each state.
// path: the sibling of the user's --svg/--png (Naming::Derived: never followed).
template <class Problem, class Result>
void plot_diagram(const Problem& p, const Result& r, const std::string& path, PlotFormat format) {
  Plot plot("Wrench point path over the states' jamming diagrams");
  const double xl = 1 / p.friction.mu;
  std::map<std::string, std::vector<Eigen::Vector2d>> paths;
  std::vector<std::string> order;
  double ymax = 1;
  for (const auto& s : r.steps) {
    if (!s.diagram_point) continue;
    if (!paths.count(s.label)) order.push_back(s.label);
    paths[s.label].push_back(*s.diagram_point);
    ymax = std::max(ymax, std::abs(s.diagram_point->y()));
  }
  // Each state's region at the depth where the state was last seen. Small
  // pushes put Y = M/(r·Fz) far out: keep the regions in view (at most three
  // times their extent, region_y; points beyond are clipped).
  std::map<std::string, const typename decltype(r.steps)::value_type*> last;
  for (const auto& s : r.steps) last[s.label] = &s;
  double region_y = 0;
  for (const auto& name : order) {
    const auto& s = *last[name];
    if (s.on_chamfer || s.active.empty()) continue;
    double lever = 0;
    const std::optional<Region> found = slide_region(p, s, lever);
    if (!found) continue;
    const Region& region = *found;
    for (const auto& v : region.vertices) region_y = std::max(region_y, std::abs(v.y()));
    if (region.bounded && !region.empty()) {
      plot.polygon(region.vertices, fmt::format("slide region: {} (l = {:.3g})", name, lever));
      for (const auto& v : region.vertices) ymax = std::max(ymax, std::abs(v.y()));
    }
  }
  if (region_y > 0) ymax = std::min(ymax, 3 * region_y);
  ymax = std::min(ymax * 1.15, 1e6);
  const double xmax = 1.3 * xl;
  plot.set_range(-xmax, xmax, -ymax, ymax);
  plot.vertical(-xl, "X = ±1/μ (one-point boundaries)", "dt 2 lw 1.6 lc rgb '#555555'");
  plot.vertical(xl, "", "dt 2 lw 1.6 lc rgb '#555555'");
  for (const auto& name : order) plot.curve(paths[name], "path: " + name);
  const auto& end = r.steps.back();
  if (r.outcome != InsertionOutcome::Inserted && end.diagram_point) {
    // The stuck pose's point (where the wrench point goes as the push grows,
    // docs/insertion.md); one outside the frame is marked on the frame's edge,
    // towards it, with its coordinates.
    const double x = end.diagram_point->x(), y = end.diagram_point->y();
    const std::string what = fmt::format("{} (l = {:.3g})", outcome_name(r.outcome), end.pose.l);
    if (std::abs(x) <= xmax && std::abs(y) <= ymax) {
      plot.point(x, y, what, x > 0);
    } else {
      const double shown_x = std::clamp(x, -0.97 * xmax, 0.97 * xmax);
      const double shown_y = std::clamp(y, -0.97 * ymax, 0.97 * ymax);
      plot.point(shown_x, shown_y, "");
      plot.label(-0.93 * xmax, shown_y - std::copysign(0.12 * ymax, shown_y),
                 fmt::format("{}: beyond the frame at X = {:.3g}, Y = {:.3g}", what, x, y));
    }
  }
  plot.render(path, format, Naming::Derived);
}

template <class Result>
std::string summary(const Result& r) {
  std::string s = fmt::format("{} at depth {:.6g}; peak insertion force {:.6g}{}\n", outcome_name(r.outcome),
                              r.depth, r.peak_fz,
                              r.outcome == InsertionOutcome::Inserted ? "" : " on the way (unbounded at the end)");
  for (const Phase& ph : r.phases) s += fmt::format("  {:.6g} .. {:.6g}  {}\n", ph.from, ph.to, ph.state);
  if (!r.reason.empty()) s += "  " + r.reason + "\n";
  if (r.stats.reversed_slips > 0)
    s += fmt::format("  note: {} contact-steps slipped against the insertion sense (outside the model)\n",
                     r.stats.reversed_slips);
  return s;
}

// Figure 2 goes beside figure 1: a.svg -> a-diagram.svg.
constexpr const char* kDiagramSuffix = "-diagram";

// The run and its outputs, either problem.
template <class Problem>
void run_insert(const InsertOptions& o, const Problem& p) {
  const auto r = insert(p, solver_from(o));
  for (const auto& [path, format] : {std::pair{o.svg, PlotFormat::Svg}, std::pair{o.png, PlotFormat::Png}})
    if (!path.empty()) {
      plot_forces(p, r, path, format);
      plot_diagram(p, r, sibling_path(path, kDiagramSuffix), format);
    }
  if (!o.csv.empty()) write_output(o.csv, io::insertion_csv(r));
  if (!o.json.empty()) write_output(o.json, insertion_json(p, r).dump(2) + "\n");
  if (!is_standard_output(o.json) && !is_standard_output(o.csv)) std::cout << summary(r);
}

void add_insert(CLI::App& app) {
  auto o = std::make_shared<InsertOptions>();
  auto* cmd = app.add_subcommand(
      "insert", "quasi-static insertion through a compliant support (Whitney 1982, dual pegs)");
  add_chamfered_parts_options(*cmd, o->geometry, o->chamfer);
  add_parts_option(*cmd, o->parts);
  cmd->add_option("--compliance", o->compliance, "lateral and angular stiffness, height of the compliance centre above the tips")
      ->type_name("KX,KTHETA,LC")
      ->required();
  cmd->add_option("--error", o->error, "initial lateral error and tilt (rad) of the support")
      ->type_name("EPS0,THETA0");
  cmd->add_option("--depth-max", o->depth_max, "nominal depth of the tips at the last step")
      ->type_name("L")
      ->required();
  cmd->add_option("--steps", o->steps, "number of depth steps (default 200)")->type_name("N");
  cmd->add_option_function<std::string>(
         "--solver",
         [o](const std::string& s) {
           o->solver_name = s;
           o->solver_name_given = true;
         },
         "the step minimiser: active-set (default: dense SQP, exact derivatives, no Ipopt) or ipopt")
      ->type_name("active-set|ipopt");
  cmd->add_flag("--minimise-every-step", o->solver.always_stage1,
               "run the step minimiser at every step (default: only when the continuation's checks fail)");
  cmd->add_flag("--ipopt-every-step", o->ipopt_every_step, "--solver ipopt --minimise-every-step");
  cmd->add_option_function<std::string>(
         "--ipopt-max-iterations",
         [o](const std::string& s) {
           o->ipopt_max_iterations = static_cast<int>(parse_count(s, "--ipopt-max-iterations", 0, 1000000));
         },
         "Ipopt's iteration limit of each solve (selects --solver ipopt), 0 to 1000000 (default 500); "
         "hitting it is a solver failure (exit 3)")
      ->type_name("N");
  cmd->add_option("--json", o->json, "write steps and summary as JSON (- for stdout)")->type_name("FILE|-");
  cmd->add_option("--csv", o->csv, "write one line per step")->type_name("FILE");
  cmd->add_option("--svg", o->svg, "draw force against depth (FILE) and the diagram path (FILE-diagram.svg)")
      ->type_name("FILE");
  cmd->add_option("--png", o->png, "the same figures as PNG")->type_name("FILE");
  cmd->callback([o, cmd] {
    OutputPlan plan;  // every destination checked before the run: no partial output
    plan.add_input("--geometry", o->geometry.file);
    plan.add_input("--parts", o->parts);
    plan.add("--json", o->json);
    plan.add("--csv", o->csv);
    plan.add_plot_set("--svg", o->svg, PlotFormat::Svg, {kDiagramSuffix});
    plan.add_plot_set("--png", o->png, PlotFormat::Png, {kDiagramSuffix});
    plan.check();
    o->chamfer_given = cmd->get_option("--chamfer")->count() > 0;
    if (!o->parts.empty())
      run_insert(*o, row_problem_from(*o));
    else
      run_insert(*o, problem_from(*o));
  });
}
DUALPEG_COMMAND(add_insert);

}  // namespace
}  // namespace dualpeg::cli
