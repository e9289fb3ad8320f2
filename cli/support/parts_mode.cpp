#include "support/parts_mode.hpp"

#include <fmt/format.h>

#include "dualpeg/errors.hpp"
#include "dualpeg/vocabulary.hpp"

namespace dualpeg::cli {
namespace {

// --tilt-sign's words (sites.hpp: Tilt).
constexpr Vocabulary<Tilt, 2> kTiltSigns = {{{Tilt::Plus, "+"}, {Tilt::Minus, "-"}}};
static_assert(in_enum_order(kTiltSigns));

}  // namespace

void add_mode_options(CLI::App& cmd, ModeOptions& o) {
  cmd.add_option("--mode", o.mode,
                 "one-point, two-point-inner, two-point-outer, three-point-outer, "
                 "three-point-inner, four-point, or auto (from the parts; needs the holes, "
                 "the default when they are given)")
      ->type_name("MODE");
  cmd.add_option("--tilt-sign", o.tilt_sign,
                 "with holes: the tilt sign whose state --mode auto takes (+ or -, default +)")
      ->type_name("+|-");
}

ResolvedParts resolve_mode_and_parts(const ModeOptions& m, const GeometryOptions& go) {
  const bool holes_given = go.hole_d || go.hole_r1 || go.hole_r2 || [&] {
    if (go.file.empty()) return false;
    std::optional<Holes> h;
    read_geometry_file(go.file, &h);
    return h.has_value();
  }();
  const Tilt chosen = parse_word(kTiltSigns, m.tilt_sign, "--tilt-sign");
  ResolvedParts out;
  if (!holes_given) {
    if (m.mode.empty()) throw InputError("--mode is required (or give the holes: --D or --R1 --R2)");
    if (m.mode == "auto")
      throw InputError("--mode auto needs the holes (--D or --R1 --R2, or D / R1, R2 in the file)");
    out.mode = parse_mode(m.mode);
    out.g = resolve_geometry(go, out.mode);
    return out;
  }
  const std::optional<Mode> asked =
      m.mode.empty() || m.mode == "auto" ? std::nullopt : std::optional<Mode>(parse_mode(m.mode));
  const PartsSpec parts = resolve_parts(go, asked.value_or(Mode::TwoPointOuter));
  out.g = parts.g;
  out.holes = parts.holes;
  const DepthStates at = states_at_depth(out.g, *out.holes, out.g.friction, out.g.l);
  const TiltState& st = at.tilts[chosen == Tilt::Plus ? 0 : 1];
  // "at depth 5, tilt +: two-point outer contact (paper §2.3)"; the state's
  // name may be a sentence ("the right peg leaves its hole …").
  out.state_text = fmt::format("at depth {}, tilt {}: {}", out.g.l, tilt_sign(chosen), st.state.name);
  if (!st.state.mode)
    throw InputError(fmt::format(
        "{}, not one of the paper's modes (see `dualpeg states`, which gives its line)",
        out.state_text));
  if (asked && *asked != *st.state.mode)
    throw InputError(fmt::format("--mode {} contradicts the parts: {}", mode_name(*asked),
                                 out.state_text));
  out.mode = *st.state.mode;
  out.exact_wedging = ModeWedging{at.tilts[0].wedging.result, at.tilts[1].wedging.result};
  return out;
}

ResolvedRow resolve_row_state(const ModeOptions& m, const std::string& parts_file,
                              const GeometryOptions& go, std::optional<double> depth,
                              const RatioOptions& ratios) {
  PartsFile parts = resolve_row(parts_file, go);  // first: a dual-peg option beside --parts is refused
  if (!depth) throw InputError("--parts needs --depth L");
  if (!(*depth > 0)) throw InputError(fmt::format("--depth must be > 0 (got {})", *depth));
  RowDiagramAsk ask;
  ask.mode_name = "--mode", ask.k_name = "--k", ask.q_name = "--q";
  if (!m.mode.empty() && m.mode != "auto") ask.mode = parse_mode(m.mode);
  if (ratios.k) ask.k = parse_ratio(*ratios.k, "--k");
  if (ratios.q) ask.q = parse_ratio(*ratios.q, "--q");
  return row_diagram_run(std::move(parts), *depth, parse_word(kTiltSigns, m.tilt_sign, "--tilt-sign"), ask);
}

}  // namespace dualpeg::cli
