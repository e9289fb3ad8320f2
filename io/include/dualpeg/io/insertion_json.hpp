// dualpeg io — the JSON of an insertion run (`dualpeg insert --json`), shared
// with the Python module's dualpeg.insert() so that both give the same object.
//
// {"steps": [{"depth", "offset", "theta", "state": {"active", "mode", "label",
//   "name", "on_chamfer"}, "forces": [{"site", "normal", "tangential", "kind",
//   "slip"}], "wrench": {"fx", "fz", "m"}, "diagram_point": {"x", "y"} | null,
//   "margin", "support_depth", "sliding", "balance_residual", "reason",
//   "event", "min_gap"}],
//  "summary": {"outcome", "depth", "peak_fz", "fz_unbounded_at_end", "phases",
//   "reason", "ipopt_solves", "event_solves", "reversed_slips"},
// The final step of a jam or wedge (sliding false) is no equilibrium: its
// "fz", forces' "normal", "tangential", "slip" and "balance_residual" are
// null, and "reason" says why (insertion.hpp).
//  "input": {"geometry", "holes", "chamfer", "compliance", "error"}}
#pragma once

#include <nlohmann/json.hpp>

#include "dualpeg/insertion.hpp"

namespace dualpeg::io {

nlohmann::json insertion_json(const InsertionProblem& p, const InsertionResult& r);

}  // namespace dualpeg::io
