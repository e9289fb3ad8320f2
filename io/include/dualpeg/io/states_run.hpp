// dualpeg io — `dualpeg states`: the contact states of real parts at a depth
// (or over a depth range) and the JSON of them; shared with the Python
// module's dualpeg.states() so that both give the same object.
#pragma once

#include <array>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dualpeg/io/parts_file.hpp"
#include "dualpeg/row.hpp"
#include "dualpeg/state_wedging.hpp"
#include "dualpeg/states.hpp"

namespace dualpeg::io {

using TiltResult = TiltState;
using DepthResult = DepthStates;

struct StatesResult {
  Geometry g;
  Holes h;
  DepthResult at;                   // the states at the depth
  std::optional<FitInterval> fit;   // --tilt
  std::optional<FormingState> forming;  // --tilt: where pegs at that tilt get stuck
  std::array<std::vector<TwoPointOnset>, 2> onsets;  // per tilt sign
  double tilt = 0;
};

// At one depth (states.hpp: states_at_depth, wedging_onsets per tilt sign),
// with a tilt also the fit interval there and where pegs at that tilt get
// stuck (forming_state). The caller has validated the parts and the numbers.
StatesResult states_at(const Geometry& g, const Holes& h, double depth, std::optional<double> tilt);

// The depths a sweep may take, in every front end. The command line streams
// the sweep (its memory does not grow with the count), but Python returns it
// as one object of about 4 KB a depth, and 10^5 depths are finer than any map
// needs (a finer look: a narrower range).
inline constexpr long kMinSweepSamples = 2, kMaxSweepSamples = 100'000;
// Throws InputError "<what> must be a whole number from 2 to 100000 (got N)"
// outside that range (the words of the command line's parse_count).
void require_sweep_samples(long samples, std::string_view what);

// The JSON of `dualpeg states --json` at one depth: {"geometry", "depth",
// "tilts", "fit", "forming", "wedging_onsets"}.
nlohmann::json states_json(const StatesResult& r);

// The JSON of a sweep, {"geometry", "depth_range", "samples": [{"depth",
// "tilts"}]}, in pieces so that it can be written as the depths come:
// sweep_json_head, then sweep_json_sample for each depth (first = the first
// one), then kSweepJsonTail give the text nlohmann's dump(2) of the whole
// object would (the same bytes, tested).
std::string sweep_json_head(const Geometry& g, const Holes& h, double lo, double hi);
std::string sweep_json_sample(const DepthResult& d, bool first);
inline constexpr std::string_view kSweepJsonTail = "\n  ]\n}";
// The whole text at once (Python): the depths are dropped as they are written.
std::string sweep_json(const Geometry& g, const Holes& h, double lo, double hi, int samples);

// {"possible", "reason", "contacts": [{"name", "p", "n", "mu"}], "witness"} of
// the exact contacts of a state.
nlohmann::json wedging_json(const StateWedging& w);

// `dualpeg states --parts FILE`: any number of pegs in a row (row.hpp). The
// same keys per tilt sign as above — "theta_max", "offset", "active" (the
// general site names, peg by peg), "mode" (the paper's, N = 2 only, else
// null), "name", "limit", "wedging" — but no "line" (the paper's sliding
// lines are written for two pegs), and no "wedging_onsets" (not yet written
// for rows); "forming" with --tilt as above, plus its closing pair "bound".
// "parts" replaces "geometry": {"mu", "pegs": [{"x", "r"}], "holes": [{"x",
// "R", "c", "chamfer", "chamfer_angle"}]}, c = R − r.
struct RowStatesResult {
  PartsFile parts;
  RowDepthStates at;
  std::optional<RowFit> fit;              // --tilt
  std::optional<RowFormingState> forming;  // --tilt ≠ 0: where pegs at that tilt get stuck
  double tilt = 0;
};
// The caller has validated the parts (read_parts_file does) and the numbers.
RowStatesResult row_states_at(const PartsFile& parts, double depth, std::optional<double> tilt);
nlohmann::json row_states_json(const RowStatesResult& r);
// The "parts" object above; its "note" that the mouths are taken sharp unless
// the command uses the chamfers (insert).
nlohmann::json row_parts_json(const PartsFile& parts, bool chamfers_used = false);
// A set's site names in index order (row.hpp), as a JSON array.
nlohmann::json row_sites_json(RowSiteSet set);
// A sweep's JSON {"depth_range", "parts", "samples": [{"depth", "tilts"}]} in
// pieces, as sweep_json_head, sweep_json_sample, kSweepJsonTail above.
std::string row_sweep_json_head(const PartsFile& parts, double lo, double hi);
std::string row_sweep_json_sample(const RowDepthStates& d, bool first);
std::string row_sweep_json(const PartsFile& parts, double lo, double hi, int samples);
// Chamfers are data for the insertion; states treat every mouth as sharp
// (row.hpp). When the file gives one, the output says so with this note.
inline constexpr const char* kSharpMouthsNote =
    "the holes' chamfers are not used here: the states take every mouth edge as sharp";
bool has_chamfer(const Row& row);

}  // namespace dualpeg::io
