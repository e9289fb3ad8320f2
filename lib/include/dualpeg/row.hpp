// dualpeg — any number of pegs in a row (issue 23): N pegs side by side on one
// rigid part, each in its own hole, with the exact kinematics of parts.hpp and
// states.hpp written for any N from 1 (Whitney's single peg) to kMaxPegs.
//
// What it is for: connectors and multi-pin fixtures have more than two pins,
// Whitney's peg has one. The two-peg code (parts.hpp, states.hpp) names its
// eight sites; a Row numbers them. For N = 2 every function here gives what the
// two-peg one gives, with the sites mapped (row_site / pair_site below;
// tests/states/test_row.cpp checks it on thousands of random parts).
//
// Frames and pose: today's (docs/design.md "Parts, pose and contact states").
//   Pegs' frame P: x right, z down, the tips' plane at z = 0; peg i's axis at
//     x = pegs[i].x. The origin is where the row is put: two pegs at ∓Sp/2 put
//     it midway between the tips, as geometry.hpp does.
//   Hole frame H: x right, z down, the mouths' plane at z = 0; hole i's axis
//     at x = holes[i].x. Its origin is the offset x0's zero.
//   Pose (parts.hpp): P's origin at (x0, l) in H, P turned by θ, θ > 0 the
//     paper's tilt "+" (going up the pegs, the axis moves toward −x).
//
// Sites `peg{i}.{left|right}.{tip|mouth}`, i = 1…N from the left: the tip corner
// of peg i's left or right flank against its hole's wall on that side, or that
// side's mouth edge against the flank. For N = 2, peg1.left is left.outer,
// peg1.right is left.inner, peg2.left is right.inner, peg2.right is right.outer.
// Gaps as parts.hpp: signed (< 0 = penetration), measured along the site's
// normal, affine in x0: gap = a·(x0 − bound) with a = −σ (tip) or −σ·cos θ
// (mouth), σ = −1 on a left flank and +1 on a right one. So a left flank's site
// bounds x0 from below and a right flank's from above, and the fit at a fixed
// (l, θ) is an exact interval.
//
// Chamfers (RowHole::chamfer, each hole its own): the kinematics here treat
// every mouth edge as sharp, as states.hpp does; row_chamfer.hpp gives the
// chamfered sites' gaps on their branches, for the insertion to come.
//
// Cost: the gaps, the fit, the touching set and the state at one pose are O(N)
// with one sin/cos; the largest tilt is O(N) solved directly (one sin/cos, a
// few O(N) Newton steps, an O(N) certificate over every pair): 47 ns and
// 0.50 µs at N = 8 (benchmarks/results/rows.md). Where the direct
// search cannot certify its answer the certified steps take over: O(N²) per
// step at worst (every pair of a lower and an upper bound, as states.hpp),
// 2.1 µs at N = 8. Nothing allocates except the names, a refusal and the
// witness of a wedge.
//
// Typical use:
//   Row row = row_of(parts, holes);                 // or io::read_parts_file
//   validate(row);                                  // throws InputError naming "peg2.r"
//   RowLargestTilt lt = largest_tilt(row, 5.0, Tilt::Plus);
//   fmt::print("{}\n", site_names(lt.active));      // "peg1.left.mouth + peg2.right.tip"
//   StateWedging w = state_wedging(row, friction, {lt.x0, 5.0, lt.theta}, lt.active);
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dualpeg/chamfer.hpp"
#include "dualpeg/state_wedging.hpp"

