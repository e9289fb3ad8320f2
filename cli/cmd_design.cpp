// dualpeg design — the support compliance within bounds that inserts without
// jamming or wedging for every error in a box and every μ in a range, with the
// least peak insertion force (design.hpp, issue 13). Every solver's answer is
// checked on the full error grid and compared with a grid reference over the
// compliance box (no optimiser).
#include <fmt/format.h>
#include <iostream>
#include <numbers>
#include <set>
#include <unistd.h>

#include "dualpeg/design.hpp"
#include "dualpeg/errors.hpp"
#include "dualpeg/io/json.hpp"
#include "dualpeg/parse.hpp"
#include "insertion_options.hpp"
#include "support/command.hpp"
#include "support/options.hpp"
#include "support/output.hpp"

namespace dualpeg::cli {
namespace {

struct DesignCliOptions {
  GeometryOptions geometry;
  std::string chamfer = "0", error_box, mu_range, bounds, objective = "peak-fz";
  std::string depth_max, steps = "60", box_points = "5", mu_points = "2", reference_points = "3";
  std::string solver = "nlopt";
  DesignOptions budget;
  std::string json;
};

// "LO:HI" of any sign (the error box): two numbers by the one grammar.
Range parse_interval(const std::string& text, const std::string& what) {
  const auto colon = text.find(':');
  if (colon == std::string::npos || text.find(':', colon + 1) != std::string::npos)
    throw InputError(fmt::format("{} expects LO:HI (got '{}')", what, echo(text)));
  return {parse_number(text.substr(0, colon), what + " LO"), parse_number(text.substr(colon + 1), what + " HI")};
}

// Splits "a,b,c" into exactly `count` items.
std::vector<std::string> split(const std::string& text, const std::string& flag, std::size_t count,
                               const std::string& shape) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto comma = text.find(',', start);
    out.push_back(text.substr(start, comma == std::string::npos ? comma : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (out.size() != count) throw InputError(fmt::format("{} expects {} (got '{}')", flag, shape, echo(text)));
  return out;
}

ErrorBox parse_error_box(const std::string& text) {
  const auto parts = split(text, "--error-box", 2, "EPS:EPS,THETA:THETA");
  return {parse_interval(parts[0], "--error-box EPS"), parse_interval(parts[1], "--error-box THETA")};
}

// "KX=A:B,KTHETA=A:B,LC=A:B", each name once.
ComplianceBounds parse_bounds(const std::string& text) {
  const std::string shape = "KX=A:B,KTHETA=A:B,LC=A:B";
  ComplianceBounds b;
  std::set<std::string> seen;
  for (const std::string& item : split(text, "--bounds", 3, shape)) {
    const auto eq = item.find('=');
    const std::string name = eq == std::string::npos ? item : item.substr(0, eq);
    Range* target = name == "KX" ? &b.kx : name == "KTHETA" ? &b.ktheta : name == "LC" ? &b.lc : nullptr;
    if (eq == std::string::npos || !target || !seen.insert(name).second)
      throw InputError(fmt::format("--bounds expects {} (got '{}')", shape, echo(text)));
    *target = parse_range(item.substr(eq + 1), "--bounds " + name,
                          name == "LC" ? RangeKind::Height : RangeKind::Stiffness);
  }
  return b;
}

DesignProblem problem_from(const DesignCliOptions& o) {
  DesignProblem d;
  d.depth_max = parse_number(o.depth_max, "--depth-max");
  const ChamferedParts parts = resolve_chamfered_parts(o.geometry, o.chamfer, "design", d.depth_max);
  d.g = parts.g;
  d.holes = parts.holes;
  d.chamfer = parts.chamfer;
  d.errors = parse_error_box(o.error_box);
  d.mu = parse_range(o.mu_range, "--mu-range", RangeKind::Friction);
  d.bounds = parse_bounds(o.bounds);
  d.objective = parse_objective(o.objective);
  d.steps = static_cast<int>(parse_count(o.steps, "--steps", 1, 100000));
  d.box_points = static_cast<int>(parse_count(o.box_points, "--box-points", 2, 50));
  d.mu_points = static_cast<int>(parse_count(o.mu_points, "--mu-points", 1, 20));
  validate(d);
  return d;
}

nlohmann::json compliance_json(const Compliance& c) {
  return {{"kx", c.kx}, {"ktheta", c.ktheta}, {"lc", c.lc}};
}

nlohmann::json scenario_json(const ScenarioResult& s) {
  nlohmann::json j = {{"eps0", s.scenario.eps0}, {"theta0", s.scenario.theta0}, {"mu", s.scenario.mu},
                      {"outcome", s.failed ? "solver failure" : outcome_name(s.outcome)},
                      {"depth", s.depth},   {"peak_fz", s.peak_fz}, {"margin", s.margin}};
  if (s.failed) j["failure"] = s.failure;
  return j;
}

nlohmann::json evaluation_json(const DesignEvaluation& e) {
  return {{"peak_fz", e.peak_fz}, {"margin", e.margin}, {"feasible", e.feasible()},
          {"failures", e.failures}, {"worst", scenario_json(e.worst)}};
}

nlohmann::json run_json(const DesignResult& r) {
  return {{"method", r.method},          {"status", r.status},
          {"compliance", compliance_json(r.compliance)},
          {"corners", evaluation_json(r.corners)}, {"check", evaluation_json(r.check)},
          {"feasible", r.feasible},      {"best_margin", r.best_margin},
          {"evaluations", r.evaluations}, {"seconds", r.seconds}};
}

// The chosen design: the feasible answer with the least checked peak force,
// else the answer with the largest checked margin.
const DesignResult& chosen(const std::vector<DesignResult>& runs) {
  const DesignResult* best = &runs.front();
  for (const DesignResult& r : runs) {
    const bool better = r.feasible ? (!best->feasible || r.check.peak_fz < best->check.peak_fz)
                                   : (!best->feasible && r.check.margin > best->check.margin);
    if (better) best = &r;
  }
  return *best;
}

void add_design(CLI::App& app) {
  auto o = std::make_shared<DesignCliOptions>();
  auto* cmd = app.add_subcommand(
      "design", "the support compliance within bounds that inserts for every error and mu, least peak force");
  add_chamfered_parts_options(*cmd, o->geometry, o->chamfer);
  cmd->add_option("--error-box", o->error_box, "lateral error and tilt (rad) ranges of the support")
      ->type_name("EPS:EPS,THETA:THETA")
      ->required();
  cmd->add_option("--mu-range", o->mu_range, "friction range")->type_name("A:B")->required();
  cmd->add_option("--bounds", o->bounds, "compliance box: stiffnesses > 0, LC >= 0")
      ->type_name("KX=A:B,KTHETA=A:B,LC=A:B")
      ->required();
  cmd->add_option("--objective", o->objective, "what to minimise: peak-fz (default)")->type_name("peak-fz");
  cmd->add_option("--depth-max", o->depth_max, "nominal depth of the tips at the last step")
      ->type_name("L")
      ->required();
  cmd->add_option("--steps", o->steps, "depth steps of each insertion run (default 60)")->type_name("N");
  cmd->add_option("--box-points", o->box_points, "error grid of the check, points per axis (default 5)")
      ->type_name("N");
  cmd->add_option("--mu-points", o->mu_points, "mu values from A to B (default 2: the ends)")->type_name("N");
  cmd->add_option("--solver", o->solver, "nlopt, ipopt or both (default nlopt)")
      ->check(CLI::IsMember({"nlopt", "ipopt", "both"}));
  cmd->add_option("--reference-points", o->reference_points,
                  "grid reference over the compliance box, points per free axis, 2 to 20 (default 3)")
      ->type_name("N");
  cmd->add_option_function<std::string>(
         "--global-evaluations",
         [o](const std::string& s) { o->budget.global_evaluations = static_cast<int>(parse_count(s, "--global-evaluations", 1, 100000)); },
         "NLopt DIRECT-L budget (default 60)")
      ->type_name("N");
  cmd->add_option_function<std::string>(
         "--local-evaluations",
         [o](const std::string& s) { o->budget.local_evaluations = static_cast<int>(parse_count(s, "--local-evaluations", 1, 100000)); },
         "NLopt COBYLA budget (default 40)")
      ->type_name("N");
  cmd->add_option_function<std::string>(
         "--max-iterations",
         [o](const std::string& s) { o->budget.ipopt_iterations = static_cast<int>(parse_count(s, "--max-iterations", 1, 100000)); },
         "Ipopt iteration limit (default 15)")
      ->type_name("N");
  cmd->add_option("--json", o->json, "write the result as JSON")->type_name("FILE|-");
  cmd->callback([o] {
    OutputPlan plan;
    plan.add_input("--geometry", o->geometry.file);
    plan.add("--json", o->json);
    plan.check();
    const DesignProblem d = problem_from(*o);
    const int reference_points = static_cast<int>(parse_count(o->reference_points, "--reference-points", 2, 20));
    // Stage-by-stage progress on stderr, only when it is a terminal.
    const bool terminal = ::isatty(STDERR_FILENO) == 1;
    const auto stage = [terminal](const char* what) {
      if (terminal) std::cerr << "\r\033[Kdualpeg design: " << what << " ..." << std::flush;
    };
    std::vector<DesignResult> runs;
    if (o->solver != "ipopt") stage("NLopt"), runs.push_back(design(d, DesignSolver::NLopt, o->budget));
    if (o->solver != "nlopt") stage("Ipopt"), runs.push_back(design(d, DesignSolver::Ipopt, o->budget));
    stage("grid reference");
    const DesignResult reference = design_reference(d, reference_points);
    if (terminal) std::cerr << "\r\033[K" << std::flush;
    runs.push_back(reference);
    const DesignResult& best = chosen(runs);
    nlohmann::json solvers = nlohmann::json::array();
    for (std::size_t i = 0; i + 1 < runs.size(); ++i) {
      nlohmann::json j = run_json(runs[i]);
      // Against the reference: the relative excess of the checked peak force
      // (< 0: the solver found a better design than the grid).
      j["excess_over_reference"] = runs[i].feasible && reference.feasible
                                       ? nlohmann::json(runs[i].check.peak_fz / reference.check.peak_fz - 1)
                                       : nlohmann::json(nullptr);
      solvers.push_back(j);
    }
    const nlohmann::json out = {
        {"feasible", best.feasible},
        {"compliance", compliance_json(best.compliance)},
        {"chosen_by", best.method},
        {"peak_fz", best.check.peak_fz},
        {"margin", best.check.margin},
        {"worst", scenario_json(best.check.worst)},
        {"best_margin", best.check.margin},
        {"objective", objective_name(d.objective)},
        {"solvers", solvers},
        {"reference", run_json(reference)},
        {"input",
         {{"geometry", geometry_json(d.g)},
          {"holes", {{"R1", d.holes.R1}, {"R2", d.holes.R2}}},
          {"chamfer", {{"width", d.chamfer.width}, {"angle_deg", d.chamfer.angle * 180 / std::numbers::pi}}},
          {"error_box", {{"eps0", {d.errors.eps0.lo, d.errors.eps0.hi}}, {"theta0", {d.errors.theta0.lo, d.errors.theta0.hi}}}},
          {"mu_range", {d.mu.lo, d.mu.hi}},
          {"bounds", {{"kx", {d.bounds.kx.lo, d.bounds.kx.hi}}, {"ktheta", {d.bounds.ktheta.lo, d.bounds.ktheta.hi}},
                      {"lc", {d.bounds.lc.lo, d.bounds.lc.hi}}}},
          {"depth_max", d.depth_max}, {"steps", d.steps}, {"box_points", d.box_points}, {"mu_points", d.mu_points}}}};
    if (!o->json.empty()) write_output(o->json, out.dump(2) + "\n");
    if (!is_standard_output(o->json)) {
      const ScenarioResult& w = best.check.worst;
      std::string s = best.feasible
                          ? fmt::format("feasible: Kx = {:.6g}, Ktheta = {:.6g}, Lc = {:.6g} (by {}); peak insertion force {:.6g}\n",
                                        best.compliance.kx, best.compliance.ktheta, best.compliance.lc, best.method,
                                        best.check.peak_fz)
                          : fmt::format("no compliance in the bounds works: best margin {:.6g} at Kx = {:.6g}, "
                                        "Ktheta = {:.6g}, Lc = {:.6g} (by {})\n",
                                        best.check.margin, best.compliance.kx, best.compliance.ktheta,
                                        best.compliance.lc, best.method);
      s += fmt::format("  worst case: eps0 = {:.6g}, theta0 = {:.6g}, mu = {:.6g}: {} at depth {:.6g}, margin {:.6g}\n",
                       w.scenario.eps0, w.scenario.theta0, w.scenario.mu,
                       w.failed ? std::string("solver failure") : std::string(outcome_name(w.outcome)), w.depth,
                       w.margin);
      for (const DesignResult& r : runs)
        s += fmt::format("  {:6} {:40} peak {:.6g}, margin {:.6g}, {} evaluations, {:.2f} s ({})\n", r.method,
                         fmt::format("Kx = {:.4g}, Ktheta = {:.4g}, Lc = {:.4g}", r.compliance.kx,
                                     r.compliance.ktheta, r.compliance.lc),
                         r.check.peak_fz, r.check.margin, r.evaluations, r.seconds, r.status);
      std::cout << s;
    }
  });
}
DUALPEG_COMMAND(add_design);

}  // namespace
}  // namespace dualpeg::cli
