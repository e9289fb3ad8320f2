// The JSON and report of design_json.hpp (moved from cli/cmd_design.cpp).
#include "dualpeg/io/design_json.hpp"

#include <fmt/format.h>
#include <numbers>

#include "dualpeg/io/json.hpp"
#include "dualpeg/io/parts_file.hpp"
#include "dualpeg/io/states_run.hpp"

namespace dualpeg::io {
namespace {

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

// The input as given: the pair's geometry, holes and chamfer, or a row's parts
// (with the file's μ: the design's is mu_range, as the pair's geometry echoes its own).
nlohmann::json input_json(const Geometry& given, const DesignProblem& d) {
  nlohmann::json j = {
      {"error_box", {{"eps0", {d.errors.eps0.lo, d.errors.eps0.hi}}, {"theta0", {d.errors.theta0.lo, d.errors.theta0.hi}}}},
      {"mu_range", {d.mu.lo, d.mu.hi}},
      {"bounds", {{"kx", {d.bounds.kx.lo, d.bounds.kx.hi}}, {"ktheta", {d.bounds.ktheta.lo, d.bounds.ktheta.hi}},
                  {"lc", {d.bounds.lc.lo, d.bounds.lc.hi}}}},
      {"depth_max", d.depth_max}, {"steps", d.steps}, {"box_points", d.box_points}, {"mu_points", d.mu_points}};
  if (d.row) {
    j["parts"] = row_parts_json(PartsFile{*d.row, given.friction}, true);
  } else {
    j["geometry"] = geometry_json(given);
    j["holes"] = {{"R1", d.holes.R1}, {"R2", d.holes.R2}};
    j["chamfer"] = {{"width", d.chamfer.width}, {"angle_deg", d.chamfer.angle * 180 / std::numbers::pi}};
  }
  return j;
}

}  // namespace

nlohmann::json design_json(const Geometry& given, const DesignProblem& d, const DesignStudy& st) {
  const DesignResult &best = st.best(), &reference = st.reference();
  nlohmann::json solvers = nlohmann::json::array();
  for (std::size_t i = 0; i + 1 < st.runs.size(); ++i) {
    nlohmann::json j = run_json(st.runs[i]);
    // Against the reference: the relative excess of the checked peak force
    // (< 0: the solver found a better design than the grid).
    j["excess_over_reference"] = st.runs[i].feasible && reference.feasible
                                     ? nlohmann::json(st.runs[i].check.peak_fz / reference.check.peak_fz - 1)
                                     : nlohmann::json(nullptr);
    solvers.push_back(j);
  }
  return {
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
      {"input", input_json(given, d)}};
}

std::string design_report(const DesignStudy& st) {
  const DesignResult& best = st.best();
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
  for (const DesignResult& r : st.runs)
    s += fmt::format("  {:6} {:40} peak {:.6g}, margin {:.6g}, {} evaluations, {:.2f} s ({})\n", r.method,
                     fmt::format("Kx = {:.4g}, Ktheta = {:.4g}, Lc = {:.4g}", r.compliance.kx,
                                 r.compliance.ktheta, r.compliance.lc),
                     r.check.peak_fz, r.check.margin, r.evaluations, r.seconds, r.status);
  return s;
}

}  // namespace dualpeg::io
