// dualpeg — worst cases over the unknown force ratios k, q (and friction μ).
//
// In three-point outer, three-point inner and four-point contact (paper
// §2.4–2.6) the split of load between parallel contacts — the force ratios
// k (and q) — is unknown in practice, and μ is rarely known exactly. Given
// admissible ranges k ∈ [k_lo, k_hi], q ∈ [q_lo, q_hi] (hi may be +∞) and
// μ ∈ [μ_lo, μ_hi], this interface answers:
//   * the envelope: for each X, the least and the greatest value of the tilt-"+"
//     sliding line Y⁺(X; k, q, μ) over the ranges, with the arguments attaining
//     them, found by optimisation (Ipopt with exact derivatives, or NLopt);
//   * the guaranteed region: the wrenches that slide for EVERY admissible
//     (k, q, μ) — the intersection of the slide regions (docs/design.md) — and the
//     most restrictive single configuration (the least region area);
//   * the fan: the lines for a list of (k, q) and the cone apex (paper §3, 4.1–4.3);
//   * two references that use no optimiser, to check the solvers against.
//
// Parametrisation. The model depends on k only through the share
// t_k = k/(1+k) ∈ [0, 1] (equilibrium.hpp: f_base = g/(1+k) = (1−t)·g,
// f_tied = g·k/(1+k) = t·g), likewise q through t_q. Every optimiser and grid
// works in (t_k, t_q, μ): k = ∞ is t = 1, a finite bound.
//
// Structure (used only by the structure reference, which checks its μ form on a
// fourth μ; the tests compare it with the grid; proved with GiNaC on the
// symbolic model in tests/verify/test_envelope_structure.cpp):
// at fixed X and μ the line value is
// affine in t_k and in t_q (eqs. 15, 19, 23 are linear in k/(1+k)), with a
// constant sign of ∂Y/∂t inside the strip |X| ≤ 1/μ (the cone apex sits on the
// strip's edge), so its extremes over a t-range are at the range ends; in μ,
// Y = A·μ + B/μ + C with B = ±l/(2r) (λ = l/(2rμ)), so an extremum over a
// μ-range can be interior, at μ* = √(B/A).
//
// Typical use:
//   EnvelopeProblem p(Mode::ThreePointOuter, g, {.k = {0.5, INFINITY}});
//   Envelope e = compute_envelope(p, 1001, {.solver = Solver::NLopt});
//   Envelope ref = reference_envelope(p, 1001, Reference::Structure);
//   GuaranteedRegion gr = guaranteed_region(p, e);
//   Verdict v = classify(gr.region, g.r(), {fx, fz, m});
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dualpeg/diagram.hpp"

namespace dualpeg {

// A closed interval [lo, hi] of admissible values.
struct Range {
  double lo = 0, hi = 0;
  bool degenerate() const { return lo == hi; }
};

// What a range holds: force ratios are ≥ 0 and may reach +∞; friction and a
// stiffness are finite and > 0; a height (the compliance centre's) is finite
// and ≥ 0.
enum class RangeKind { ForceRatio, Friction, Stiffness, Height };

// Throws InputError naming `what` unless lo ≤ hi, neither is NaN, and the kind's
// domain holds (ratio: 0 ≤ lo, hi ≤ +∞; friction, stiffness: 0 < lo, hi < ∞;
// height: 0 ≤ lo, hi < ∞). The message names the kind's quantity.
void validate(const Range& r, std::string_view what, RangeKind kind);
// Parses "LO:HI" (numbers; "inf" allowed for ratios), validates it, and throws
// InputError naming `what` and quoting the text when it is malformed.
Range parse_range(std::string_view text, std::string_view what, RangeKind kind);

// t = k/(1+k) ∈ [0, 1] (k = ∞ → 1) and its inverse (t = 1 → ∞).
double ratio_to_share(double k);
double share_to_ratio(double t);

// One configuration of the unknowns.
struct Parameters {
  double k = 1, q = 1, mu = 0;
};

// The admissible ranges. An unset μ range means the geometry's μ.
struct ParameterBox {
  Range k{1, 1};
  std::optional<Range> q;   // only for four-point contact
  std::optional<Range> mu;
};

// The value of one tilt's sliding line as a function of (X; t_k, t_q, μ), with
// exact first and second derivatives in p = (t_k, t_q, μ).
//
// Built from the lib's model: the two group columns c_0, c_1 of the
// EquilibriumSystem (equilibrium.hpp) are multi-affine in (t_k, t_q, μ) —
// shares (1−t, t), contact columns (n, −μ, z·n + μ·x) — so they are taken from
// EquilibriumSystem::group_matrix() at the 8 corners (t_k, t_q ∈ {0, 1},
// μ ∈ {μ_a, μ_b}) and interpolated. The line is the plane through c_0, c_1:
// with v = c_0 × c_1,  Y = −(v_x·X + v_z)/(r·v_M)  (the lib's sliding_line).
// Derivatives follow by the product rule on v and the quotient rule on Y.
class LineModel {
 public:
  using Vec3 = std::array<double, 3>;
  // Throws InputError when the mode's tilt does not have exactly two force
  // groups (one-point contact) or the geometry is invalid. mu_a ≠ mu_b are the
  // interpolation nodes (any two positive values; best the range ends).
  LineModel(Mode m, Tilt t, const Geometry& g, double mu_a, double mu_b);

