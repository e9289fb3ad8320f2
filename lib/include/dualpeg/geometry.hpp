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

// The model of the paper's case, apart from its configuration (docs/design.md
// "Model and configuration"): the parts (Parts), the friction between them
// (Friction) and the depth they are at. The exact kinematics take the parts
// and a pose (parts.hpp: Holes, Pose); the paper's diagram takes a Geometry.

// The pegs and the holes' pitch. Lengths in any one unit (the bundled files
// use mm). The holes' radii are Holes (parts.hpp), the chamfers Chamfer
// (chamfer.hpp): the paper's model needs neither.
struct Parts {
  double r1 = 0;  // radius of the left peg, centre at x = −Sp/2
  double r2 = 0;  // radius of the right peg, centre at x = +Sp/2
  double sp = 0;  // centre distance of the pegs, Sp
  double sh = 0;  // centre distance of the holes, Sh

  // The moment normaliser of the diagram, r = (r1 + r2)/2 (paper §2.6).
  double r() const { return 0.5 * (r1 + r2); }
};

// Coulomb friction between the pegs and the holes, static = kinetic (paper §2).
// A law with static ≠ kinetic adds its coefficient here (docs/design.md).
struct Friction {
  double mu = 0;
};

// The paper's case: the parts, their friction and the insertion depth. A
// Geometry is a Parts, so every function of the parts alone takes it as is.
struct Geometry : Parts {
  Friction friction;
  double l = 0;  // insertion depth: the hole mouths are at z = −l

  Geometry() = default;
  // Not an aggregate, so that six bare numbers in braces do not compile.
  Geometry(const Parts& parts, Friction f, double depth) : Parts(parts), friction(f), l(depth) {}

  // λ = l/(2 r μ) (paper eq. 7 and below).
  double lambda() const { return l / (2.0 * r() * friction.mu); }
};

// Throws InputError naming the field and the rule when a value is outside the
// model's domain: all finite, r1, r2 > 0, Sh > 0, Sp ≥ r1 + r2, and the ratios
// of the scales double precision resolves (docs/robustness.md "Scales").
void validate(const Parts& p);
// μ > 0, finite, within 1e-12 to 1e12.
void validate(Friction f);
// The friction's and the parts' rules, and, l > 0 with the diagram's scales.
void validate(const Geometry& g);

// The contact modes (Mode, kAllModes) and their facts — name, section,
// equation, condition, contacts — are in the one table of modes.hpp.

// Throws InputError quoting the mode's condition (modes.hpp) when the geometry
// violates it; its field "any_spacing" (errors.hpp) is the switch that skips the check.
// Sp = Sh is tested with a relative tolerance of 1e-9.
void check_mode_condition(const Parts& g, Mode m);

// The bundled default geometry for a mode (see docs/getting-started.md "Default geometry"), from
// the mode's spacing rule and peg sizes in the table of modes.hpp:
// 10 mm dowel pins (four-point: 10 mm and 8 mm, the paper's unequal pegs) on a
// 30 mm pitch, inserted 5 mm, μ = 0.2 (lubricated steel); the hole pitch is
// Sp + 0.02 mm for inner modes, Sp − 0.02 mm for outer modes, Sp for four-point.
Geometry default_geometry(Mode m);

}  // namespace dualpeg
