#include "dualpeg/io/row_diagram_run.hpp"

#include <fmt/format.h>

#include "dualpeg/errors.hpp"

namespace dualpeg::io {

bool RowDiagramRun::other_tilt_drawn() const {
  const RowTiltState& o = other_tilt();
  return o.state.limit == TiltLimit::Contact &&
         o.state.active == (tilt == Tilt::Plus ? diagram.sites_minus : diagram.sites_plus);
}

RowDiagramRun row_diagram_run(PartsFile parts, double depth, Tilt tilt, const RowDiagramAsk& ask) {
  if (!(depth > 0)) throw InputError(fmt::format("depth must be > 0 (got {})", depth));
  RowDiagramRun out;
  out.parts = std::move(parts);
  out.depth = depth;
  out.tilt = tilt;
  const int pegs = out.parts.row.size();
  if (ask.mode && pegs != 2)
    throw InputError(fmt::format("{} {}: the paper's modes are of two pegs, the parts have {}; give auto (or "
                                 "leave it out) with parts",
                                 ask.mode_name, mode_name(*ask.mode), pegs));
  out.at = states_at_depth(out.parts.row, out.parts.friction, depth);
  const RowTiltState& st = out.at.tilts[tilt == Tilt::Plus ? 0 : 1];
  out.state_text = fmt::format("at depth {}, tilt {}: {}", depth, tilt_sign(tilt), st.name);
  if (ask.mode && st.state.mode != ask.mode)
    throw InputError(fmt::format("{} {} contradicts the parts: {}", ask.mode_name, mode_name(*ask.mode),
                                 out.state_text));
  // A ratio the state does not have would be ignored: refused (options.hpp's resolve_ratios).
  const std::optional<Mode> m = st.state.mode;
  const auto refuse = [&](const std::string& name, const char* ratio, const char* who) {
    if (m)
      throw InputError(fmt::format("{}: {} contact has no force ratio {} ({})", name, mode_name(*m), ratio, who));
    throw InputError(fmt::format("{}: {}: this state has no force ratio (only the paper's three- and four-point "
                                 "contact have)",
                                 name, out.state_text));
  };
  if (ask.k && !(m && mode_uses_k(*m))) refuse(ask.k_name, "k", "only three- and four-point contact have");
  if (ask.q && !(m && mode_uses_q(*m))) refuse(ask.q_name, "q", "only four-point contact has");
  out.kq = {ask.k.value_or(1.0), ask.q.value_or(1.0)};
  for (auto [name, v] : {std::pair{&ask.k_name, out.kq.k}, std::pair{&ask.q_name, out.kq.q}})
    if (std::isnan(v) || v < 0) throw InputError(fmt::format("{} must be >= 0 (inf allowed); got {}", *name, v));
  out.diagram = row_state_diagram(out.parts.row, out.parts.friction, depth, st.state, out.kq);
  out.exact_wedging = ModeWedging{out.at.tilts[0].wedging.result, out.at.tilts[1].wedging.result};
  return out;
}

}  // namespace dualpeg::io
