// dualpeg envelope — worst cases over the unknown force ratios k, q (and μ) of
// three-point and four-point contact (paper §2.4–2.6, figures 13–17): the
// envelope of the tilt-"+" line, the guaranteed slide region, the most
// restrictive configuration and the fan of lines with its cone apex.
// Every solver's envelope is compared with the structure reference (no
// optimiser) and, for information, with a grid search.
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <iostream>
#include <optional>
#include <sstream>
#include <unistd.h>

#include "dualpeg/envelope.hpp"
#include "dualpeg/errors.hpp"
#include "dualpeg/io/json.hpp"
#include "dualpeg/io/parts_file.hpp"
#include "dualpeg/row.hpp"
#include "dualpeg/io/wrench_csv.hpp"
#include "dualpeg/parse.hpp"
#include "support/command.hpp"
#include "support/options.hpp"
#include "support/output.hpp"
#include "support/plot.hpp"

namespace dualpeg::cli {
namespace {

struct EnvelopeCliOptions {
  std::string mode;
  GeometryOptions geometry;
  std::string parts;            // --parts FILE: two pegs of a row (row.hpp: pair_geometry)
  std::optional<double> depth;  // its --depth L
  std::string k_range, q_range, mu_range;
  EnvelopeStudyOptions study;
  std::string fan_k = "0,0.25,0.5,1,2,4,inf";
  std::string json, csv, svg, png, ratio_svg, ratio_png;
};

// --parts FILE --depth L: two pegs of a row as the paper's geometry (the
// mode's spacing condition checked unless --any-spacing).
Geometry parts_geometry(const EnvelopeCliOptions& o, Mode mode) {
  GeometryOptions others = o.geometry;
  const bool any_spacing = others.any_spacing;
  others.any_spacing = false;  // allowed beside --parts: it is the mode's, not the parts'
  const PartsFile parts = resolve_row(o.parts, others);
  if (!o.depth) throw InputError("envelope --parts needs --depth L");
  const Geometry g = pair_geometry(parts.row, parts.friction, *o.depth);
  if (!any_spacing) check_mode_condition(g, mode);
  return g;
}

// "a,b,c" by the list rules of --wrench (wrench_csv.hpp's split_fields: blanks
// around a field and quotes allowed; an empty field, as in "a,,b" or "a,", is
// refused by parse_ratio), each a ratio ("inf" allowed).
std::vector<double> parse_list(const std::string& text, const std::string& what) {
  const auto fields = split_fields(text);
  if (!fields) throw InputError(fmt::format("{} must be a list of ratios like 0.5,1,inf (got '{}')", what, echo(text)));
  if (fields->size() > 64)
    throw InputError(fmt::format("{} lists {} values; at most 64 are drawn", what, fields->size()));
  std::vector<double> out;
  for (std::string_view f : *fields) out.push_back(parse_ratio(std::string(f), what));
  return out;
}

// Stage-by-stage progress on stderr, only when it is a terminal.
class Progress {
 public:
  explicit Progress(int stages) : stages_(stages), on_(::isatty(STDERR_FILENO) == 1) {}
  ~Progress() { if (on_ && shown_) std::cerr << "\r\033[K" << std::flush; }
  void stage(const std::string& what) {
    if (!on_) return;
    ++done_;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    std::cerr << fmt::format("\r\033[Kdualpeg envelope: {:3.0f}% ({}/{}) {} [{:.1f} s]", 100.0 * (done_ - 1) / stages_, done_,
                             stages_, what, s)
              << std::flush;
    shown_ = true;
  }

