// One sample of a tolerance study: its outcome by the definitions of tolerance.hpp.
#include <cmath>
#include <limits>
#include <span>

#include "dualpeg/tolerance.hpp"
#include "dualpeg/wedging.hpp"

namespace dualpeg {

// The names, in the enumerations' order (tolerance.hpp).
std::string_view outcome_name(Outcome o) {
  static constexpr std::array<std::string_view, kOutcomes> names = {
      "does-not-enter", "inserted", "two-point", "jams", "wedges"};
  return names[static_cast<std::size_t>(index(o))];
}
std::string_view verdict_name(InsertionVerdict v) {
  static constexpr std::array<std::string_view, kInsertionVerdicts> names = {
      "does-not-enter", "inserted", "jammed", "wedged", "solver-failed"};
  return names[static_cast<std::size_t>(index(v))];
}
std::string_view no_entry_name(NoEntry r) {
  static constexpr std::array<std::string_view, kNoEntryReasons + 1> names = {"none", "parts", "offset",
                                                                              "tilt"};
  return names[static_cast<std::size_t>(r)];
}

Geometry sample_geometry(const SampleInputs& in) {
  Geometry g;
  g.sp = in[Input::Sp];
  g.sh = in[Input::Sh];
  g.r1 = in[Input::R1Peg];
  g.r2 = in[Input::R2Peg];
  g.friction.mu = in[Input::Mu];
  g.l = in[Input::Depth];
  return g;
}
Holes sample_holes(const SampleInputs& in) { return {in[Input::R1Hole], in[Input::R2Hole]}; }

bool sites_can_wedge(const Parts& g, const Holes& h, Friction f, const Pose& pose, SiteSet active) {
  // The exact contacts at the pose (names left empty: no allocation on the hot path).
  std::array<FrictionContact, 8> cs;
  std::size_t n = 0;
  for (Site s : kAllSites)
    if (active.contains(s)) {
      const SiteState at = site_state(g, h, pose, s);
      cs[n].p = at.p_OC;
      cs[n].n = at.n;
      cs[n].mu = f.mu;
      ++n;
    }
  if (n < 2) return false;  // one contact cannot balance itself
  if (n == 2) return two_contact_wedging(cs[0], cs[1]);
  return wedging_possible(std::span<const FrictionContact>(cs.data(), n));
}

namespace {

// Whether the wrench (X, Y) jams the two-point state: outside the slide region
// of its sliding line (jam side) or beyond the one-point limits |X| = 1/μ
// (docs/design.md, Whitney's reading). The paper's small-angle model at depth l.
bool wrench_jams(const Geometry& g, SiteSet active, Tilt tilt, double X, double Y) {
  if (std::abs(X) > 1 / g.friction.mu) return true;
  State st;
  st.active = active;
  st.tilt = tilt;
  for (Mode m : kAllModes)
    if (mode_sites(m, tilt) == active) st.mode = m;
  const auto line = state_line(st, g);
  if (!line) return false;  // no line (one site or an unknown split): nothing says it jams
  const double side = line->vertical ? X - line->x : Y - line->at(X);
  return line->jam_side * side > 0;
}

// Why the sample's parts do not enter at its tilt and offset, or None: parts
// that cannot be made or do not fit untilted (parts.hpp: fit_fault), then the
// entry window at the depth where both tip corners are just inside.
NoEntry entry(const Study& st, const Geometry& g, const Holes& h, double theta, double eps0) {
  // The pegs' own rules (geometry.hpp: validate), then the holes'.
  if (!(g.r1 > 0 && g.r2 > 0 && g.sp >= g.r1 + g.r2) || fit_fault(g, h) != FitFault::None)
    return NoEntry::Parts;
  const double scale = g.sh + h.R1 + h.R2;
  const double l_entry =
      std::sin(std::abs(theta)) * (g.sp / 2 + (theta >= 0 ? g.r2 : g.r1)) + 1e-9 * scale;
  double lo = -std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& b : offset_bounds(g, h, l_entry, theta)) {
    if (b.lower) lo = std::max(lo, b.x0_bound);
    else hi = std::min(hi, b.x0_bound);
  }
  if (!(lo <= hi)) return NoEntry::Tilt;
  if (eps0 < lo - st.capture || eps0 > hi + st.capture) return NoEntry::Offset;
  return NoEntry::None;
}

// The outcome of a sample whose two-point contact `fd` forms before its target depth.
void two_point_outcome(const Study& st, const SampleInputs& in, const Geometry& g, const Holes& h,
                       const FormingDepth& fd, SampleResult& out) {
  const double theta = in[Input::Theta0];
  out.two_point = true;
  out.depth = fd.l;
  out.active = fd.active;
  out.can_wedge = sites_can_wedge(g, h, g.friction, Pose{fd.x0, fd.l, theta}, fd.active);
  if (out.can_wedge) {
    out.outcome = Outcome::Wedges;
    out.wedging_free_depth = fd.l;
  } else if (st.has_wrench) {
    out.outcome = wrench_jams(Geometry{g, g.friction, fd.l}, fd.active, theta > 0 ? Tilt::Plus : Tilt::Minus,
                              in[Input::WrenchX], in[Input::WrenchY])
                      ? Outcome::Jams
                      : Outcome::TwoPoint;
  } else {
    out.outcome = Outcome::TwoPoint;
  }
}

}  // namespace

SampleResult evaluate(const Study& st, const SampleInputs& in) {
  SampleResult out;
  const Geometry g = sample_geometry(in);
  const Holes h = sample_holes(in);
  const double theta = in[Input::Theta0];
  out.no_entry = entry(st, g, h, theta, in[Input::Eps0]);
  if (out.no_entry != NoEntry::None) return out;
  out.wedging_free_depth = g.l;
  out.outcome = Outcome::Inserted;
  if (theta == 0) return out;  // an untilted pair fits at every depth
  const FormingDepth fd = forming_depth(g, h, theta);
  if (!fd.exists) {
    // Entry fitted but the pair gets stuck before both pegs are in (only a hair
    // past l_entry): it does not enter.
    out.outcome = Outcome::DoesNotEnter;
    out.no_entry = NoEntry::Tilt;
    out.wedging_free_depth = 0;
    return out;
  }
  if (fd.l < g.l) two_point_outcome(st, in, g, h, fd, out);  // else the target depth comes first
  return out;
}

}  // namespace dualpeg