  double value(double X, const Vec3& p) const;
  // Value, gradient ∂Y/∂p and Hessian ∂²Y/∂p² (symmetric, full).
  double value(double X, const Vec3& p, Vec3& grad, std::array<Vec3, 3>& hess) const;

 private:
  // corner_[g][a][b][c]: group g's column at t_k = a, t_q = b, μ = mu node c.
  Eigen::Vector3d corner_[2][2][2][2];
  double mu_a_, mu_b_, r_;
};

enum class Solver { Ipopt, NLopt };
std::string_view solver_name(Solver s);   // "ipopt", "nlopt"
Solver parse_solver(std::string_view s);  // throws InputError

// NLopt's global stage (run on the first X, then the local SLSQP is warm-started).
enum class NloptGlobal { DirectL, MlslLds };
// NLopt's local algorithm (also MLSL's local stage): SLSQP (the default),
// CCSAQ or L-BFGS (all gradient-based, bound-constrained).
enum class NloptLocalSolver { Slsqp, Ccsaq, Lbfgs };

struct EnvelopeOptions {
  Solver solver = Solver::NLopt;
  NloptGlobal nlopt_global = NloptGlobal::DirectL;
  // Iteration limit of each local solve (Ipopt max_iter, NLopt maxeval). A
  // solve that stops on it without meeting the optimality check below throws
  // SolverError.
  int max_iterations = 200;
  // First-order check applied to every local answer: the projected gradient
  // (zero components pointing out of the box at an active bound) must be
  // ≤ kkt_tolerance·(1 + |∇Y|). Otherwise SolverError.
  double kkt_tolerance = 1e-6;
  NloptLocalSolver nlopt_local = NloptLocalSolver::Slsqp;
};

// One extremum of the tilt line at one X: its value and the arguments.
struct Extremum {
  double value = 0;
  Parameters at;
};

struct EnvelopeSample {
  double x = 0;
  Extremum upper_min, upper_max;  // tilt "+" line: least and greatest value
  // The tilt "−" line's extremum on its slide side (max when wrenches below
  // it jam, min otherwise): the other edge of the guaranteed region.
  Extremum lower_guard;
};

struct SolverStats {
  int local_solves = 0;   // optimiser runs (global stage included)
  long iterations = 0;    // Ipopt iterations / NLopt evaluations, summed
  long evaluations = 0;   // objective evaluations, summed
  double seconds = 0;     // wall time of the sweep
};

struct Envelope {
  double x_limit = 0;     // the samples span [−x_limit, x_limit]
  std::vector<EnvelopeSample> samples;
  SolverStats stats;
};

// The problem: a mode (three-point outer/inner or four-point), its geometry
// and the ranges. The X-range is the strip valid for every admissible μ,
// |X| ≤ 1/μ_hi (with a fixed μ: the one-point boundaries ±1/μ of eq. 3).
class EnvelopeProblem {
 public:
  // Throws InputError for a mode without a force ratio, a q range on a mode
  // without q, an invalid range or geometry. Does NOT check the mode's Sp/Sh
  // condition (the CLI does, geometry.hpp: check_mode_condition).
  EnvelopeProblem(Mode m, const Geometry& g, ParameterBox box);

