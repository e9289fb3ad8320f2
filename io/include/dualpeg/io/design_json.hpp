// dualpeg io — the JSON and the text report of a compliance design
// (`dualpeg design`, design.hpp's design_study), shared with the Python
// module's dualpeg.design() so that both give the same object.
//
// {"feasible", "compliance": {"kx", "ktheta", "lc"}, "chosen_by", "peak_fz",
//  "margin", "worst": SCENARIO, "best_margin", "objective",
//  "solvers": [RUN + {"excess_over_reference"}], "reference": RUN,
//  "input": {"geometry", "holes", "chamfer", "error_box", "mu_range", "bounds",
//            "depth_max", "steps", "box_points", "mu_points"}}
// RUN: {"method", "status", "compliance", "corners": EVALUATION, "check":
//   EVALUATION, "feasible", "best_margin", "evaluations", "seconds"};
// EVALUATION: {"peak_fz", "margin", "feasible", "failures", "worst": SCENARIO};
// SCENARIO: {"eps0", "theta0", "mu", "outcome", "depth", "peak_fz", "margin"[, "failure"]}.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "dualpeg/design.hpp"

namespace dualpeg::io {

// `given`: the geometry as the user gave it, echoed as "input.geometry" (its μ
// and l are not the design's, which uses the μ range and the end depth). For
// a row (d.row, design --parts) "input.parts" instead of "geometry", "holes"
// and "chamfer" (states_run.hpp's row_parts_json, μ from given.friction: the
// file's).
nlohmann::json design_json(const Geometry& given, const DesignProblem& d, const DesignStudy& st);

// "feasible: Kx = …" (or "no compliance in the bounds works: …"), the worst
// case, and one line per run.
std::string design_report(const DesignStudy& st);

}  // namespace dualpeg::io
