// dualpeg CLI — `dualpeg states`: the contact states of real parts at a depth
// (or over a depth range) and the JSON of them; shared with the Python
// module's dualpeg.states() so that both give the same object.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "dualpeg/state_wedging.hpp"
#include "dualpeg/states.hpp"

namespace dualpeg::cli {

using TiltResult = TiltState;
using DepthResult = DepthStates;

struct StatesResult {
  Geometry g;
  Holes h;
  std::vector<DepthResult> depths;  // one for --depth, N for --depth-range
  std::optional<FitInterval> fit;   // --tilt
  std::optional<FormingState> forming;  // --tilt: where pegs at that tilt get stuck
  std::array<std::vector<TwoPointOnset>, 2> onsets;  // per tilt sign (--depth only)
  double tilt = 0;
  bool range = false;
  double range_lo = 0, range_hi = 0;
};

// At one depth (states.hpp: states_at_depth, wedging_onsets per tilt sign),
// with a tilt also the fit interval there and where pegs at that tilt get
// stuck (forming_state). The caller has validated the parts and the numbers.
StatesResult states_at(const Geometry& g, const Holes& h, double depth, std::optional<double> tilt);
// Over [lo, hi] in `samples` depths (sweep_depths).
StatesResult states_over(const Geometry& g, const Holes& h, double lo, double hi, int samples);

// {"possible", "reason", "contacts": [{"name", "p", "n", "mu"}], "witness"} of
// the exact contacts of a state.
nlohmann::json wedging_json(const StateWedging& w);

// The JSON of `dualpeg states --json`: {"geometry", "depth", "tilts", "fit",
// "forming", "wedging_onsets"} or {"geometry", "depth_range", "samples"}.
nlohmann::json states_json(const StatesResult& r);

}  // namespace dualpeg::cli
