// dualpeg — the parts with their holes, the pose of the pegs, and the signed
// gaps at the eight candidate contact sites, in exact planar geometry.
//
// What it is for: the paper fixes the contacts of each mode and assumes small
// tilt. To say which contacts actually touch, the pegs need holes and a pose.
// This header places them exactly (no small-angle approximation); the
// small-angle forms are derived in docs/states-closed-forms.md and tested as
// limits. states.hpp builds the fit interval, the largest tilt and the state on
// top of it.
//
// Frames (docs/design.md "Parts, pose and contact states"):
//   Hole frame H: origin midway between the hole axes on the mouth plane, x to
//     the right, z DOWN into the holes. The left hole's axis is x = −Sh/2
//     (radius R1), the right one's x = +Sh/2 (R2). The walls are vertical; the
//     mouth edges are sharp corners at z = 0. (A chamfer is for later: it would
//     replace a mouth edge by a segment; Site::level == Mouth keeps its name.)
//   Pegs' frame P: the frame of geometry.hpp, origin midway between the two peg
//     tips (x right, z down, pegs extending to z < 0).
//   Pose: P's origin sits at (x0, l) in H and P is turned by θ:
//       p_H = (x0, l) + R(θ)·p_P,     R(θ) = [ cos θ   sin θ ]
//                                            [ −sin θ  cos θ ]
//     so that going up the pegs, (0, −1) in P, is (−sin θ, −cos θ) in H: for
//     θ > 0 the axis moves toward −x, the tips are shifted to +x — the tilt "+"
//     the paper draws.
//
// Sites, named "{left|right}.{inner|outer}.{tip|mouth}" ("inner" faces the other
// peg):
//   tip    the peg's tip corner (x_side, 0) in P against its own hole's wall on
//          the same side, x = ±Sh/2 ± R in H. Normal: horizontal in H.
//   mouth  the hole's mouth edge (wall, 0) in H against the peg's side
//          x = x_side in P. Normal: perpendicular to the tilted side, (±1, 0)
//          in P. The contact point is the edge's foot on the side.
// Gap: the distance by which the pair is apart, measured along the site's normal
// (horizontal in H for a tip, perpendicular to the side for a mouth); negative
// means penetration. Every gap is affine in x0 at fixed l and θ:
//       gap = gap(x0 = 0) + a·x0,   a = ∓1 (tip) or ∓cos θ (mouth),
// which makes the fit at fixed tilt an intersection of half-lines (states.hpp).
//
// The model is valid while every tip corner is below the mouth plane (z_H > 0);
// beyond that a peg is leaving its hole (see tilt_limit_in_hole).
//
// Typical use:
//   Holes h{5.02, 5.02};
//   validate(g, h);                               // throws InputError
//   Pose pose{0.0, 5.0, 0.002};
//   SiteState s = site_state(g, h, pose, Site{Peg::Left, Side::Outer, Level::Mouth});
//   std::array<double, 8> all = gaps(g, h, pose);
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "dualpeg/contacts.hpp"
#include "dualpeg/geometry.hpp"