namespace dualpeg {

// The most pegs a row may have: a site set is one 64-bit word (4 sites a peg).
inline constexpr int kMaxPegs = 16;
inline constexpr int kMaxRowSites = 4 * kMaxPegs;

struct RowPeg {
  double x = 0;  // the axis in P
  double r = 0;  // radius
};
struct RowHole {
  double x = 0;      // the axis in H
  double R = 0;      // radius
  Chamfer chamfer;   // width 0: a sharp mouth (data only, see the file comment)
};

// The parts: pegs and holes left to right, one hole a peg, pegs[i] in holes[i].
struct Row {
  std::vector<RowPeg> pegs;
  std::vector<RowHole> holes;
  int size() const { return static_cast<int>(pegs.size()); }
};

// Throws InputError whose field names the entry, 1-based as the sites are
// ("peg2.r", "hole3.x", "hole1.chamfer_angle"; "peg" or "hole" for the counts):
// at least one peg and at most kMaxPegs, as many holes as pegs, every number
// finite, r > 0, R > r (field hole{i}.R), pegs in order and not overlapping
// (x_{i+1} − x_i ≥ r_i + r_{i+1}, as Sp ≥ r1 + r2; field peg{i+1}.x), holes in
// order and not overlapping (x_{i+1} − x_i > R_i + R_{i+1}; hole{i+1}.x),
// chamfers of width ≥ 0 and angle in (0, π/2) that leave wall between
// neighbouring holes (W_i + W_{i+1} < x_{i+1} − x_i − R_i − R_{i+1}; as 2W <
// Sh − R1 − R2), the scales double precision resolves (every radius and the
// parts' extent within 1e12 of one another), and pegs that fit at zero tilt:
// the largest lower bound of x0, max_i (h_i − p_i − c_i), is at most the least
// upper one, min_j (h_j − p_j + c_j) (c = R − r; for two pegs |Sh − Sp| ≤ c1 +
// c2); the field is hole{k}.x of the later of the two holes that miss.
void validate(const Row& row);

// Two pegs of a row as the paper's geometry at depth l: r1, r2, Sp = x2 − x1,
// Sh = X2 − X1 and μ, the wrench taken at the tips' midpoint (the paper's O,
// geometry.hpp), wherever the row puts P's origin; the chamfers unused. What
// `envelope --parts` computes with (the paper's modes are of two pegs).
// Throws InputError (field "peg") for N ≠ 2; validates the geometry.
Geometry pair_geometry(const Row& row, Friction f, double l);

// Today's two pegs as a row: pegs at ∓Sp/2 (r1, r2), holes at ∓Sh/2 (R1, R2),
// the same chamfer on both holes. Exact: the row's numbers are the parts'.
Row row_of(const Parts& g, const Holes& h, const Chamfer& ch = {});

// A side of a peg, left (toward −x) or right.
enum class Flank { Left, Right };

// A site of a row: peg index from 0 (named from 1), flank, level.
struct RowSite {
  int peg = 0;
  Flank flank = Flank::Left;
  Level level = Level::Tip;
  friend bool operator==(const RowSite&, const RowSite&) = default;
};
// Peg-major order: peg i's left tip, left mouth, right tip, right mouth at 4i … 4i + 3.
inline int index(RowSite s) {
  return 4 * s.peg + (s.flank == Flank::Right ? 2 : 0) + (s.level == Level::Mouth ? 1 : 0);
}
inline RowSite row_site_at(int i) {
  return {i / 4, (i & 2) ? Flank::Right : Flank::Left, (i & 1) ? Level::Mouth : Level::Tip};
}
// "peg2.left.mouth".
std::string site_name(RowSite s);
// Inverse of site_name for a row of `pegs` pegs; throws InputError naming the
// text (echoed) and the form.
RowSite parse_row_site(std::string_view name, int pegs);

// The sites of two pegs both ways (N = 2): left.outer.tip is peg1.left.tip,
// left.inner.mouth is peg1.right.mouth, right.inner.tip is peg2.left.tip, …
RowSite row_site(Site s);
// Inverse of row_site; throws std::invalid_argument for a peg beyond the second.
Site pair_site(RowSite s);

// A set of a row's sites as a bit mask over index().
struct RowSiteSet {
  std::uint64_t bits = 0;
  bool contains(RowSite s) const { return (bits >> index(s)) & 1u; }
  void insert(RowSite s) { bits |= std::uint64_t{1} << index(s); }
  void erase(RowSite s) { bits &= ~(std::uint64_t{1} << index(s)); }
  int size() const { return std::popcount(bits); }
  bool empty() const { return bits == 0; }
  friend bool operator==(const RowSiteSet&, const RowSiteSet&) = default;
};
static_assert(kMaxRowSites <= 64, "a RowSiteSet is one 64-bit word");
// The two sets of two pegs both ways (pair_sites throws as pair_site does).
RowSiteSet row_sites(SiteSet set);
SiteSet pair_sites(RowSiteSet set);
// The names in index order (peg by peg, left before right, tip before mouth), joined by sep.
std::string site_names(RowSiteSet set, std::string_view sep = " + ");

// One site at one pose (the SiteState of parts.hpp: gap, ∂gap/∂x0, contact
// point and normal in P, the point in H). Does not validate.
SiteState site_state(const Row& row, const Pose& pose, RowSite s);
// The same with c = cos θ and sn = sin θ given: for a caller that evaluates
// many sites at one pose (gaps below, row_chamfer.cpp).
SiteState site_state(const Row& row, const Pose& pose, RowSite s, double c, double sn);

// Signs and abscissae of the sites (shared by row.cpp and row_chamfer.cpp; as
// parts.hpp's side_sign, side_x, wall_x). σ: −1 on a left flank, +1 on a right one.
inline double flank_sign(Flank f) { return f == Flank::Left ? -1.0 : 1.0; }
// x of the peg's flank in P, and of its hole's wall on the same side in H.
inline double side_x(const Row& row, RowSite s) {
  const RowPeg& p = row.pegs[static_cast<std::size_t>(s.peg)];
  return p.x + flank_sign(s.flank) * p.r;
}
inline double wall_x(const Row& row, RowSite s) {
  const RowHole& h = row.holes[static_cast<std::size_t>(s.peg)];
  return h.x + flank_sign(s.flank) * h.R;
}
// The gaps of all 4N sites in index order; entries from 4N on are +∞.
std::array<double, kMaxRowSites> gaps(const Row& row, const Pose& pose);
// Every site's gap as a half-line in x0 at (l, θ) (parts.hpp: OffsetBound);
// one sin/cos for all. Entries from 4N on are unused.
std::array<OffsetBound, kMaxRowSites> offset_bounds(const Row& row, double l, double theta);

// The holes' extent, (x_N + R_N) − (x_1 − R_1), summed as parts.cpp's Sh + R1
// + R2 for two holes: the row's length scale.
double holes_extent(const Row& row);
// Gaps count as touching when ≤ touch_tolerance(row) = 1e-9 of the holes'
// extent, (x_N + R_N) − (x_1 − R_1): for two holes Sh + R1 + R2, parts.hpp's.
double touch_tolerance(const Row& row);
// The largest |θ| of the sign of `tilt` at which every tip corner is still
// below the mouths' plane at depth l: sin|θ| = l / reach, the reach being the
// rising corner's distance from P's origin (x_N + r_N for θ > 0, −(x_1 − r_1)
// for θ < 0); π/2 when l is deeper or no corner rises.
double tilt_limit_in_hole(const Row& row, double l, Tilt tilt);

// The sites touching (gap ≤ touch_tolerance) at a pose: the state at one pose.
RowSiteSet touching_sites(const Row& row, const Pose& pose);

// The offsets x0 at which the pegs fit at depth l and tilt θ (states.hpp:
// FitInterval, with the sites that set the ends instead of a sentence).
struct RowFit {
  bool empty = true;
  double lo = 0, hi = 0;     // lo ≤ x0 ≤ hi when not empty
  RowSite lo_site, hi_site;  // the sites whose bounds are lo and hi
  RowSiteSet at_lo, at_hi;   // when not empty: the sites whose gap is 0 at lo, at hi
  bool in_hole = true;       // false when a tip corner is above the mouths' plane
};
// Throws InputError for l ≤ 0, |θ| ≥ π/2 or NaN. Does not validate the row.
RowFit fit(const Row& row, double l, double theta);

// The largest tilt at a depth (states.hpp: LargestTilt) and the pair of sites
// that bounds it: the lower bound and the upper bound that meet there.
struct RowLargestTilt {
  Tilt tilt = Tilt::Plus;
  double theta = 0;    // signed
  double x0 = 0;       // the fit interval's midpoint there
  RowSiteSet active;   // gap ≤ touch_tolerance at (x0, l, θ)
  RowSite lower, upper;  // the sites setting the interval's ends at θ (a pair of `active`
                         // when limit is Contact)
  TiltLimit limit = TiltLimit::Contact;
};
// The first tilt at which some upper bound meets some lower one; stops where a
// tip corner reaches the mouths' plane or at 1.4 rad. Solved directly
// (largest_tilt_direct), by the certified steps where that cannot certify its
// answer (largest_tilt_stepped). Validates the row and l > 0.
RowLargestTilt largest_tilt(const Row& row, double l, Tilt tilt);
// The same for a row validate(row) has accepted, without validating it again
// (the tolerance study validates each sample once); l is still checked. A row
// validate refuses gives an unspecified answer.
RowLargestTilt largest_tilt_of_valid(const Row& row, double l, Tilt tilt);
// The two searches behind largest_tilt, for tests and benchmarks; neither
// validates. The reference: states.hpp's certified second-order steps over
// every (upper, lower) pair of bounds, stopping where a pair's width is within
// 1e-15 of the holes' extent (the noise) of zero.
RowLargestTilt largest_tilt_stepped(const Row& row, double l, Tilt tilt);
// Without steps: Newton's method on the fit's width W(θ) from its first-order
// zero, W(0)/l, then a certificate that no pair of bounds comes within the
// noise of closing before it (each pair's width is a quartic in tan(θ/2); its
// Bernstein coefficients over the whole range bound it, O(N) for all pairs).
// The answer is the zero, within the stepped search's own resolution of its
// stop (4·noise/|W′|). Empty where it cannot certify: a fit (nearly) closed
// untilted, a width that opens again or grazes zero, a Newton failure.
std::optional<RowLargestTilt> largest_tilt_direct(const Row& row, double l, Tilt tilt);

// The depth at which pegs tilted by θ (≠ 0) stop going in (states.hpp:
// FormingDepth): the largest depth with a fit. At fixed θ every bound is
// affine in l (a mouth bound moves by tan θ per unit depth, a tip bound not at
// all), so it is the least ratio over the pairs of an upper and a lower bound
// that close as l grows — exact, O(N²). `lower`/`upper`: the closing pair.
struct RowFormingDepth {
  bool exists = false;  // false: no depth fits at this tilt with every peg in its hole
  double l = 0, x0 = 0;
  RowSiteSet active;
  RowSite lower, upper;
  std::string reason;   // when !exists
};
// Validates the row; throws InputError for |θ| ≥ π/2 or NaN.
RowFormingDepth forming_depth(const Row& row, double theta);

// The state reached at a depth: the largest tilt's touching sites, and for two
// pegs the paper's mode they are (states.hpp: paper_mode, sites mapped).
struct RowState {
  RowSiteSet active;
  Tilt tilt = Tilt::Plus;
  TiltLimit limit = TiltLimit::Contact;
  std::optional<Mode> mode;  // N = 2 only
};
RowState state_reached(const RowLargestTilt& lt, int pegs);
RowState state_reached(const Row& row, double l, Tilt tilt);
// Readable: for two pegs the paper's name (states.hpp: name_state) followed by
// the sites, "two-point outer contact (paper §2.3): peg1.left.mouth +
// peg2.right.tip"; otherwise "peg2's own two-point contact (…)", "contact at
// …", "no contact", "peg3 leaves its hole (…)".
std::string state_name(const RowState& st, int pegs);

// The touching sites as friction contacts (state_wedging.hpp: site_contacts),
// named by site; and wedging_test over them, any number of contacts. Without a
// witness two contacts go by two_contact_wedging and more by wedging_possible
// (no contacts kept).
std::vector<FrictionContact> site_contacts(const Row& row, Friction f, const Pose& pose,
                                           RowSiteSet sites);
StateWedging state_wedging(const Row& row, Friction f, const Pose& pose, RowSiteSet sites,
                           bool witness = true);

// The state where pegs tilted by θ get stuck (state_wedging.hpp:
// FormingState): forming_depth, the state of its touching sites and its
// wedging (with a witness).
struct RowFormingState {
  RowFormingDepth depth;
  RowState state;
  std::string name;  // state_name, or the reason when no depth fits
  StateWedging wedging;
};
RowFormingState forming_state(const Row& row, Friction f, double theta);

// The states of both tilt signs at one depth, as state_wedging.hpp's
// DepthStates for two pegs (without the paper's sliding lines): the largest
// tilt, the state reached, its name and its wedging. What `dualpeg states
// --parts` computes. Validates the row and l > 0 (largest_tilt).
struct RowTiltState {
  RowLargestTilt largest;
  RowState state;
  std::string name;  // state_name
  StateWedging wedging;
};
struct RowDepthStates {
  double depth = 0;
  std::array<RowTiltState, 2> tilts;  // [0] tilt "+", [1] tilt "−"
};
RowDepthStates states_at_depth(const Row& row, Friction f, double l, bool witness = true);
// At `samples` ≥ 2 depths evenly from lo to hi, each handed to `each` as soon
// as it is known (without witnesses; memory independent of `samples`); stops
// on Ctrl-C (cancel.hpp).
void sweep_depths(const Row& row, Friction f, double lo, double hi, int samples,
                  const std::function<void(const RowDepthStates&)>& each);

}  // namespace dualpeg
