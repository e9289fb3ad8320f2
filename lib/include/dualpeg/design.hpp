// dualpeg — choosing the support compliance: the (Kx, Kθ, Lc) within given
// bounds that inserts without jamming or wedging for every error in a box and
// every friction coefficient in a range, with the least peak insertion force.
//
// What it is for: insertion.hpp answers "what happens with THIS compliance and
// THIS error". A user choosing an RCC or a compliant wrist knows only bounds on
// what can be built and a tolerance box on the robot's error (ε0, θ0) and on μ.
// This interface searches the compliance box for the design whose worst case
// over the error box and the μ range still inserts, and among those the one
// whose worst peak insertion force is least (issue 13, "design").
//
// The functions of a compliance c (worst over a set of scenarios s = (ε0, θ0, μ),
// each one insert() run of insertion.hpp over the same depth and steps):
//   F(c) = max_s peak_fz(c, s)           the objective (peak insertion force)
//   G(c) = min_s margin(c, s)            the constraint G(c) ≥ 0
// where the margin of one run is (scenario_margin):
//   • inserted: the wedge reserve, the least over the sliding steps with
//     contacts pushed from opposite sides (normals with opposite x
//     components) of max(α_i, α_j) − atan μ over such pairs i, j, α_i the angle
//     between contact i's normal and the line to contact j. Two contacts can
//     wedge only when that line lies inside both friction cones (α_i, α_j ≤
//     atan μ; wedging.hpp), so a positive reserve says the pair cannot wedge;
//     for two-point contact of dual pegs it is atan(l/(Sp ± d)) − atan μ, > 0
//     exactly beyond docs/design.md's l > μ(Sp ± d). A run without such a step gets
//     π/2 − atan μ (contacts level with each other).
//   • jammed or wedged: −(1 − l_end/l_max), minus the part of the depth not
//     reached (in (−1, 0)).
//   • a scenario whose run throws SolverError counts as −1 and is counted in
//     DesignEvaluation::failures (a design with a failure is never feasible).
// F and G are piecewise smooth in c at best (max/min over scenarios and steps,
// and the run's states change with c), and a margin jumps when a state
// appears. Hence the solvers:
//   • NLopt: DIRECT-L (global, derivative-free) on a penalised objective
//     (feasible points F/F_centre; infeasible 1e3·(1 − G)), then COBYLA
//     (local, derivative-free, G ≥ 0 as a constraint) from its best point.
//   • Ipopt: F and G with central finite-difference gradients (step 1e-3 of
//     the box in the scaled coordinates), L-BFGS Hessian, G ≥ 0 as the
//     constraint, from the box centre. The differences are of a nonsmooth
//     function: Ipopt is a local refinement, and its answer is checked like
//     the others (it may stop without convergence; its status is reported).
//   • The reference (no optimiser): every point of a grid over the compliance
//     box.
// The search works in scaled coordinates: log Kx, log Kθ (stiffnesses span
// decades) and Lc, each mapped to [0, 1]; a degenerate bound (lo = hi) fixes
// the coordinate. The solvers evaluate F, G on the CORNERS of the error box
// (× the μ points); every answer is then checked on the full error grid
// (box_points² × mu_points scenarios), and that check decides feasibility.
//
// Typical use:
//   DesignProblem d{g, holes, Chamfer{0.5}, {{-0.3, 0.3}, {-0.002, 0.002}}, {0.15, 0.25},
//                   {{1, 100}, {1e2, 1e5}, {0, 60}}, 12.0, 100};
//   validate(d);                                   // InputError naming the field
//   DesignResult r = design(d, DesignSolver::NLopt);
//   DesignResult ref = design_reference(d, 3);
//   r.feasible, r.compliance, r.check.worst, r.check.margin ...
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "dualpeg/envelope.hpp"  // Range
#include "dualpeg/insertion.hpp"
#include "dualpeg/vocabulary.hpp"