namespace dualpeg {

// The two holes' radii. Their centre distance is Geometry::sh.
struct Holes {
  double R1 = 0;  // left hole, axis at x = −Sh/2 in H
  double R2 = 0;  // right hole, axis at x = +Sh/2
};

// Throws InputError naming the field: R1, R2 finite and larger than their
// pegs' radii ("hole R1 = 4.9 is not larger than its peg r1 = 5"), holes that
// do not overlap (Sh > R1 + R2), and pegs that fit at zero tilt, which needs
// |Sh − Sp| ≤ c1 + c2 with c_i = R_i − r_i (else it says by how much they miss).
// Validates the geometry too (geometry.hpp).
void validate(const Parts& g, const Holes& h);

// The rules of validate(g, h) on the holes, stated once: the first that the
// parts break, or None. validate(g, h) throws it with its numbers; a tolerance
// study counts a sample that breaks one as parts that do not enter
// (tolerance.hpp: NoEntry::Parts).
enum class FitFault {
  None,
  LeftHole,      // R1 ≤ r1 (or not a number)
  RightHole,     // R2 ≤ r2
  HolesOverlap,  // Sh ≤ R1 + R2
  Misfit         // |Sh − Sp| > c1 + c2: the pegs do not fit even untilted
};
FitFault fit_fault(const Parts& g, const Holes& h);

// The insertion model's limit on the support's angular error, |θ0| < 0.2 rad
// (insertion.hpp: validate); a tolerance study with a compliance refuses a tilt
// law that reaches it (tolerance.hpp: validate).
inline constexpr double kInsertionTiltLimit = 0.2;

// The radial clearances c1 = R1 − r1, c2 = R2 − r2.
inline double clearance_left(const Parts& g, const Holes& h) { return h.R1 - g.r1; }
inline double clearance_right(const Parts& g, const Holes& h) { return h.R2 - g.r2; }

// The pegs' pose in the hole frame.
struct Pose {
  double x0 = 0;     // lateral offset of P's origin in H
  double l = 0;      // depth of P's origin (the midpoint between the tips) below the mouths
  double theta = 0;  // tilt, rad; > 0 is the paper's tilt "+"
};
// Throws InputError naming the field: all finite, l > 0, |θ| < π/2.
void validate(const Pose& p);

// A candidate contact site (the same three coordinates contacts.hpp uses for
// the paper's contacts).
struct Site {
  Peg peg;
  Side side;
  Level level;
  friend bool operator==(const Site&, const Site&) = default;
};
// The eight sites in a fixed order (index() below): left before right, outer
// before inner, tip before mouth.
inline constexpr std::array<Site, 8> kAllSites = {{
    {Peg::Left, Side::Outer, Level::Tip},   {Peg::Left, Side::Outer, Level::Mouth},
    {Peg::Left, Side::Inner, Level::Tip},   {Peg::Left, Side::Inner, Level::Mouth},
    {Peg::Right, Side::Outer, Level::Tip},  {Peg::Right, Side::Outer, Level::Mouth},
    {Peg::Right, Side::Inner, Level::Tip},  {Peg::Right, Side::Inner, Level::Mouth},
}};
// Position of s in kAllSites. (Inline, as the signs and abscissae below: they
// are on the tolerance study's hot path, where out-of-line calls cost a third
// of a sample's time — perf, benchmarks/results/tolerance.md.)
inline int index(Site s) {
  return (s.peg == Peg::Right ? 4 : 0) + (s.side == Side::Inner ? 2 : 0) +
         (s.level == Level::Mouth ? 1 : 0);
}
// "left.outer.mouth" etc.
std::string_view site_name(Site s);
// Inverse of site_name; throws InputError listing the valid names.
Site parse_site(std::string_view name);
// The site of a paper contact (contacts.hpp).
inline Site site_of(const Contact& c) { return {c.peg, c.side, c.level}; }
// The mirrored site (left ↔ right peg, same side and level).
Site mirrored(Site s);

// A set of sites as a bit mask over index().
struct SiteSet {
  std::uint8_t bits = 0;
  bool contains(Site s) const { return (bits >> index(s)) & 1u; }
  void insert(Site s) { bits = static_cast<std::uint8_t>(bits | (1u << index(s))); }
  void erase(Site s) { bits = static_cast<std::uint8_t>(bits & ~(1u << index(s))); }
  int size() const;
  bool empty() const { return bits == 0; }
  friend bool operator==(const SiteSet&, const SiteSet&) = default;
};
// The names of the sites in a set, sorted alphabetically, joined by sep.
std::string site_names(SiteSet set, std::string_view sep = " + ");

// One site at one pose.
struct SiteState {
  double gap = 0;           // signed gap, < 0 = penetration (see the file comment)
  double gap_per_x0 = 0;    // a = ∂gap/∂x0 (±1 for a tip, ±cos θ for a mouth)
  Eigen::Vector2d p_OC;     // contact point in P (tip: the corner; mouth: the edge's foot on the side)
  Eigen::Vector2d n;        // unit normal in P: direction of the hole's force on the pegs
  Eigen::Vector2d p_H;      // the same point in H
};
SiteState site_state(const Parts& g, const Holes& h, const Pose& pose, Site s);
// The same with c = cos θ and sn = sin θ given: for a caller that evaluates
// many sites at one pose (chamfer.cpp, the insertion's model).
SiteState site_state(const Parts& g, const Holes& h, const Pose& pose, Site s, double c, double sn);
// The eight gaps, in kAllSites order (and with c = cos θ, sn = sin θ given).
std::array<double, 8> gaps(const Parts& g, const Holes& h, const Pose& pose);
std::array<double, 8> gaps(const Parts& g, const Holes& h, const Pose& pose, double c, double sn);

// A site's gap as a half-line in x0 at fixed depth and tilt: gap ≥ 0 exactly
// when x0 ≥ x0_bound (lower) or x0 ≤ x0_bound (upper). Exact: the gap is affine
// in x0 (file comment). In kAllSites order. Computes cos θ, sin θ once.
struct OffsetBound {
  double x0_bound = 0;
  bool lower = true;    // gap_per_x0 > 0
  double gap_per_x0 = 0;  // a: the gap at x0 is a·(x0 − x0_bound)
};
std::array<OffsetBound, 8> offset_bounds(const Parts& g, const Holes& h, double l,
                                         double theta);

// Signs and abscissae of the sites (shared by parts.cpp and chamfer.cpp).
// −1 for the left peg, +1 for the right one.
inline double peg_sign(Peg p) { return p == Peg::Left ? -1.0 : 1.0; }
// Sign of the side's offset from its peg's axis: −1 for the left peg's outer
// side and the right peg's inner side, +1 for the other two.
inline double side_sign(Site s) { return s.side == Side::Outer ? peg_sign(s.peg) : -peg_sign(s.peg); }
// x of the peg's side in P (±Sp/2 ± r), and of its hole's wall on the same
// side in H (±Sh/2 ± R).
inline double side_x(const Parts& g, Site s) {
  return peg_sign(s.peg) * g.sp / 2 + side_sign(s) * (s.peg == Peg::Left ? g.r1 : g.r2);
}
inline double wall_x(const Parts& g, const Holes& h, Site s) {
  return peg_sign(s.peg) * g.sh / 2 + side_sign(s) * (s.peg == Peg::Left ? h.R1 : h.R2);
}

// Rigid-motion helpers of the pose (exact rotation).
Eigen::Vector2d to_hole_frame(const Pose& pose, const Eigen::Vector2d& p_P);
Eigen::Vector2d to_peg_frame(const Pose& pose, const Eigen::Vector2d& p_H);
// The same with c = cos θ and s = sin θ given: p_H = (x0, l) + R(θ)·p_P and
// its inverse (inline: site_state and the insertion's model call them for
// every site of a pose).
inline Eigen::Vector2d to_hole_frame(const Pose& pose, const Eigen::Vector2d& p_P, double c, double s) {
  return {pose.x0 + c * p_P.x() + s * p_P.y(), pose.l - s * p_P.x() + c * p_P.y()};
}
inline Eigen::Vector2d to_peg_frame(const Pose& pose, const Eigen::Vector2d& p_H, double c, double s) {
  const Eigen::Vector2d d(p_H.x() - pose.x0, p_H.y() - pose.l);
  return {c * d.x() - s * d.y(), s * d.x() + c * d.y()};  // R(θ)ᵀ·d
}

// The largest |θ| (for the sign of `tilt`) at which every tip corner is still
// below the mouth plane at depth l: sin|θ| = l / (Sp/2 + r) of the peg whose
// outer tip corner rises (the right peg for θ > 0). π/2 when l is deeper.
double tilt_limit_in_hole(const Parts& g, double l, Tilt tilt);

// Gaps count as touching when ≤ touch_tolerance(g, h) = 1e-9·(Sh + R1 + R2),
// a billionth of the parts' extent (round-off of the exact kinematics is ~1e-15
// of it; ties closer than this are reported as simultaneous contact).
double touch_tolerance(const Parts& g, const Holes& h);

// The round-off of the numbers that place the parts: 16 ulps of their extent
// (Sh + R1 + R2). A zero-width fit, |Sh − Sp| = c1 + c2, typed in decimals
// misses by about that much either way (5.001 + 5.019 is not 10.02); within
// it the pair fits at θ = 0 at exactly one offset (fit_fault, states.hpp fit).
double round_off(const Parts& g, const Holes& h);

}  // namespace dualpeg
