// dualpeg io — the diagram of the state a row reaches (row_diagram.hpp), from
// what a front end is given: `dualpeg diagram --parts` and `classify --parts`,
// and the Python module's dualpeg.diagram(parts=...), so that both choose the
// state, take or refuse the mode and the ratios, and word it alike.
//
// The state is the one states_at_depth finds at the depth for the tilt sign.
// A mode asked for is taken when it is that state's paper mode (two pegs) and
// refused otherwise, both named; for more or fewer pegs than two any mode is
// refused. A ratio goes with a paper mode that has it (modes.hpp: mode_uses_k,
// mode_uses_q) and is refused for any other state. The wedging is the exact
// contacts' of each tilt sign's state, as `diagram --mode auto` with holes.
#pragma once

#include <optional>
#include <string>

#include "dualpeg/io/parts_file.hpp"
#include "dualpeg/io/wedging_report.hpp"
#include "dualpeg/row_diagram.hpp"

namespace dualpeg::io {

// What was asked, and the names the messages give it ("--k" or "k").
struct RowDiagramAsk {
  std::optional<Mode> mode;
  std::optional<double> k, q;
  std::string mode_name = "mode", k_name = "k", q_name = "q";
};

struct RowDiagramRun {
  PartsFile parts;
  double depth = 0;
  Tilt tilt = Tilt::Plus;
  RowDepthStates at;
  std::string state_text;  // "at depth 1, tilt -: contact at peg2.left.tip + peg3.right.mouth"
  ForceRatios kq;
  RowStateDiagram diagram;
  ModeWedging exact_wedging;
  // The state the other tilt sign reaches at the depth, and whether it is the
  // one its line is drawn for (the mirrored sites).
  const RowTiltState& other_tilt() const { return at.tilts[tilt == Tilt::Plus ? 1 : 0]; }
  bool other_tilt_drawn() const;
};

// Throws InputError (naming the option, or the state as row_state_diagram
// does) as the file comment says; validates depth > 0 and the ratios.
RowDiagramRun row_diagram_run(PartsFile parts, double depth, Tilt tilt, const RowDiagramAsk& ask = {});

}  // namespace dualpeg::io
