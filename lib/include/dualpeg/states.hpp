// dualpeg — which contact state the parts reach: the fit at a given tilt, the
// largest tilt at a given depth, the depth at which a tilted pair gets stuck,
// and the name of the state (one of the paper's six modes, or its sites).
//
// What it is for: the paper's diagrams each assume a contact mode. Given the
// holes (parts.hpp), this header says which contacts close when the pegs tilt
// at depth l, so the user does not have to guess the mode from Sp against Sh.
//
// The maths (docs/states-closed-forms.md has the derivation and the small-angle
// forms, eqs. 1–12):
//   • At fixed depth l and tilt θ every site's gap is affine in the offset x0
//     (parts.hpp), so the offsets at which no gap is negative are the interval
//         max over lower bounds ≤ x0 ≤ min over upper bounds          (fit)
//     — exact, no iteration.
//   • Its width w(θ) = min_upper − max_lower is ≥ 0 at θ = 0 (validate) and
//     the largest tilt is the first zero of w on the way from θ = 0: the
//     first tilt where some pair width f = upper − lower turns negative, even
//     for a moment (just deeper than where a rising peg's own pair first
//     closes, f dips below 0 over a window of 1e-4 rad). It is found by
//     certified second-order steps: on a step [θ, θ + Δ] each f is at least
//     f(θ) + f′(θ)·t − m·t²/2, with m bounding |f″| there (each bound's
//     derivatives are closed forms, bound over the step by its third
//     derivative), and the step goes to the first root of that parabola, so
//     no zero is stepped over, however narrow. The steps converge
//     quadratically onto a simple zero and by a fixed factor onto a tangency
//     (2 steps on average, under 50 near one); widths below round-off (1e-15
//     of the parts' extent) count as 0. The search stops at the tilt where a
//     tip corner reaches the mouth plane (parts.hpp: tilt_limit_in_hole) or at
//     1.4 rad.
//   • At fixed θ every bound is affine in l too (a mouth bound moves by tan θ
//     per unit depth, a tip bound not at all), so the depth at which the fit
//     becomes empty is a minimum of ratios — exact (forming_depth).
//   • Touching: gap ≤ touch_tolerance(g, h) (1e-9 of the parts' extent).
//
// Typical use:
//   Holes h{5.02, 5.02};  validate(g, h);
//   LargestTilt lt = largest_tilt(g, h, 5.0, Tilt::Plus);
//   State st = name_state(lt.active, Tilt::Plus);
//   // st.mode == Mode::TwoPointOuter, st.name == "two-point outer contact (paper §2.3)"
//   FitInterval f = fit(g, h, 5.0, 0.001);    // f.lo ≤ x0 ≤ f.hi, f.at_lo, f.at_hi
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dualpeg/equilibrium.hpp"
#include "dualpeg/parts.hpp"

namespace dualpeg {

// The offsets x0 at which the pegs fit at depth l and tilt θ.
struct FitInterval {
  bool empty = true;
  double lo = 0, hi = 0;   // lo ≤ x0 ≤ hi when not empty (lo > hi tells by how much it is empty)
  SiteSet at_lo, at_hi;    // the sites whose gap is 0 at x0 = lo, at x0 = hi
  bool in_hole = true;     // false when a tip corner is above the mouth plane at this tilt
  std::string reason;      // when empty or not in the hole: why, naming the sites
};
// Throws InputError for l ≤ 0, |θ| ≥ π/2 or NaN. Does not validate g, h.
FitInterval fit(const Parts& g, const Holes& h, double l, double theta);

// What ends the tilt.
enum class TiltLimit {
  Contact,     // the fit interval closes: the sites in `active` touch
  LeavesHole,  // a tip corner reaches the mouth plane first (no contact closes before)
  SearchLimit  // still fits at 1.4 rad (huge clearance)
};
std::string_view tilt_limit_name(TiltLimit l);  // "contact", "leaves-hole", "search-limit"

struct LargestTilt {
  Tilt tilt = Tilt::Plus;
  double theta = 0;     // signed: > 0 for Tilt::Plus, < 0 for Tilt::Minus
  double x0 = 0;        // the offset there (the interval's midpoint; a point at a contact limit)
  SiteSet active;       // sites with gap ≤ touch_tolerance at (x0, l, theta)
  TiltLimit limit = TiltLimit::Contact;
};
// The largest |θ| of the sign of `tilt` at which the pair fits at depth l, by
// the certified stepping of the file comment. Validates g, h and l > 0. At
// the search's end (a tip leaving its hole, 1.4 rad) the limit is Contact
// when the fit is closed there to within the touch tolerance.
LargestTilt largest_tilt(const Parts& g, const Holes& h, double l, Tilt tilt);

// The depth at which pegs tilted by θ (≠ 0) stop: the largest l with a fit.
struct FormingDepth {
  bool exists = false;  // false: no depth fits at this tilt with both pegs in their holes
  double l = 0;
  double x0 = 0;
  SiteSet active;
  std::string reason;   // when !exists
};
FormingDepth forming_depth(const Parts& g, const Holes& h, double theta);

// A contact state: the touching sites with a name.
struct State {
  SiteSet active;
  Tilt tilt = Tilt::Plus;
  std::optional<Mode> mode;  // the paper's mode whose sites (mode_contacts(m, tilt)) are exactly `active`
  std::string name;          // readable: "two-point outer contact (paper §2.3)",
                             // "left peg's own two-point contact (left.inner.tip + left.outer.mouth)",
                             // "right peg leaves its hole", "contact at a + b + c"
};
State name_state(SiteSet active, Tilt tilt, TiltLimit limit = TiltLimit::Contact);

// The sliding line of a state from the general equilibrium model over its
// sites placed on g (contacts.hpp's small-angle positions, the paper's model):
// the paper mode's line (mode_line) when it is one, otherwise the line of its
// two sites; none for one site or for more than two sites that are not a paper
// mode (their load split is not known).
std::optional<SlidingLine> state_line(const State& st, const Geometry& g, ForceRatios kq = {});

// Contact sites of a paper mode and tilt as a set.
SiteSet mode_sites(Mode m, Tilt t);
// The paper mode whose sites are exactly `active` (no allocation).
std::optional<Mode> paper_mode(SiteSet active, Tilt t);
// The sites touching (gap ≤ touch_tolerance) at a pose: the state at one pose.
SiteSet touching_sites(const Parts& g, const Holes& h, const Pose& pose);

}  // namespace dualpeg
