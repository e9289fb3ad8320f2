// dualpeg — the contacts of each contact mode, built from the geometry.
//
// Small tilt and clearance (paper §2): every contact normal is horizontal and,
// while the pegs slide in, each contact carries its normal force f_i along ±x
// and the friction force μ·f_i at its limit, upward (−z), opposing insertion.
// A contact sits at one of eight sites: on the left or the right peg, on the
// peg's outer or inner side, at the tip corner (z = 0) or on the side at the
// hole mouth (z = −l). The wall pushes the peg away from the wall, so the
// normal points from the contact towards the peg's own axis.
//
// Tilt "+" is the tilt drawn in the paper's figures 2–11: the tips are shifted
// to +x relative to the pegs' upper parts (derived in modes.cpp from the
// paper's moment arms). Tilt "−" is its mirror image: every contact moves to
// the mirrored site (left ↔ right peg, same side, same level). For equal pegs
// this is the reflection x → −x and the "−" line is the point reflection of the
// "+" line through the origin (docs/design.md); for r1 ≠ r2 the mirrored sites use
// the other peg's radius, so the reflection holds with r1 and r2 exchanged.
//
// Typical use:
//   auto contacts = dualpeg::mode_contacts(Mode::ThreePointOuter, Tilt::Plus);
//   auto placed = dualpeg::place(contacts, geometry);   // positions p_OC
#pragma once

#include <Eigen/Core>
#include <span>
#include <string_view>
#include <vector>

#include "dualpeg/geometry.hpp"
#include "dualpeg/sites.hpp"

namespace dualpeg {

// Tilt, Peg, Side, Level, Ratio and Contact: sites.hpp. The contacts of each
// mode: the table of modes.hpp.

// Sign of the contact's x offset from its peg's axis (−1 or +1).
double side_offset(const Contact& c);
// The normal direction n_x (±1): towards the peg's axis, i.e. −side_offset.
double normal_x(const Contact& c);
// The site's position as a linear form in the geometry, so that the numeric
// model and the symbolic checker share one definition:
//   x = sp·Sp + r1·r1 + r2·r2,   z = l·l.
struct PositionForm {
  double sp = 0, r1 = 0, r2 = 0, l = 0;
};
PositionForm x_form(const Contact& c);
PositionForm z_form(const Contact& c);
// A short English description, e.g. "left peg, outer side, at the hole mouth".
std::string describe(const Contact& c);

// The contact of a mode at the mirrored site (left ↔ right peg).
Contact mirrored(const Contact& c);

// The contacts of a mode for a tilt, in the paper's numbering f1, f2, …: the
// table's list (modes.hpp; modes.cpp says how each follows from the paper's
// equations) for tilt "+", its mirror image for tilt "−".
std::vector<Contact> mode_contacts(Mode m, Tilt t);

// A contact with numbers: position p_OC = (x, z) in the frame of geometry.hpp.
struct PlacedContact {
  Eigen::Vector2d p_OC;
  double n_x;                  // ±1
  Ratio ratio = Ratio::None;
  int tied_to = -1;
};
PlacedContact place(const Contact& c, const Geometry& g);
std::vector<PlacedContact> place(std::span<const Contact> cs, const Geometry& g);

}  // namespace dualpeg