 private:
  int stages_, done_ = 0;
  bool on_, shown_ = false;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

nlohmann::json args_json(const Parameters& p, bool uses_q) {
  return {{"k", number(p.k)}, {"q", uses_q ? number(p.q) : nlohmann::json(nullptr)},
          {"mu", number(p.mu)}};
}

void add_envelope(CLI::App& app) {
  auto o = std::make_shared<EnvelopeCliOptions>();
  auto* cmd = app.add_subcommand(
      "envelope", "worst cases over force-ratio (and friction) ranges: envelope, guaranteed "
                  "region, fan (figures 13-17)");
  add_mode_option(*cmd, o->mode);
  add_geometry_options(*cmd, o->geometry);
  add_parts_options(*cmd, o->parts, o->depth);
  cmd->add_option("--k-range", o->k_range, "admissible k: LO:HI (HI may be inf)")
      ->required()
      ->type_name("LO:HI");
  cmd->add_option("--q-range", o->q_range, "admissible q (four-point): LO:HI (default 1:1)")
      ->type_name("LO:HI");
  cmd->add_option("--mu-range", o->mu_range, "admissible friction: LO:HI (default: the geometry's mu)")
      ->type_name("LO:HI");
  cmd->add_option_function<std::string>(
         "--samples", [o](const std::string& s) { o->study.samples = static_cast<int>(parse_samples(s, "--samples", 2, 1000000)); },
         "X samples over [-1/mu_hi, 1/mu_hi], 2 to 1000000 (default 201)")
      ->type_name("N");
  cmd->add_option_function<std::string>(
         "--solver", [o](const std::string& s) { o->study.solvers = parse_envelope_solvers(s, "--solver"); },
         "ipopt, nlopt or both (default nlopt)")
      ->check(CLI::IsMember({"ipopt", "nlopt", "both"}));
  auto* nlopt_global =
      cmd->add_option_function<std::string>(
             "--nlopt-global",
             [o](const std::string& s) { o->study.solve.nlopt_global = parse_nlopt_global(s, "--nlopt-global"); },
             "NLopt's global stage: direct-l or mlsl")
          ->check(CLI::IsMember({"direct-l", "mlsl"}));
  cmd->add_option_function<std::string>(
         "--max-iterations",
         [o](const std::string& s) {
           o->study.solve.max_iterations = static_cast<int>(parse_count(s, "--max-iterations", 0, 1000000));
         },
         "iteration limit of each local solve, 0 to 1000000 (default 200); hitting it is a failure")
      ->type_name("N");
  cmd->add_option("--fan-k", o->fan_k, "k values of the plotted fan (default 0,0.25,0.5,1,2,4,inf)")
      ->type_name("K,K,...");
  cmd->add_option("--json", o->json, "write the result as JSON")->type_name("FILE|-");
  cmd->add_option("--csv", o->csv, "write the samples as CSV")->type_name("FILE|-");
  cmd->add_option("--svg", o->svg, "plot (a): fan, envelope, guaranteed region, apex")->type_name("FILE");
  cmd->add_option("--png", o->png, "plot (a) as PNG")->type_name("FILE");
  cmd->add_option("--ratio-svg", o->ratio_svg, "plot (b): Y against the force ratio at a few X")
      ->type_name("FILE");
  cmd->add_option("--ratio-png", o->ratio_png, "plot (b) as PNG")->type_name("FILE");

  cmd->callback([o, nlopt_global] {
    if (nlopt_global->count() > 0 && o->study.solvers == EnvelopeSolvers::Ipopt)
      throw InputError("--nlopt-global sets NLopt's global stage: it needs --solver nlopt or both");
    OutputPlan plan;
    plan.add_input("--geometry", o->geometry.file);
    plan.add_input("--parts", o->parts);
    plan.add("--json", o->json);
    plan.add("--csv", o->csv);
    plan.add_plot("--svg", o->svg, PlotFormat::Svg);
    plan.add_plot("--png", o->png, PlotFormat::Png);
    plan.add_plot("--ratio-svg", o->ratio_svg, PlotFormat::Svg);
    plan.add_plot("--ratio-png", o->ratio_png, PlotFormat::Png);
    plan.check();  // every destination writable, none twice, before the work
    const Mode mode = parse_mode(o->mode);
    const Geometry g = o->parts.empty() ? resolve_geometry(o->geometry, mode) : parts_geometry(*o, mode);
    ParameterBox box;
    box.k = parse_range(o->k_range, "--k-range", RangeKind::ForceRatio);
    if (!o->q_range.empty()) box.q = parse_range(o->q_range, "--q-range", RangeKind::ForceRatio);
    if (!o->mu_range.empty()) box.mu = parse_range(o->mu_range, "--mu-range", RangeKind::Friction);
    const EnvelopeProblem problem(mode, g, box);
    EnvelopeStudyOptions so = o->study;
    so.fan_k = parse_list(o->fan_k, "--fan-k");
    Progress progress(so.solvers == EnvelopeSolvers::Both ? 5 : 4);
    so.on_stage = [&progress](std::string_view what) { progress.stage(std::string(what)); };
    so.on_note = [](std::string_view note) { std::cerr << "dualpeg: note: " << note << "\n"; };
    const EnvelopeStudy study = envelope_study(problem, so);
    const Envelope& env = study.envelope();  // nlopt's when both ran
    const GuaranteedRegion& gr = study.region;
    const WorstCase& worst = study.worst;
    const std::vector<SolverRun>& runs = study.runs;
    const Fan& fan_plus = study.fan;
    const Geometry& g_fan = study.fan_geometry;
    const double q_fan = study.fan_q;

    // Outputs, all computed before anything is written.
    const bool uses_q = problem.uses_q();
    if (!o->json.empty()) {
      nlohmann::json j;
      j["mode"] = mode_name(mode);
      j["section"] = mode_section(mode);
      j["geometry"] = geometry_json(g);
      j["ranges"] = {{"k", {number(box.k.lo), number(box.k.hi)}},
                     {"q", uses_q ? nlohmann::json{number(problem.box().q->lo),
                                                   number(problem.box().q->hi)}
                                  : nlohmann::json(nullptr)},
                     {"mu", {problem.mu_lo(), problem.mu_hi()}}};
      j["x_range"] = {-env.x_limit, env.x_limit};
      j["jam_side"] = {{"plus", problem.jam_side(Tilt::Plus)},
                       {"minus", problem.jam_side(Tilt::Minus)}};
      nlohmann::json samples = nlohmann::json::array();
      for (const auto& s : env.samples)
        samples.push_back({{"x", s.x},
                           {"upper_min", s.upper_min.value},
                           {"upper_min_at", args_json(s.upper_min.at, uses_q)},
                           {"upper_max", s.upper_max.value},
                           {"upper_max_at", args_json(s.upper_max.at, uses_q)},
                           {"lower_guard", s.lower_guard.value},
                           {"lower_guard_at", args_json(s.lower_guard.at, uses_q)}});
      j["samples"] = samples;
      j["guaranteed_region"] = region_json(gr.region);
      j["guaranteed_region"]["outer_area"] = number(gr.outer_area);
      j["worst_case"] = {{"k", number(worst.at.k)},
                         {"q", uses_q ? number(worst.at.q) : nlohmann::json(nullptr)},
                         {"mu", worst.at.mu},
                         {"area", worst.area},
                         {"evaluations", worst.evaluations}};
      j["notes"] = study.notes;
      j["reference"] = {{"kind", "structure (t-vertices x {mu ends, mu*}), no optimiser"},
                        {"grid", "every box corner plus a uniform grid in (t_k, t_q, mu)"},
                        {"grid_points", study.grid_points}};
      for (const auto& r : runs)
        j["solvers"][std::string(solver_name(r.solver))] = {
            {"max_deviation", r.deviation},
            {"max_deviation_grid", r.deviation_grid},
            {"iterations", r.envelope.stats.iterations},
            {"evaluations", r.envelope.stats.evaluations},
            {"local_solves", r.envelope.stats.local_solves},
            {"seconds", r.envelope.stats.seconds}};
      nlohmann::json lines = nlohmann::json::array();
      for (const auto& l : fan_plus.lines)
        lines.push_back({{"k", number(l.kq.k)}, {"q", uses_q ? number(l.kq.q) : nlohmann::json(nullptr)},
                         {"line", line_json(l.line, Tilt::Plus)}});
      j["fan"] = {{"mu", g_fan.friction.mu},
                  {"lines", lines},
                  {"apex", fan_plus.apex ? nlohmann::json{fan_plus.apex->x(), fan_plus.apex->y()}
                                         : nlohmann::json(nullptr)}};
      write_output(o->json, j.dump(2) + "\n");
    }
    if (!o->csv.empty()) {
      std::string csv = "x,upper_min,upper_min_k,upper_min_q,upper_min_mu,upper_max,upper_max_k,"
                        "upper_max_q,upper_max_mu,lower_guard\n";
      for (const auto& s : env.samples)
        csv += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", s.x, s.upper_min.value,
                           s.upper_min.at.k, uses_q ? fmt::format("{}", s.upper_min.at.q) : "",
                           s.upper_min.at.mu, s.upper_max.value, s.upper_max.at.k,
                           uses_q ? fmt::format("{}", s.upper_max.at.q) : "", s.upper_max.at.mu,
                           s.lower_guard.value);
      write_output(o->csv, csv);
    }
    const std::string what =
        fmt::format("{} (eq. {}){}", mode_name(mode), mode_equation(mode),
                    uses_q ? fmt::format(", q = {}", q_fan) : std::string());
    if (!o->svg.empty() || !o->png.empty()) {
      Plot p(fmt::format("(a) {}: fan of lines in k, envelope, guaranteed region", what));
      if (!gr.region.empty()) p.polygon(gr.region.vertices, "guaranteed slide region");
      const double a = 1 / g_fan.friction.mu;
      // One distinct colour per fan line (gnuplot's own cycle repeats after 8).
      static const char* fan_colours[] = {"#1b9e77", "#d95f02", "#7570b3", "#e7298a",
                                          "#66a61e", "#e6ab02", "#a6761d", "#666666"};
      for (std::size_t i = 0; i < fan_plus.lines.size(); ++i) {
        const auto& l = fan_plus.lines[i];
        p.line(-a, a, l.line.slope, l.line.intercept, fmt::format("k = {}", l.kq.k),
               fmt::format("lw 1.5 dt 2 lc rgb '{}'", fan_colours[i % 8]));
      }
      std::vector<Eigen::Vector2d> lo, hi;
      for (const auto& s : env.samples) lo.push_back({s.x, s.upper_min.value}), hi.push_back({s.x, s.upper_max.value});
      p.curve(lo, "envelope: min over ranges", "lw 3 lc rgb '#1f4e9c'");
      p.curve(hi, "envelope: max over ranges", "lw 3 lc rgb '#c0392b'");
      p.vertical(-a, "X = -1/mu", "lw 1 lc rgb '#777777'");
      p.vertical(a, "X = 1/mu", "lw 1 lc rgb '#777777'");
      if (fan_plus.apex)
        p.point(fan_plus.apex->x(), fan_plus.apex->y(),
                fmt::format("apex ({:.3g}, {:.4g})", fan_plus.apex->x(), fan_plus.apex->y()),
                /*label_left=*/fan_plus.apex->x() > 0);
      if (!o->svg.empty()) p.render(o->svg, PlotFormat::Svg);
      if (!o->png.empty()) p.render(o->png, PlotFormat::Png);
    }
    if (!o->ratio_svg.empty() || !o->ratio_png.empty()) {
      // (b) Y⁺ against the force ratio, as t = k/(1+k) ∈ [0, 1], at five X.
      Plot p(fmt::format("(b) {}: M/(r Fz) against the force ratio", what));
      p.set_axis_labels("k / (1 + k)", "M / (r F_z)");
      const double a = 1 / g_fan.friction.mu;
      for (double frac : {-1.0, -0.5, 0.0, 0.5, 1.0}) {
        const double X = frac * a;
        std::vector<Eigen::Vector2d> pts;
        for (int i = 0; i <= 100; ++i) {
          const double t = i / 100.0;
          pts.push_back({t, mode_line(mode, Tilt::Plus, g_fan, {share_to_ratio(t), q_fan}).at(X)});
        }
        p.curve(pts, fmt::format("X = {:.3g}", X));
      }
      if (!o->ratio_svg.empty()) p.render(o->ratio_svg, PlotFormat::Svg);
      if (!o->ratio_png.empty()) p.render(o->ratio_png, PlotFormat::Png);
    }
    bool stdout_taken = false;
    for (const auto* path : {&o->json, &o->csv, &o->svg, &o->png, &o->ratio_svg, &o->ratio_png})
      stdout_taken |= is_standard_output(*path);
    if (!stdout_taken) {
      for (const auto& r : runs)
        std::cout << fmt::format("{}: max deviation {:.3g} from the structure reference ({:.3g} "
                                 "from the grid), {} iterations, {:.4f} s\n",
                                 solver_name(r.solver), r.deviation, r.deviation_grid,
                                 r.envelope.stats.iterations, r.envelope.stats.seconds);
      std::cout << fmt::format("guaranteed region: {} vertices, area {:.10g} (outer bound {:.10g})\n",
                               gr.region.vertices.size(), gr.region.area, gr.outer_area);
      std::cout << fmt::format("worst case: k = {}, q = {}, mu = {}, area {:.10g}\n", worst.at.k,
                               uses_q ? fmt::format("{}", worst.at.q) : "-", worst.at.mu, worst.area);
      if (fan_plus.apex)
        std::cout << fmt::format("cone apex: ({:.10g}, {:.10g})\n", fan_plus.apex->x(),
                                 fan_plus.apex->y());
    }
  });
}
DUALPEG_COMMAND(add_envelope);

}  // namespace
}  // namespace dualpeg::cli
