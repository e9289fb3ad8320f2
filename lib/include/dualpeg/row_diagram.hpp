// dualpeg — the jamming diagram of a row's contact state (issue 23): the state
// a row of N pegs reaches at a depth, as the paper's model of sliding contacts
// (equilibrium.hpp) takes it, its two tilts' sliding lines and the slide region.
//
// The contacts are the small-angle ones of contacts.hpp, written for any N: a
// site of peg i sits at x = x_i − r_i (left flank) or x_i + r_i (right flank) in
// P, at z = 0 (tip) or z = −l (mouth); its normal is along x, towards the peg's
// axis: +1 on a left flank, −1 on a right one (the wall pushes the flank away
// from it; row.hpp's site_state gives the same sign at any tilt). The wrench
// (Fx, Fz, M) is taken at P's origin, and M is normalised by the pegs' mean
// radius (Y = M/(r·Fz)); for two pegs at ∓Sp/2 this is geometry.hpp's O and r.
//
// The diagram of a state, as the paper's of a mode: the line of the state's
// sites for its tilt, and for the other tilt the line of the mirrored sites
// (peg i ↔ peg N+1−i, left ↔ right flank, same level; for two pegs
// contacts.hpp's mirrored), which bound the region together with X = ±1/μ
// (diagram.hpp). For two pegs a state that is one of the paper's modes is that
// mode, with its numbering and force ratios k, q (mode_contacts): the lines
// are mode_line's. Any other state of one or two sites gives its line
// untied: one site the vertical X = x, two sites the line their two normal
// forces span. A state of three or more sites that is not a paper mode is
// refused: its normal forces are not tied by any known ratio, so its equilibria
// fill a region, not a line, and no choice of ties would be the paper's.
//
// Typical use:
//   RowDepthStates at = states_at_depth(row, f, l);
//   RowStateDiagram d = row_state_diagram(row, f, l, at.tilts[0].state, {k, q});
//   Verdict v = classify(d.region, d.r, {fx, fz, m});
#pragma once

#include <optional>
#include <vector>

#include "dualpeg/diagram.hpp"
#include "dualpeg/row.hpp"

namespace dualpeg {

// A site as the equilibrium model's small-angle contact (the file comment), untied.
PlacedContact place(const Row& row, double l, RowSite s);

// The mirrored site of a row of `pegs` pegs: peg i ↔ peg N+1−i, left ↔ right flank.
RowSite mirrored(RowSite s, int pegs);
RowSiteSet mirrored(RowSiteSet set, int pegs);

// The radius that normalises M: the pegs' mean radius (two pegs: Geometry::r()).
double moment_radius(const Row& row);

// The diagram of a state reached (row.hpp: state_reached) at depth l.
struct RowStateDiagram {
  std::optional<Mode> mode;        // the paper's mode (two pegs), as the state's
  RowSiteSet sites_plus, sites_minus;  // the sites of each tilt's line
  SlidingLine plus, minus;
  Region region;                   // both lines and X = ±1/μ
  double r = 0;                    // moment_radius
};
// Throws InputError, naming the depth, the tilt and the state ("at depth 2, tilt
// +: contact at a + b + c") and saying why, when the state has no line: a tilt
// limit other than a contact, no site, three or more sites that are not a
// paper mode, or sites whose forces put no constraint on M. kq ties a paper
// mode's contacts only (the caller refuses ratios a state does not have).
// Validates the row, μ and l > 0.
RowStateDiagram row_state_diagram(const Row& row, Friction f, double l, const RowState& st,
                                  ForceRatios kq = {});

}  // namespace dualpeg
