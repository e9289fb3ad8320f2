#include "dualpeg/io/insertion_json.hpp"

#include <fmt/format.h>

#include <numbers>
#include <optional>
#include <string>

#include "dualpeg/io/json.hpp"
#include "dualpeg/io/parts_file.hpp"
#include "dualpeg/io/states_run.hpp"

namespace dualpeg::io {

namespace {

// The steps and the summary, either naming; `words` gives a state's "name".
template <class Sites, class Words>
nlohmann::json run_json(const BasicInsertionResult<Sites>& r, Words words) {
  nlohmann::json steps = nlohmann::json::array();
  for (const BasicInsertionStep<Sites>& s : r.steps) {
    nlohmann::json active = nlohmann::json::array(), forces = nlohmann::json::array(),
                   chamfer = nlohmann::json::array();
    for (const BasicSiteForce<Sites>& f : s.forces) {
      active.push_back(site_name(f.site));
      if (f.kind == ChamferKind::ChamferFace) chamfer.push_back(site_name(f.site));
      // A stuck step is no equilibrium: its sites touch but carry no forces (insertion.hpp).
      const auto force = [&s](double v) { return s.sliding ? nlohmann::json(v) : nlohmann::json(nullptr); };
      forces.push_back({{"site", site_name(f.site)}, {"normal", force(f.normal)},
                        {"tangential", force(f.tangential)}, {"kind", chamfer_kind_name(f.kind)},
                        {"slip", force(f.slip)}});
    }
    nlohmann::json j = {
        {"depth", s.pose.l},
        {"offset", s.pose.x0},
        {"theta", s.pose.theta},
        {"state", {{"active", active},
                   {"mode", s.state.mode && !s.on_chamfer ? nlohmann::json(mode_name(*s.state.mode))
                                                          : nlohmann::json(nullptr)},
                   {"label", s.label},
                   {"name", words(s.state)},
                   {"on_chamfer", chamfer}}},
        {"forces", forces},
        {"wrench", {{"fx", s.wrench[0]},
                    {"fz", s.sliding ? nlohmann::json(s.wrench[1]) : nlohmann::json(nullptr)},
                    {"m", s.wrench[2]}}},
        {"diagram_point", s.diagram_point ? nlohmann::json{{"x", s.diagram_point->x()},
                                                           {"y", s.diagram_point->y()}}
                                          : nlohmann::json(nullptr)},
        {"margin", s.margin ? nlohmann::json(*s.margin) : nlohmann::json(nullptr)},
        {"ratios", {{"k", number(s.ratios.k)}, {"q", number(s.ratios.q)}}},
        {"support_depth", s.support_depth},
        {"sliding", s.sliding},
        {"stable", s.stable ? nlohmann::json(*s.stable) : nlohmann::json(nullptr)},
        {"stage1", s.stage1},
        {"ipopt", s.ipopt},
        {"balance_residual", s.balance_residual ? nlohmann::json(*s.balance_residual) : nlohmann::json(nullptr)},
        {"reason", s.reason.empty() ? nlohmann::json(nullptr) : nlohmann::json(s.reason)},
        {"event", s.event.empty() ? nlohmann::json(nullptr) : nlohmann::json(s.event)},
        {"min_gap", number(s.min_gap)}};
    steps.push_back(std::move(j));
  }
  nlohmann::json phases = nlohmann::json::array();
  for (const Phase& ph : r.phases) phases.push_back({{"state", ph.state}, {"from", ph.from}, {"to", ph.to}});
  nlohmann::json summary = {{"outcome", outcome_name(r.outcome)},
                            {"depth", r.depth},
                            {"peak_fz", r.peak_fz},
                            // a jam or wedge: no push moves the pegs on (insertion.hpp)
                            {"fz_unbounded_at_end", r.outcome != InsertionOutcome::Inserted},
                            {"phases", phases},
                            {"reason", r.reason},
                            {"stage1_solves", r.stats.stage1_solves},
                            {"ipopt_solves", r.stats.ipopt_solves},
                            {"event_solves", r.stats.event_solves},
                            {"unstable_steps", r.stats.unstable_steps},
                            {"reversed_slips", r.stats.reversed_slips}};
  return {{"steps", steps}, {"summary", summary}};
}

nlohmann::json support_json(const Compliance& c, const SupportError& e) {
  return {{"compliance", {{"kx", c.kx}, {"ktheta", c.ktheta}, {"lc", c.lc}}},
          {"error", {{"eps0", e.eps0}, {"theta0", e.theta0}}}};
}

template <class Sites>
std::string run_csv(const BasicInsertionResult<Sites>& r) {
  const auto opt = [](const std::optional<double>& v) { return v ? fmt::format("{:.17g}", *v) : std::string(); };
  const auto quoted = [](const std::string& text) {
    std::string q = "\"";
    for (const char c : text) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  std::string s = "depth,offset,theta,state,fx,fz,m,x,y,margin,stable,event\n";
  for (const BasicInsertionStep<Sites>& st : r.steps)
    s += fmt::format("{:.17g},{:.17g},{:.17g},{},{:.17g},{},{:.17g},{},{},{},{},{}\n", st.pose.l, st.pose.x0,
                     st.pose.theta, quoted(st.label), st.wrench[0],
                     opt(st.sliding ? std::optional(st.wrench[1]) : std::nullopt), st.wrench[2],
                     opt(st.diagram_point ? std::optional(st.diagram_point->x()) : std::nullopt),
                     opt(st.diagram_point ? std::optional(st.diagram_point->y()) : std::nullopt), opt(st.margin),
                     st.stable ? (*st.stable ? "1" : "0") : "", st.event.empty() ? "" : quoted(st.event));
  return s;
}

}  // namespace

nlohmann::json insertion_json(const InsertionProblem& p, const InsertionResult& r) {
  nlohmann::json j = run_json(r, [](const State& st) { return st.name; });
  nlohmann::json input = {
      {"geometry", geometry_json(Geometry{p.parts, p.friction, p.depth_max})},
      {"holes", {{"R1", p.holes.R1}, {"R2", p.holes.R2}}},
      {"chamfer", {{"width", p.chamfer.width}, {"angle_deg", p.chamfer.angle * 180 / std::numbers::pi}}},
  };
  input.update(support_json(p.compliance, p.error));
  j["input"] = std::move(input);
  return j;
}

nlohmann::json insertion_json(const RowInsertionProblem& p, const RowInsertionResult& r) {
  const int pegs = p.row.size();
  nlohmann::json j = run_json(r, [pegs](const RowState& st) { return state_name(st, pegs); });
  nlohmann::json input = {{"parts", row_parts_json(PartsFile{p.row, p.friction}, true)}, {"depth_max", p.depth_max}};
  input.update(support_json(p.compliance, p.error));
  j["input"] = std::move(input);
  return j;
}

std::string insertion_csv(const InsertionResult& r) { return run_csv(r); }
std::string insertion_csv(const RowInsertionResult& r) { return run_csv(r); }

}  // namespace dualpeg::io
