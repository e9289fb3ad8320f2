// dualpeg — the geometry of a dual peg-in-hole insertion and the six contact
// modes of the paper "Jamming Diagram of Dual Pegs".
//
// One frame for the whole project (docs/design.md): origin O at the midpoint between
// the two peg tips, x to the right, z DOWN (the insertion direction, the paper's
// ↓+), moments about y counter-clockwise positive as drawn with x right and z
// down (the paper's ↶+ of sections 2.2–2.3). With these axes the moment of a
// force F applied at p is  M = p_z·F_x − p_x·F_z.
//
// Typical use:
//   dualpeg::Geometry g = dualpeg::default_geometry(dualpeg::Mode::TwoPointInner);
//   dualpeg::validate(g);                          // throws InputError
//   dualpeg::check_mode_condition(g, mode);        // throws InputError
#pragma once

#include "dualpeg/modes.hpp"

namespace dualpeg {

// Peg and hole dimensions. Lengths in any one unit (the bundled files use mm).
struct Geometry {
  double mu = 0;  // Coulomb friction coefficient, static = kinetic (paper §2)
  double l = 0;   // insertion depth: the hole mouths are at z = −l
  double r1 = 0;  // radius of the left peg, centre at x = −Sp/2
  double r2 = 0;  // radius of the right peg, centre at x = +Sp/2
  double sp = 0;  // centre distance of the pegs, Sp
  double sh = 0;  // centre distance of the holes, Sh

  // The moment normaliser of the diagram, r = (r1 + r2)/2 (paper §2.6).
  double r() const { return 0.5 * (r1 + r2); }
  // λ = l/(2 r μ) (paper eq. 7 and below).
  double lambda() const { return l / (2.0 * r() * mu); }
};

// Throws InputError naming the field and the rule when a value is outside the
// model's domain: all finite, μ > 0, l > 0, r1, r2 > 0, Sh > 0, Sp ≥ r1 + r2.
void validate(const Geometry& g);

// The contact modes (Mode, kAllModes) and their facts — name, section,
// equation, condition, contacts — are in the one table of modes.hpp.

// Throws InputError quoting the mode's condition (modes.hpp) when the geometry
// violates it.
// Sp = Sh is tested with a relative tolerance of 1e-9.
void check_mode_condition(const Geometry& g, Mode m);

// The bundled default geometry for a mode (see docs/getting-started.md "Default geometry"), from
// the mode's spacing rule and peg sizes in the table of modes.hpp:
// 10 mm dowel pins (four-point: 10 mm and 8 mm, the paper's unequal pegs) on a
// 30 mm pitch, inserted 5 mm, μ = 0.2 (lubricated steel); the hole pitch is
// Sp + 0.02 mm for inner modes, Sp − 0.02 mm for outer modes, Sp for four-point.
Geometry default_geometry(Mode m);

}  // namespace dualpeg
