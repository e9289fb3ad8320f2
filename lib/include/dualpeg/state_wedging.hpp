// dualpeg — can the contact state of real parts wedge, and from which tilt on.
//
// What it is for: a state found by states.hpp is a set of touching sites at an
// exact pose. Wedging (docs/design.md) asks whether those contacts can hold a
// self-balanced set of forces inside their friction cones — then no applied
// wrench frees the pegs, whatever the jamming diagram says. This header turns
// the sites into exact friction contacts (positions and normals in the pegs'
// frame, parts.hpp) and asks wedging.hpp's exact test; and it finds, for each
// two-point state, the smallest tilt at which it can wedge where it forms — the
// dual-peg analogue of Whitney's θ > c/μ (docs/states-closed-forms.md, eqs. 9–12).
//
// Typical use:
//   StateWedging w = state_wedging(g, h, {lt.x0, l, lt.theta}, lt.active);
//   if (w.result.possible) ...;                 // w.result.witness: the forces
//   for (const TwoPointOnset& o : wedging_onsets(g, h, Tilt::Plus))
//     fmt::print("{}: wedges for theta > {} (small angle {})\n", o.name, o.theta_exact,
//                o.theta_small_angle);
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "dualpeg/states.hpp"
#include "dualpeg/wedging.hpp"

namespace dualpeg {

// The touching sites at a pose as friction contacts (μ = f.mu): p = p_OC and
// n = the hole's force direction, both in the pegs' frame; named by site.
std::vector<FrictionContact> site_contacts(const Parts& g, const Holes& h, Friction f, const Pose& pose,
                                           SiteSet sites);

struct StateWedging {
  std::vector<FrictionContact> contacts;
  WedgingResult result;  // result.possible: a self-balanced set of forces exists
};
// wedging_test over site_contacts (none possible for fewer than two contacts).
// With witness = false two contacts are decided by the closed form
// two_contact_wedging (no forces and no contacts kept; 50 ns instead of an LP).
StateWedging state_wedging(const Parts& g, const Holes& h, Friction f, const Pose& pose, SiteSet sites,
                           bool witness = true);

// The state at the depth where pegs tilted by θ get stuck (forming_depth), and
// whether it can wedge there.
struct FormingState {
  FormingDepth depth;
  State state;
  StateWedging wedging;
};
FormingState forming_state(const Parts& g, const Holes& h, Friction f, double theta);

// One two-point state of a tilt sign: the pair's smallest wedging tilt.
struct TwoPointOnset {
  std::string name;        // e.g. "two-point outer contact (paper §2.3)"
  SiteSet pair;
  double room = 0;         // G: the pair's room at zero tilt (c1 + c2 ± (Sh − Sp), or 2·c_i)
  double spread = 0;       // Δx: the horizontal distance between its two contacts (pegs' frame)
  double theta_small_angle = 0;  // G/(μ·Δx)   (eq. 11)
  double theta_exact = 0;        // exact: smallest |θ| at which the pair, closed at its own
                                 // forming depth, passes two_contact_wedging (bisection)
  double depth_at_onset = 0;     // that depth, ≈ μ·Δx
  bool forms_first = false;      // whether this pair is what forming_depth finds at theta_exact
  bool found = false;            // false when it cannot wedge before a peg leaves its hole
};
// The four two-point states of a tilt sign: two-point inner, two-point outer,
// and each peg's own (the mirrored sites for Tilt::Minus). Validates g, h.
std::vector<TwoPointOnset> wedging_onsets(const Parts& g, const Holes& h, Friction f, Tilt tilt);

// The states at N depths from lo to hi (evenly spaced), both tilt signs, with
// their lines and wedging (without witnesses): what `dualpeg states
// --depth-range` computes.
struct TiltState {
  LargestTilt largest;
  State state;
  std::optional<SlidingLine> line;
  StateWedging wedging;
};
struct DepthStates {
  double depth = 0;
  std::array<TiltState, 2> tilts;  // [0] tilt "+", [1] tilt "−"
};
DepthStates states_at_depth(const Parts& g, const Holes& h, Friction f, double l, bool witness = true);
std::vector<DepthStates> sweep_depths(const Parts& g, const Holes& h, Friction f, double lo, double hi,
                                      int samples);
// The same sweep streamed: each depth's states handed to `each` in order as
// soon as they are known (memory independent of `samples`).
void sweep_depths(const Parts& g, const Holes& h, Friction f, double lo, double hi, int samples,
                  const std::function<void(const DepthStates&)>& each);

}  // namespace dualpeg
