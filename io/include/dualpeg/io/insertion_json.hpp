// dualpeg io — the JSON of an insertion run (`dualpeg insert --json`), shared
// with the Python module's dualpeg.insert() so that both give the same object.
//
// {"steps": [{"depth", "offset", "theta", "state": {"active", "mode", "label",
//   "name", "on_chamfer"}, "forces": [{"site", "normal", "tangential", "kind",
//   "slip"}], "wrench": {"fx", "fz", "m"}, "diagram_point": {"x", "y"} | null,
//   "margin", "support_depth", "sliding", "stable", "balance_residual",
//   "reason", "event", "min_gap"}],
//  "summary": {"outcome", "depth", "peak_fz", "fz_unbounded_at_end", "phases",
//   "reason", "ipopt_solves", "event_solves", "unstable_steps", "reversed_slips"},
// The final step of a jam or wedge (sliding false) is no equilibrium: its
// "fz", forces' "normal", "tangential", "slip", "stable" and
// "balance_residual" are null, and "reason" says why (insertion.hpp).
//  "input": {"geometry", "holes", "chamfer", "compliance", "error"}}
// A row's (insert --parts): the same steps and summary with the general site
// names (row.hpp), "mode" for two pegs, "name" row.hpp's state_name, and
// "input": {"parts" (states_run.hpp's row_parts_json), "depth_max",
// "compliance", "error"}.
#pragma once

#include <nlohmann/json.hpp>

#include "dualpeg/insertion.hpp"

namespace dualpeg::io {

nlohmann::json insertion_json(const InsertionProblem& p, const InsertionResult& r);
nlohmann::json insertion_json(const RowInsertionProblem& p, const RowInsertionResult& r);

// The same steps as CSV (`dualpeg insert --csv`), one line a step:
//   depth,offset,theta,state,fx,fz,m,x,y,margin,stable,event
// state and event quoted (a quote doubled); empty cells where the JSON has
// null (the final jam/wedge step's fz and stable, a step without a diagram
// point or margin, a grid step's event); stable is 1 or 0.
std::string insertion_csv(const InsertionResult& r);
std::string insertion_csv(const RowInsertionResult& r);

}  // namespace dualpeg::io
