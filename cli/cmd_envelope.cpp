// dualpeg envelope — worst cases over the unknown force ratios k, q (and μ) of
// three-point and four-point contact (paper §2.4–2.6, figures 13–17): the
// envelope of the tilt-"+" line, the guaranteed slide region, the most
// restrictive configuration and the fan of lines with its cone apex.
// Every solver's envelope is compared with the structure reference (no
// optimiser) and, for information, with a grid search.
#include <cmath>
#include <fmt/format.h>
#include <iostream>
#include <sstream>

#include "dualpeg/envelope.hpp"
#include "dualpeg/errors.hpp"
#include "support/command.hpp"
#include "support/json.hpp"
#include "support/options.hpp"
#include "support/output.hpp"
#include "support/plot.hpp"

namespace dualpeg::cli {
namespace {

struct EnvelopeCliOptions {
  std::string mode;
  GeometryOptions geometry;
  std::string k_range, q_range, mu_range;
  int samples = 201;
  std::string solver = "nlopt", nlopt_global = "direct-l";
  int max_iterations = 200;
  std::string fan_k = "0,0.25,0.5,1,2,4,inf";
  std::string json, csv, svg, png, ratio_svg, ratio_png;
};

struct SolverRun {
  Solver solver;
  Envelope envelope;
  double deviation = 0, deviation_grid = 0;
};

std::vector<double> parse_list(const std::string& text, const std::string& what) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(parse_ratio(item, what));
  if (out.empty()) throw InputError(fmt::format("{} must list at least one value", what));
  return out;
}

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
  cmd->add_option("--k-range", o->k_range, "admissible k: LO:HI (HI may be inf)")
      ->required()
      ->type_name("LO:HI");
  cmd->add_option("--q-range", o->q_range, "admissible q (four-point): LO:HI (default 1:1)")
      ->type_name("LO:HI");
  cmd->add_option("--mu-range", o->mu_range, "admissible friction: LO:HI (default: the geometry's mu)")
      ->type_name("LO:HI");
  cmd->add_option("--samples", o->samples, "X samples over [-1/mu_hi, 1/mu_hi] (default 201)")
      ->check(CLI::Range(2, 1000000));
  cmd->add_option("--solver", o->solver, "ipopt, nlopt or both (default nlopt)")
      ->check(CLI::IsMember({"ipopt", "nlopt", "both"}));
  cmd->add_option("--nlopt-global", o->nlopt_global, "NLopt's global stage: direct-l or mlsl")
      ->check(CLI::IsMember({"direct-l", "mlsl"}));
  cmd->add_option("--max-iterations", o->max_iterations,
                  "iteration limit of each local solve (default 200); hitting it is a failure")
      ->check(CLI::Range(0, 1000000));
  cmd->add_option("--fan-k", o->fan_k, "k values of the plotted fan (default 0,0.25,0.5,1,2,4,inf)")
      ->type_name("K,K,...");
  cmd->add_option("--json", o->json, "write the result as JSON")->type_name("FILE|-");
  cmd->add_option("--csv", o->csv, "write the samples as CSV")->type_name("FILE|-");
  cmd->add_option("--svg", o->svg, "plot (a): fan, envelope, guaranteed region, apex")->type_name("FILE");
  cmd->add_option("--png", o->png, "plot (a) as PNG")->type_name("FILE");
  cmd->add_option("--ratio-svg", o->ratio_svg, "plot (b): Y against the force ratio at a few X")
      ->type_name("FILE");
  cmd->add_option("--ratio-png", o->ratio_png, "plot (b) as PNG")->type_name("FILE");

  cmd->callback([o] {
    const Mode mode = parse_mode(o->mode);
    const Geometry g = resolve_geometry(o->geometry, mode);
    ParameterBox box;
    box.k = parse_range(o->k_range, "--k-range", RangeKind::ForceRatio);
    if (!o->q_range.empty()) box.q = parse_range(o->q_range, "--q-range", RangeKind::ForceRatio);
    if (!o->mu_range.empty()) box.mu = parse_range(o->mu_range, "--mu-range", RangeKind::Friction);
    const EnvelopeProblem problem(mode, g, box);
    const std::vector<double> fan_k = parse_list(o->fan_k, "--fan-k");

    // Solve, then compare with the references (no optimiser).
    const Envelope structure = reference_envelope(problem, o->samples, Reference::Structure);
    const Envelope grid = reference_envelope(problem, o->samples, Reference::Grid);
    std::vector<SolverRun> runs;
    for (Solver s : {Solver::Ipopt, Solver::NLopt}) {
      if (o->solver != "both" && o->solver != solver_name(s)) continue;
      EnvelopeOptions eo;
      eo.solver = s;
      eo.max_iterations = o->max_iterations;
      eo.nlopt_global = o->nlopt_global == "mlsl" ? NloptGlobal::MlslLds : NloptGlobal::DirectL;
      SolverRun run{s, compute_envelope(problem, o->samples, eo)};
      run.deviation = max_deviation(run.envelope, structure);
      run.deviation_grid = max_deviation(run.envelope, grid);
      runs.push_back(std::move(run));
    }
    const Envelope& env = runs.back().envelope;  // nlopt's when both ran
    const GuaranteedRegion gr = guaranteed_region(problem, env);
    const WorstCase worst = worst_case(problem);
    const double q_fan = problem.uses_q() ? problem.box().q->lo : 1.0;
    std::vector<ForceRatios> ratios;
    for (double k : fan_k) ratios.push_back({k, q_fan});
    Geometry g_fan = g;
    g_fan.mu = problem.mu_lo();
    const Fan fan_plus = fan(mode, g_fan, ratios, Tilt::Plus);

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
      j["reference"] = {{"kind", "structure (t-vertices x {mu ends, mu*}), no optimiser"},
                        {"grid", "every box corner plus a uniform grid in (t_k, t_q, mu)"}};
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
      j["fan"] = {{"mu", g_fan.mu},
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
      const double a = 1 / g_fan.mu;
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
      for (const auto& path : {o->svg, o->png})
        if (!path.empty()) p.render(path);
    }
    if (!o->ratio_svg.empty() || !o->ratio_png.empty()) {
      // (b) Y⁺ against the force ratio, as t = k/(1+k) ∈ [0, 1], at five X.
      Plot p(fmt::format("(b) {}: M/(r Fz) against the force ratio", what));
      p.set_axis_labels("k / (1 + k)", "M / (r F_z)");
      const double a = 1 / g_fan.mu;
      for (double frac : {-1.0, -0.5, 0.0, 0.5, 1.0}) {
        const double X = frac * a;
        std::vector<Eigen::Vector2d> pts;
        for (int i = 0; i <= 100; ++i) {
          const double t = i / 100.0;
          pts.push_back({t, mode_line(mode, Tilt::Plus, g_fan, {share_to_ratio(t), q_fan}).at(X)});
        }
        p.curve(pts, fmt::format("X = {:.3g}", X));
      }
      for (const auto& path : {o->ratio_svg, o->ratio_png})
        if (!path.empty()) p.render(path);
    }
    if (o->json != "-" && o->csv != "-") {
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
