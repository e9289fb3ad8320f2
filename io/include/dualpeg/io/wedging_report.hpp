// dualpeg io — how wedging is reported: the JSON object and the text of the
// `wedge` subcommand and the wedging line of `diagram` and `classify`.
//
// Without holes, a mode's wedging is judged on its small-angle contacts
// (wedging.hpp: mode_friction_contacts), for both tilts; the mode can wedge
// when either tilt can.
#pragma once

#include <nlohmann/json.hpp>
#include <span>
#include <string>

#include "dualpeg/wedging.hpp"

namespace dualpeg::io {

// {"possible": bool, "reason": "...", "witness": [{"site", "normal", "tangential"}]}
// (witness empty when not possible).
nlohmann::json wedging_json(const WedgingResult& r);

// Wedging of a mode at small angle, both tilts.
struct ModeWedging {
  WedgingResult plus, minus;
  bool possible() const { return plus.possible || minus.possible; }
  // The reason of a tilt that wedges ("tilt +: …"), else of tilt "+".
  std::string reason() const;
};
ModeWedging mode_wedging(Mode m, const Geometry& g);

// {"possible": bool, "contacts": "small-angle", "reason": "...",
//  "tilts": [{"tilt": "+", "possible", "reason", "witness"}, {"tilt": "-", ...}]}
nlohmann::json wedging_json(const ModeWedging& w);

// "wedging possible at this depth: ..." / "no wedging at this depth" — the
// words after a verdict; `slide` adds that the verdict does not guarantee motion.
std::string wedging_words(const ModeWedging& w, bool slide);

}  // namespace dualpeg::io
