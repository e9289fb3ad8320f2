// dualpeg CLI — the contact mode of `diagram` and `classify` when the holes are
// given: --mode auto (the default with holes) takes it from the parts.
//
// Without holes (--D, --R1 --R2 or the file's D, R1, R2) nothing changes: --mode
// is required and the paper's Sp/Sh condition is enforced (options.hpp). With
// holes, the state at the geometry's depth l and the tilt sign --tilt-sign
// (default +) is found from the exact kinematics (states.hpp): --mode auto
// takes its paper mode (a state that is not one of the paper's modes is
// refused, naming it and pointing to `dualpeg states`), and an explicit --mode
// that differs is refused with both named. The wedging report then uses the
// exact contacts of the state found for each tilt sign at its largest tilt.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "dualpeg/io/parts_file.hpp"
#include "dualpeg/io/row_diagram_run.hpp"
#include "dualpeg/io/wedging_report.hpp"
#include "dualpeg/row_diagram.hpp"
#include "dualpeg/state_wedging.hpp"
#include "support/options.hpp"

namespace dualpeg::cli {

struct ModeOptions {
  std::string mode;            // a mode name, "auto", or empty (auto with holes)
  std::string tilt_sign = "+";
};
// --mode MODE|auto and --tilt-sign +|-.
void add_mode_options(CLI::App& cmd, ModeOptions& o);

struct ResolvedParts {
  Mode mode;
  Geometry g;
  std::optional<Holes> holes;
  // With holes: per tilt sign the state at the largest tilt and its wedging.
  std::optional<ModeWedging> exact_wedging;
  std::string state_text;  // "at depth 5, tilt +: two-point outer contact (paper §2.3)"
};
ResolvedParts resolve_mode_and_parts(const ModeOptions& m, const GeometryOptions& g);

// With --parts FILE --depth L (any number of pegs): the state the row reaches
// at L for --tilt-sign and its diagram (io/row_diagram_run.hpp: the mode and
// the ratios taken or refused there). --mode is auto or left out, or a paper
// mode's name; --k, --q as resolve_ratios parses them. A dual-peg geometry
// option beside --parts is refused first (resolve_row).
using ResolvedRow = RowDiagramRun;
ResolvedRow resolve_row_state(const ModeOptions& m, const std::string& parts_file,
                              const GeometryOptions& g, std::optional<double> depth,
                              const RatioOptions& ratios);

}  // namespace dualpeg::cli
