// dualpeg — chamfered hole mouths: the exact gap, contact point and normal of
// each of the eight sites when the mouth edges are cut back by a chamfer.
//
// What it is for: a chamfer lets pegs that arrive with a lateral error larger
// than the clearance slide into their holes (Whitney 1982, "chamfer
// crossing"). The insertion solver (insertion.hpp) needs, for every site, a
// smooth signed gap with its contact point and normal; this header supplies
// them for chamfered mouths and hands everything else to parts.hpp.
//
// Geometry (hole frame H of parts.hpp, z down, the top surface at z = 0):
//   Each hole wall x = x_w (σ = −1 for a wall left of its hole's axis, +1 for
//   one right of it: the site's side sign) keeps its vertical part below z = h_c
//   and is cut by a
//   straight chamfer face from the lower edge B = (x_w, h_c) on the wall to the
//   upper edge A = (x_w + σ·W, 0) on the top surface. W is the chamfer's width,
//   α its angle from the hole axis, h_c = W / tan α its height (45°: h_c = W).
//   Every hole mouth carries the same chamfer (the four walls' edges).
//
// Contact kinds of a site (the branch its gap is measured on):
//   Wall         tip corner below B against the vertical wall (parts.hpp)
//   ChamferFace  tip corner above B against the face's line: gap = n·(c − B),
//                n = (−σ·h_c, −W)/|(W, h_c)| (towards the axis and up)
//   MouthEdge    the lower edge B against the peg's side (parts.hpp's mouth
//                site with its mouth plane moved down to z = h_c)
//   Open         a mouth site whose edge B is still below the peg's tip plane:
//                no contact possible there (its tip site is the contact)
// Without a chamfer (W = 0) the kinds are Wall and MouthEdge with B at z = 0:
// exactly parts.hpp.
//
// Limits (stated, not checked per call): the face is a line, so a corner above
// the top surface (z < 0) outside A would be reported as touching the face's
// extension; insertion.hpp refuses errors that land outside the chamfer
// ("does not enter"). The upper edge A against a peg side is not a candidate
// (it needs a tilt steeper than the face, π/2 − α).
//
// Typical use:
//   Chamfer ch{0.5, std::numbers::pi / 4};
//   validate(g, h, ch);
//   ChamferKind k = natural_kind(g, h, ch, pose, site);
//   SiteState s = chamfered_site_state(g, h, ch, pose, site, k);
#pragma once

#include <array>
#include <numbers>
#include <string_view>

#include "dualpeg/parts.hpp"

