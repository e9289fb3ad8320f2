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
// The model (ranges, parametrisation, the tilt line, EnvelopeProblem) is in
// envelope_model.hpp, with the structure the references use; the whole study
// the command line and Python run (both references, the solvers with the
// Ipopt → NLopt fallback, the region, the worst case, the fan) is
// envelope_study() at the end.
//
// Typical use:
//   EnvelopeProblem p(Mode::ThreePointOuter, g, {.k = {0.5, INFINITY}});
//   Envelope e = compute_envelope(p, 1001, {.solver = Solver::NLopt});
//   Envelope ref = reference_envelope(p, 1001, Reference::Structure);
//   GuaranteedRegion gr = guaranteed_region(p, e);
//   Verdict v = classify(gr.region, g.r(), {fx, fz, m});
#pragma once

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dualpeg/envelope_model.hpp"

namespace dualpeg {

enum class Solver { Ipopt, NLopt };
std::string_view solver_name(Solver s);   // "ipopt", "nlopt"

// NLopt's global stage (run on the first X, then the local SLSQP is warm-started).
enum class NloptGlobal { DirectL, MlslLds };
// "direct-l", "mlsl"; throws InputError naming `field` for any other word.
NloptGlobal parse_nlopt_global(std::string_view name, std::string_view field);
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

// ---------------------------------------------------------------------------
// The envelope study: what `dualpeg envelope` and Python's envelope() run.

// Which solvers sweep: one, or both (Ipopt, then NLopt, whose envelope is the
// answer).
enum class EnvelopeSolvers { Ipopt, NLopt, Both };
// "ipopt", "nlopt", "both"; throws InputError naming `field` for any other word.
EnvelopeSolvers parse_envelope_solvers(std::string_view name, std::string_view field);

struct EnvelopeStudyOptions {
  int samples = 201;  // X samples (compute_envelope)
  EnvelopeSolvers solvers = EnvelopeSolvers::NLopt;
  EnvelopeOptions solve;  // its `solver` is set for each sweep
  // The references (no optimiser) every sweep is compared with: the
  // structure one, and the grid for information, budgeted to cost about what
  // a sweep does (2e7 line evaluations, never fewer points than the box
  // corners). Off: no deviations (SolverRun's are NaN).
  bool references = true;
  // The fan's k values (q: the q range's low end), the command line's default.
  std::vector<double> fan_k = {0, 0.25, 0.5, 1, 2, 4, std::numeric_limits<double>::infinity()};
  // Called with the name of each stage as it starts (progress), and with each
  // note as it is made; either may be empty.
  std::function<void(std::string_view)> on_stage, on_note;
};

struct SolverRun {
  Solver solver = Solver::NLopt;
  Envelope envelope;
  double deviation = 0, deviation_grid = 0;  // max_deviation from the references
};

struct EnvelopeStudy {
  Envelope structure, grid;  // the references (empty when not asked for)
  int grid_points = 0;
  std::vector<SolverRun> runs;     // the sweeps that answered, in order
  std::vector<std::string> notes;  // e.g. the fallback taken
  GuaranteedRegion region;         // of envelope()
  WorstCase worst;
  Geometry fan_geometry;           // the problem's at μ = μ_lo
  double fan_q = 1;                // the q of every fan line (1 without q)
  Fan fan;                         // tilt +
  // The answer: the last sweep's envelope (NLopt's when both ran).
  const Envelope& envelope() const { return runs.back().envelope; }
};

// Runs the study. Ipopt is the exact-Hessian option; when its sweep throws
// SolverError (e.g. four-point, k, q in 0:inf, mu in 0.01:10) NLopt sweeps
// instead and a note says so. Throws what the sweeps and fan throw
// (InputError, SolverError: NLopt's failure has no fallback).
EnvelopeStudy envelope_study(const EnvelopeProblem& p, const EnvelopeStudyOptions& o);

}  // namespace dualpeg