namespace dualpeg {

// The robot's error box: ε0 ∈ [lo, hi], θ0 ∈ [lo, hi] (rad).
struct ErrorBox {
  Range eps0, theta0;
};

// The compliance box's axes, named as its fields ("bounds.kx") and Python's keys.
enum class ComplianceAxis { Kx, Ktheta, Lc };
inline constexpr Vocabulary<ComplianceAxis, 3> kComplianceAxes = {
    {{ComplianceAxis::Kx, "kx"}, {ComplianceAxis::Ktheta, "ktheta"}, {ComplianceAxis::Lc, "lc"}}};
static_assert(in_enum_order(kComplianceAxes));

// Bounds of the compliance box.
struct ComplianceBounds {
  Range kx, ktheta, lc;
  const Range& operator[](ComplianceAxis a) const {
    return a == ComplianceAxis::Kx ? kx : a == ComplianceAxis::Ktheta ? ktheta : lc;
  }
  Range& operator[](ComplianceAxis a) { return const_cast<Range&>(std::as_const(*this)[a]); }
};
// A stiffness (> 0) or the height Lc (>= 0): envelope.hpp's rule for the axis's range.
constexpr RangeKind range_kind(ComplianceAxis a) {
  return a == ComplianceAxis::Lc ? RangeKind::Height : RangeKind::Stiffness;
}

// What the design minimises (one table per word set: vocabulary.hpp).
enum class DesignObjective { PeakFz };
inline constexpr Vocabulary<DesignObjective, 1> kDesignObjectives = {{{DesignObjective::PeakFz, "peak-fz"}}};
static_assert(in_enum_order(kDesignObjectives));
std::string_view objective_name(DesignObjective o);        // "peak-fz"
DesignObjective parse_objective(std::string_view text);    // throws InputError (field "objective")

struct DesignProblem {
  Parts parts;  // the pegs and the holes' pitch (μ is the range's)
  Holes holes;
  Chamfer chamfer;
  // A row of pegs instead (design --parts, insertion.hpp's RowInsertionProblem):
  // its pegs, holes and chamfers stand for parts, holes and chamfer, unused then.
  std::optional<Row> row;
  ErrorBox errors;
  Range mu;
  ComplianceBounds bounds;
  double depth_max = 0;  // as InsertionProblem
  int steps = 0;
  int box_points = 5;    // error grid of the check: points per axis, ends included (≥ 2)
  int mu_points = 2;     // μ values of every scenario set, ends included (≥ 1; 1: μ_lo = μ_hi)
  DesignObjective objective = DesignObjective::PeakFz;
};

// The fields the InputErrors of validate and design_reference name (errors.hpp:
// InputError::field()); each front end spells every one (the command line's
// flags, Python's keywords). A message from insert()'s validate keeps its own
// fields (insertion.hpp), within the corner's message of "error_box".
inline constexpr std::array<std::string_view, 14> kDesignFields = {
    "error_box", "error_box.eps", "error_box.theta", "mu_range", "bounds.kx", "bounds.ktheta",
    "bounds.lc", "box_points", "mu_points", "objective", "reference_points",
    "global_evaluations", "local_evaluations", "ipopt_iterations"};  // the last three: DesignOptions

// Throws InputError naming the field (kDesignFields): the parts and chamfer, every range
// (lo ≤ hi, no NaN), Kx, Kθ bounds > 0 and finite, Lc bounds ≥ 0 and finite,
// μ in (0, ∞), box_points in 2..50, mu_points in 1..20, and every corner of
// the error box entering at both Lc bounds (insertion.hpp's validate, its
// "does not enter" message prefixed by the corner).
void validate(const DesignProblem& d);

// One case of the worst-case sets.
struct Scenario {
  double eps0 = 0, theta0 = 0, mu = 0;
};
// The corners of the error box × the μ points (what the solvers use).
std::vector<Scenario> corner_scenarios(const DesignProblem& d);
// The box_points × box_points error grid × the μ points (the check).
std::vector<Scenario> grid_scenarios(const DesignProblem& d);

// The InsertionProblem of one compliance and scenario (of a row: d.row set).
InsertionProblem insertion_problem(const DesignProblem& d, const Compliance& c, const Scenario& s);
RowInsertionProblem row_insertion_problem(const DesignProblem& d, const Compliance& c, const Scenario& s);

// The margin of one run (see the file comment), from its steps.
double scenario_margin(const InsertionProblem& p, const InsertionResult& r);
double scenario_margin(const RowInsertionProblem& p, const RowInsertionResult& r);

struct ScenarioResult {
  Scenario scenario;
  InsertionOutcome outcome = InsertionOutcome::Inserted;
  bool failed = false;  // the run threw SolverError (message in `failure`)
  std::string failure;
  double depth = 0;     // where it ended
  double peak_fz = 0;
  double margin = 0;
};

// F and G of one compliance over a scenario set, and the worst scenario (the
// least margin, then the larger peak force; margins equal to round-off and
// peaks within 1e-6 relative tie, and the first of a tie in `scenarios` is
// the worst).
struct DesignEvaluation {
  Compliance compliance;
  double peak_fz = 0;   // F
  double margin = 0;    // G
  ScenarioResult worst;
  int failures = 0;
  bool feasible() const { return failures == 0 && margin >= 0; }
};
DesignEvaluation evaluate_design(const DesignProblem& d, const Compliance& c,
                                 const std::vector<Scenario>& scenarios);

enum class DesignSolver { NLopt, Ipopt };
inline constexpr Vocabulary<DesignSolver, 2> kDesignSolvers = {
    {{DesignSolver::NLopt, "nlopt"}, {DesignSolver::Ipopt, "ipopt"}}};
static_assert(in_enum_order(kDesignSolvers));
std::string_view design_solver_name(DesignSolver s);  // "nlopt", "ipopt"

// The solvers a front end runs before the grid reference: one or both.
enum class DesignSolvers { NLopt, Ipopt, Both };
inline constexpr Vocabulary<DesignSolvers, 3> kDesignSolverChoices = {
    {{DesignSolvers::NLopt, "nlopt"}, {DesignSolvers::Ipopt, "ipopt"}, {DesignSolvers::Both, "both"}}};
static_assert(in_enum_order(kDesignSolverChoices));
// The solvers of a choice, in the order they run.
std::vector<DesignSolver> solvers_of(DesignSolvers choice);
// Throws InputError naming `field` for any other word.
DesignSolvers parse_design_solvers(std::string_view text, std::string_view field);

struct DesignOptions {  // each in 1..100000 (design() throws InputError naming the field)
  int global_evaluations = 60;  // NLopt DIRECT-L's budget
  int local_evaluations = 40;   // COBYLA's budget
  int ipopt_iterations = 15;    // Ipopt's max_iter (each costs 1 + 2·dims evaluations)
};
void validate(const DesignOptions& o);  // InputError naming the field
// InputError "reference_points" unless 2 <= grid_points <= 20 (design_reference's).
void validate_reference_points(int grid_points);

struct DesignResult {
  std::string method;          // "nlopt", "ipopt", "grid"
  std::string status;          // the solver's own stop reason ("grid" for the reference)
  Compliance compliance;       // the answer (the best feasible point found on the corners,
                               // else the point with the largest G)
  DesignEvaluation corners;    // F, G of the answer on the corner set
  DesignEvaluation check;      // on the full error grid: decides `feasible`
  bool feasible = false;
  double best_margin = 0;      // the largest G seen on the corners (the answer's when infeasible)
  int evaluations = 0;         // compliances evaluated on the corner set
  double seconds = 0;
};

// The design by a solver (see the file comment). Validates d. Throws
// SolverError only for an internal failure of NLopt or Ipopt themselves;
// an infeasible box is a result (feasible = false).
DesignResult design(const DesignProblem& d, DesignSolver s, const DesignOptions& o = {});

// The reference without an optimiser: every point of a grid with
// `grid_points` values per free scaled coordinate (ends included), each
// evaluated on the corner set; the best feasible point (least F), else the
// largest G; then checked on the full error grid like the solvers' answers.
DesignResult design_reference(const DesignProblem& d, int grid_points);

// What the front ends run (`dualpeg design`, Python's design()): the chosen
// solvers, then the grid reference, and the design chosen among them: the
// feasible answer with the least checked peak force, else the one with the
// largest checked margin.
struct DesignStudy {
  std::vector<DesignResult> runs;  // the solvers' in order, then the reference (last)
  std::size_t chosen = 0;          // index into runs
  const DesignResult& reference() const { return runs.back(); }
  const DesignResult& best() const { return runs[chosen]; }
};
// Validates every input first. on_stage, when given, is told each stage's
// name before it runs ("NLopt", "Ipopt", "grid reference").
DesignStudy design_study(const DesignProblem& d, DesignSolvers solvers, const DesignOptions& o,
                         int reference_points, const std::function<void(const char*)>& on_stage = {});

}  // namespace dualpeg
