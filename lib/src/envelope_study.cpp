// The envelope study (envelope.hpp: envelope_study): the references, the
// solver sweeps with the Ipopt → NLopt fallback, the guaranteed region, the
// worst case and the fan, as `dualpeg envelope` and Python's envelope() run it.
// Also the words of the envelope's options, one table each.
#include <algorithm>
#include <array>
#include <cmath>
#include <fmt/format.h>
#include <utility>

#include "dualpeg/envelope.hpp"
#include "dualpeg/errors.hpp"
#include "dualpeg/parse.hpp"
#include "dualpeg/vocabulary.hpp"

namespace dualpeg {
namespace {

constexpr Vocabulary<Solver, 2> kSolverWords{{{Solver::Ipopt, "ipopt"}, {Solver::NLopt, "nlopt"}}};
constexpr Vocabulary<EnvelopeSolvers, 3> kSolversWords{
    {{EnvelopeSolvers::Ipopt, "ipopt"}, {EnvelopeSolvers::NLopt, "nlopt"}, {EnvelopeSolvers::Both, "both"}}};
constexpr Vocabulary<NloptGlobal, 2> kNloptGlobalWords{
    {{NloptGlobal::DirectL, "direct-l"}, {NloptGlobal::MlslLds, "mlsl"}}};
static_assert(in_enum_order(kSolverWords) && in_enum_order(kSolversWords) && in_enum_order(kNloptGlobalWords));

// The grid reference's points per free coordinate: its size is budgeted so
// that it costs about what a solver sweep does (2e7 line evaluations), never
// less than the box corners.
int grid_points_for(const EnvelopeProblem& p, int samples) {
  int free = 0;
  for (const auto& r : p.share_box()) free += r.degenerate() ? 0 : 1;
  const double budget = std::min(20000.0, 2e7 / samples);
  return free == 0 ? 1 : std::max(2, static_cast<int>(std::floor(std::pow(budget, 1.0 / free) + 1e-9)));
}

}  // namespace

std::string_view solver_name(Solver s) { return name_of(kSolverWords, s); }

NloptGlobal parse_nlopt_global(std::string_view name, std::string_view field) {
  return parse_word(kNloptGlobalWords, name, field);
}

EnvelopeSolvers parse_envelope_solvers(std::string_view name, std::string_view field) {
  return parse_word(kSolversWords, name, field);
}

EnvelopeStudy envelope_study(const EnvelopeProblem& p, const EnvelopeStudyOptions& o) {
  const auto stage = [&](const std::string& what) {
    if (o.on_stage) o.on_stage(what);
  };
  EnvelopeStudy st;
  // Solve, then compare with the references (no optimiser).
  if (o.references) {
    stage("structure reference");
    st.structure = reference_envelope(p, o.samples, Reference::Structure);
    st.grid_points = grid_points_for(p, o.samples);
    stage("grid reference");
    st.grid = reference_envelope(p, o.samples, Reference::Grid, st.grid_points);
  }
  bool nlopt_wanted = o.solvers != EnvelopeSolvers::Ipopt;
  for (Solver s : {Solver::Ipopt, Solver::NLopt}) {
    if (s == Solver::Ipopt ? o.solvers == EnvelopeSolvers::NLopt : !nlopt_wanted) continue;
    stage(fmt::format("{} sweep", solver_name(s)));
    EnvelopeOptions eo = o.solve;
    eo.solver = s;
    SolverRun run;
    run.solver = s;
    try {
      run.envelope = compute_envelope(p, o.samples, eo);
    } catch (const SolverError& e) {
      // Ipopt is the exact-Hessian option; when it does not converge (e.g.
      // four-point, k, q in 0:inf, mu in 0.01:10), NLopt answers, said so.
      if (s != Solver::Ipopt) throw;
      st.notes.push_back(fmt::format("Ipopt failed ({}); the envelope is NLopt's", e.what()));
      if (o.on_note) o.on_note(st.notes.back());
      nlopt_wanted = true;
      continue;
    }
    const double nan = std::nan("");
    run.deviation = o.references ? max_deviation(run.envelope, st.structure) : nan;
    run.deviation_grid = o.references ? max_deviation(run.envelope, st.grid) : nan;
    st.runs.push_back(std::move(run));
  }
  stage("guaranteed region and worst case");
  st.region = guaranteed_region(p, st.envelope());
  st.worst = worst_case(p);
  st.fan_q = p.uses_q() ? p.box().q->lo : 1.0;
  std::vector<ForceRatios> ratios;
  for (double k : o.fan_k) ratios.push_back({k, st.fan_q});
  st.fan_geometry = p.geometry_at(p.mu_lo());
  st.fan = fan(p.mode(), st.fan_geometry, ratios, Tilt::Plus);
  return st;
}

}  // namespace dualpeg
