// dualpeg — wedging: can a set of contacts hold the pegs with no applied force?
//
// Jamming (the paper's diagram) is about the applied wrench: its proportions
// Fx : Fz : M decide whether the contacts can hold it with friction below the
// limit. Wedging is not about the applied wrench at all: the contacts wedge
// when a non-zero set of contact forces, each inside its friction cone, balances
// itself. Such a self-balanced set can be as large as the parts' elasticity
// makes it, so no applied wrench of bounded size is sure to free the pegs, and
// a "slide" verdict of the diagram does not guarantee motion (Whitney 1982,
// "Quasi-static assembly of compliantly supported rigid parts", J. Dyn. Sys.
// Meas. Control 104: a single peg wedges in two-point contact when l < μ·d).
//
// The test is exact for any number of contacts: each friction cone is spanned
// by its two edge directions n ± μ·t, so the contacts wedge exactly when a
// non-zero, non-negative combination of the edge wrenches (force, moment about
// O) sums to zero — a linear program (phase-1 simplex with Bland's rule, see
// wedging.cpp). For two contacts it has a closed form (two_contact_wedging):
// two forces balance only if they are equal and opposite along the line through
// the two points, so the contacts wedge when that line, oriented one way, lies
// inside the first cone and, oriented the other way, inside the second.
//
// Conventions (frame O of geometry.hpp: x right, z down, moments ↶+ with
// M = p_z·F_x − p_x·F_z):
// - n is the unit normal of the force the hole exerts on the pegs (pointing
//   into the pegs), t = (n_z, −n_x) is n turned a quarter turn in the moment
//   sense (↶+). The contact force is F = normal·n + tangential·t with
//   normal ≥ 0 and |tangential| ≤ μ·normal (static friction, either direction).
//   For the small-angle contacts, n = +x gives t = −z (up) and n = −x gives
//   t = +z (down).
// - Cones are closed: a line exactly on a cone edge counts as wedging (the
//   measure-zero border of Whitney's strict l < μ·d).
// - Friction is what makes a self-balanced set a wedge. A set of frictionless
//   contacts (μ = 0) can still squeeze the pegs in balance — two opposed normals
//   on one line, three normals through one point — but such a squeeze resists
//   no motion (nothing opposes sliding along it), so it is not a wedge. The
//   rule: a witness must load at least one contact with μ > 0; the LP
//   normalises the sum of the weights of the frictional contacts' cone edges
//   to 1. With μ = 0 at every contact nothing wedges.
// - Coincident contacts (same point) wedge when one cone and the other's
//   opposite overlap; parallel normals pointing the same way never wedge.
//
// Three or more contacts (see docs/readme/wedging.md and tests/wedging/): in the
// plane a set can wedge when no pair of it does. With all normals ±x (the
// small-angle contacts) the smallest example is three-point bending: two
// contacts pushing +x at z = ±h and one pushing −x at z = 0 between them hold
// pure normal forces 1, 1, 2 in balance for any μ > 0, while no pair wedges
// once h > μ·|Δx|. A minimal self-balanced set involves at most four cone
// edges (Carathéodory in the three-dimensional wrench space), so at most four
// contacts (all μ > 0): checking all pairs, triples and quadruples would be
// exact too, the LP does it in one go. For general normals a minimal set of
// four exists (tests/wedging/).
//
// Typical use:
//   std::vector<FrictionContact> cs = mode_friction_contacts(Mode::TwoPointOuter,
//                                                            Tilt::Plus, g);
//   WedgingResult w = wedging_test(cs);
//   if (w.possible) ... w.witness, w.reason;
#pragma once

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "dualpeg/contacts.hpp"

namespace dualpeg {

// One contact as the wedging test sees it.
struct FrictionContact {
  std::string name;        // site name, e.g. "left.outer.mouth" or a derive-file contact name
  Eigen::Vector2d p;       // position p_OC in the pegs' frame O (x right, z down)
  Eigen::Vector2d n;       // unit normal: direction of the force the hole exerts on the pegs
  double mu;               // Coulomb coefficient at this contact (static)
};

// One contact's force of a witness: F = normal·n + tangential·t, t = (n_z, −n_x).
struct ContactForce {
  std::string name;
  double normal;
  double tangential;
};

struct WedgingResult {
  bool possible = false;
  std::vector<ContactForce> witness;  // when possible: a non-zero self-balanced set, normalised
                                      // so that the normal forces sum to 1 (one entry per
                                      // contact, in input order; zero where unloaded)
  std::string reason;                 // short words: why / why not (e.g. which pair wedges)
};

// The tangent t = (n_z, −n_x) of a contact (see the conventions above).
Eigen::Vector2d contact_tangent(const Eigen::Vector2d& n);

// Whether the direction v (not necessarily unit) lies inside the closed
// friction cone of c: v·n ≥ 0 and |v·t| ≤ μ·(v·n). The zero vector is inside.
bool inside_cone(const Eigen::Vector2d& v, const FrictionContact& c);

// Exact, any number of contacts: does a non-zero set of forces inside the friction cones
// (normal >= 0, |tangential| <= mu*normal, either direction) balance itself with no applied wrench?
// The decision is the phase-1 LP over the cone edges; the witness is its
// solution re-solved on the final basis (balance to round-off), the reason
// names the wedging pairs when there are any. Throws InputError naming the
// contact and the field for a non-finite position, a normal that is not a unit
// vector (|n| off 1 by more than 1e-9) or μ that is negative or not finite.
WedgingResult wedging_test(std::span<const FrictionContact> contacts);

// The same decision without witness or reason: no heap allocation for up to
// kWedgingStackContacts contacts (the hot path). Does not validate its input.
inline constexpr std::size_t kWedgingStackContacts = 32;
bool wedging_possible(std::span<const FrictionContact> contacts);

// Closed form for two contacts: the segment between them lies inside both cones.
// Precisely: with u the unit vector from a to b, some s = ±1 has s·u inside a's
// cone and −s·u inside b's (s = +1: the pair squeezes the pegs along the
// segment, s = −1: it stretches them, as in two-point inner contact). For
// coincident points: a's cone meets the opposite of b's. With μ = 0 at both
// contacts: false (a frictionless squeeze is no wedge, see above).
bool two_contact_wedging(const FrictionContact& a, const FrictionContact& b);

// The small-angle contacts of a paper mode (normals ±x, positions of contacts.hpp) for the test
// without holes. Names are the sites' ("left.outer.mouth", contacts.hpp:
// site_name), μ is the geometry's at every contact. Ties between the mode's
// forces (k, q) are not constraints here: each contact's force is free in its cone.
std::vector<FrictionContact> mode_friction_contacts(Mode m, Tilt t, const Geometry& g);

}  // namespace dualpeg