  Mode mode() const { return mode_; }
  const Geometry& geometry() const { return g_; }
  const ParameterBox& box() const { return box_; }
  bool uses_q() const;
  double x_limit() const { return 1.0 / mu_hi(); }
  double mu_lo() const;
  double mu_hi() const;
  // The optimisation box in p = (t_k, t_q, μ); an unused or degenerate
  // coordinate has lo = hi.
  std::array<Range, 3> share_box() const;
  Parameters parameters(const LineModel::Vec3& p) const;  // back to (k, q, μ)
  const LineModel& line(Tilt t) const { return t == Tilt::Plus ? plus_ : minus_; }
  // +1 when wrenches above the tilt's line jam (SlidingLine::jam_side); the
  // same at every corner of the box, else the constructor throws SolverError.
  int jam_side(Tilt t) const { return t == Tilt::Plus ? jam_plus_ : jam_minus_; }
  // The X samples: n ≥ 2 evenly spaced points from −x_limit to x_limit.
  std::vector<double> x_samples(int n) const;

 private:
  Mode mode_;
  Geometry g_;
  ParameterBox box_;
  LineModel plus_, minus_;
  int jam_plus_ = 1, jam_minus_ = -1;
};

// The envelope by optimisation. For each X and each objective (min Y⁺, max Y⁺,
// the "−" line's guard), a local solve is started from the previous X's answer
// (warm start) and from the best vertex of the box; on the first X the solver
// also runs a global stage (NLopt: DIRECT-L or MLSL-LDS; Ipopt: every vertex
// as a start). Answers within 1e-7 of a bound are snapped to it when that does
// not worsen the objective (interior-point answers sit a hair inside).
// Throws InputError for n < 2, SolverError when a solve fails the check.
Envelope compute_envelope(const EnvelopeProblem& p, int samples, const EnvelopeOptions& o = {});

// References that use no optimiser.
//  Grid: every point of a grid in (t_k, t_q, μ) with `grid_points` values per
//    free coordinate, ends included (so every box corner is on it), each line
//    from the lib's mode_line; exact when μ is fixed (extremes at corners),
//    within the grid's resolution otherwise. grid_points = 0 picks ~20000
//    points per X in all.
//  Structure: the t-vertices of the box and, in μ, the ends and the stationary
//    point μ* = √(B/A) of Y = A·μ + B/μ + C (A, B, C fitted from three lines,
//    the fit checked on a fourth; SolverError if it fails). Exact.
enum class Reference { Grid, Structure };
Envelope reference_envelope(const EnvelopeProblem& p, int samples, Reference kind,
                            int grid_points = 0);

// The largest |difference| of upper_min, upper_max and lower_guard values.
double max_deviation(const Envelope& a, const Envelope& b);

// The wrenches that slide for every admissible (k, q, μ):
//   {|X| ≤ 1/μ_hi,  guard⁻(X) ≤ Y ≤ guard⁺(X)}  (for the usual jam sides),
// guard⁺ = min Y⁺ over the box (concave in X: a minimum of lines), guard⁻ =
// max Y⁻ (convex). The polygon joins the envelope's samples by chords, so it
// lies inside the exact region (conservative); `outer_area` is the area of
// the intersection of the extremal lines found at the samples, which contains
// the exact region: exact area ∈ [region.area, outer_area] (equal when μ is
// fixed). An empty region (no wrench slides for all) has no vertices, area 0.
struct GuaranteedRegion {
  Region region;
  double outer_area = 0;
};
GuaranteedRegion guaranteed_region(const EnvelopeProblem& p, const Envelope& e);
// The same from the ranges in one call (what `classify --k-range …` uses):
// EnvelopeProblem(m, g, box), compute_envelope(samples, o), guaranteed_region.
// `region` works with classify(region, g.r(), w) (diagram.hpp).
GuaranteedRegion guaranteed_region(Mode m, const Geometry& g, const ParameterBox& box,
                                   int samples = 401, const EnvelopeOptions& o = {});

// The most restrictive single configuration: the (k, q, μ) of the box whose
// slide region (jamming_region with that μ) has the least area. NLopt DIRECT-L
// over the box, then BOBYQA from its best point and from every box vertex.
struct WorstCase {
  Parameters at;
  double area = 0;
  long evaluations = 0;
};
WorstCase worst_case(const EnvelopeProblem& p);

// The fan of lines for a list of force ratios at the geometry's μ, and its
// apex: the point common to all lines (least squares), when every line passes
// within 1e-9·(1 + |apex|) of it — paper §3, claims 4.1–4.3.
struct FanLine {
  ForceRatios kq;
  SlidingLine line;
};
struct Fan {
  Tilt tilt = Tilt::Plus;
  std::vector<FanLine> lines;
  std::optional<Eigen::Vector2d> apex;
};
Fan fan(Mode m, const Geometry& g, const std::vector<ForceRatios>& ratios,
        Tilt t = Tilt::Plus);

}  // namespace dualpeg