namespace dualpeg {

struct Chamfer {
  double width = 0;                      // W ≥ 0 (0: sharp mouth edges)
  double angle = std::numbers::pi / 4;   // α, rad, from the hole axis, 0 < α < π/2
  // h_c = W / tan α: depth of the lower edge B below the top surface.
  double height() const;
};

// Throws InputError naming the field: W finite ≥ 0, 0 < α < π/2, and room for
// the two inner chamfers on the wall between the holes: 2·W < Sh − R1 − R2.
void validate(const Parts& g, const Holes& h, const Chamfer& ch);
// That room, stated once: throws InputError "FIELD: width W leaves no wall
// between the holes: ..." unless 2·width < sh − R1 − R2, `where` said after the
// numbers (a tolerance study checks it at its laws' ends).
void require_wall_between_holes(double width, double sh, double R1, double R2,
                                std::string_view field, std::string_view where = {});

enum class ChamferKind { Wall, ChamferFace, MouthEdge, Open };
std::string_view chamfer_kind_name(ChamferKind k);  // "wall", "chamfer-face", "mouth-edge", "open"

// The branch a site is on at a pose (see the file comment): a tip site is on
// the face while its corner is above B (z_H < h_c), a mouth site is Open while
// B is below the tip plane of the pegs (in P, z_P(B) ≥ 0).
ChamferKind natural_kind(const Parts& g, const Holes& h, const Chamfer& ch, const Pose& pose,
                         Site s);
// The signed distance that decides it, continuous in the pose (an event
// function for locating a branch change, insertion.hpp): a tip site's corner
// depth below B, z_H − h_c (≥ 0: Wall; +∞ without a chamfer); a mouth site's
// −z_P(B) (> 0: MouthEdge).
double branch_margin(const Parts& g, const Holes& h, const Chamfer& ch, const Pose& pose, Site s);
// The kind a site of that level is on at that margin (the rule above, stated
// once: row_chamfer.cpp uses it too). A tip: Wall at margin ≥ 0; a mouth:
// MouthEdge at margin > 0.
inline ChamferKind kind_of_margin(Level level, double margin) {
  if (level == Level::Tip) return margin >= 0 ? ChamferKind::Wall : ChamferKind::ChamferFace;
  return margin > 0 ? ChamferKind::MouthEdge : ChamferKind::Open;
}

// The site's state measured on the given branch (for Open: gap = +∞, the rest
// zero). gap_per_x0 = ∂gap/∂x0. n is in P (as parts.hpp) and p_H in H.
SiteState chamfered_site_state(const Parts& g, const Holes& h, const Chamfer& ch,
                               const Pose& pose, Site s, ChamferKind kind);

// The same three with h_c = ch.height() given: for a caller that evaluates
// many sites of one chamfer (insertion_model.hpp computes it once: tan α at
// every site evaluation was a sixth of an insertion's time).
ChamferKind natural_kind(const Parts& g, const Holes& h, const Chamfer& ch, double height,
                         const Pose& pose, Site s);
double branch_margin(const Parts& g, const Holes& h, const Chamfer& ch, double height,
                     const Pose& pose, Site s);
SiteState chamfered_site_state(const Parts& g, const Holes& h, const Chamfer& ch, double height,
                               const Pose& pose, Site s, ChamferKind kind);
// The eight sites' gaps on the given branches (kAllSites order), h_c given:
// chamfered_site_state(…).gap of each, computed with two sincos in all.
std::array<double, 8> chamfered_gaps(const Parts& g, const Holes& h, const Chamfer& ch, double height,
                                     const Pose& pose, const std::array<ChamferKind, 8>& kinds);
// natural_kind of the eight sites at once (kAllSites order), h_c given.
std::array<ChamferKind, 8> natural_kinds(const Parts& g, const Holes& h, const Chamfer& ch, double height,
                                         const Pose& pose);
// The same two with c = cos θ and sn = sin θ given (the insertion's model).
std::array<double, 8> chamfered_gaps(const Parts& g, const Holes& h, const Chamfer& ch, double height,
                                     const Pose& pose, const std::array<ChamferKind, 8>& kinds, double c, double sn);
std::array<ChamferKind, 8> natural_kinds(const Parts& g, const Holes& h, const Chamfer& ch, double height,
                                         const Pose& pose, double c, double sn);

// branch_margin and chamfered_site_state with h_c, c = cos θ and sn = sin θ
// given: one sincos serves every site of a pose (the insertion's model).
double branch_margin(const Parts& g, const Holes& h, const Chamfer& ch, double height, const Pose& pose,
                     Site s, double c, double sn);
SiteState chamfered_site_state(const Parts& g, const Holes& h, const Chamfer& ch, double height,
                               const Pose& pose, Site s, ChamferKind kind, double c, double sn);

// The site's normal in H (the direction of the hole's force on the pegs);
// R(θ)·n, and the same with c = cos θ and sn = sin θ given.
Eigen::Vector2d normal_in_hole_frame(const Pose& pose, const SiteState& s);
inline Eigen::Vector2d normal_in_hole_frame(const SiteState& s, double c, double sn) {
  return {c * s.n.x() + sn * s.n.y(), -sn * s.n.x() + c * s.n.y()};
}

}  // namespace dualpeg
