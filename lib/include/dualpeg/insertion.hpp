// dualpeg — quasi-static insertion of dual pegs held by a compliant support:
// the pose, contact forces and insertion force at every depth step, and where
// (if anywhere) the pegs jam or wedge.
//
// What it is for: a jamming diagram (diagram.hpp) says whether a given wrench
// jams in a given contact state. A user who holds the pegs through a
// compliance (a remote centre compliance, RCC, or a compliant wrist) with some
// lateral and angular error asks what happens as the robot pushes them in:
// which states occur (chamfer crossing, one-point, two-point, ...), what force
// it takes, and whether it jams or wedges. This is Whitney's quasi-static
// insertion model (D. E. Whitney, "Quasi-static assembly of compliantly
// supported rigid parts", ASME J. Dyn. Sys. Meas. Control 104:65–77, 1982),
// carried to two pegs with exact planar kinematics (parts.hpp, chamfer.hpp).
//
// The model (frames of parts.hpp: hole frame H, pegs' frame P with origin O
// midway between the tips; pose (x0, l, θ) of O in H):
//   • The support point S is on the pegs' axis at height Lc above O:
//       S_H = (x0 − Lc·sin θ, l − Lc·cos θ).
//     The robot holds S through a lateral spring Kx and an angular spring Kθ
//     around a reference that starts at lateral error ε0 and angular error θ0
//     and moves straight down; axially the support is rigid: the robot
//     prescribes S's depth z_S (so l = z_S + Lc·cos θ). On the pegs the support
//     applies F_x = −Kx·(S_x − ε0), the axial reaction F_z (unknown, > 0
//     pushes in) at S, and the moment −Kθ·(θ − θ0).
//   • Each touching site i carries N_i ≥ 0 along its exact normal n_i
//     (chamfer.hpp) and, sliding, the friction μ·N_i along the tangent t_i that
//     opposes insertion (t_i ⊥ n_i, t_i pointing up, −z). Quasi-static: no
//     inertia; static = kinetic friction (as the paper).
//   • At each step the pose is the equilibrium: support wrench + contact
//     forces = 0 (3 rows at O), every gap ≥ 0, the touching gaps = 0, and the
//     axial constraint. It is found in two stages:
//       1. A minimiser (InsertionOptions::solver: the active-set SQP of
//          insertion_step.hpp, or Ipopt) finds the least elastic energy plus
//          the friction work,
//            ½Kx·(S_x − ε0)² + ½Kθ·(θ − θ0)² − Σ μ·N̂_i·t̂_i·p_i(q),
//          over q = (x0, θ, l) subject to gap_i(q) ≥ 0 and S_z(q) = z_S, with
//          the friction forces N̂_i, t̂_i frozen at the previous step (the
//          incremental form of frictional contact), from the previous pose
//          moved down with the support; its multipliers are the normal
//          forces. It names the touching sites (the active set).
//       2. The exact equilibrium on that active set — (3 + k + 1) equations in
//          the spring deflections (S_x − ε0, θ − θ0), l, the k normal forces
//          and F_z, friction at its limit with the normal forces of the
//          solution itself — is solved by Newton to round-off, and CHECKED:
//          N_i ≥ 0, every gap ≥ −2.5e-14·(Sh + R1 + R2) (−1e-12 for the
//          bundled parts), the balance residual ≤ 1e-10 relative
//          (|Σ wrench| / Σ |wrench|, moments divided by r), the sites on the
//          branch their pose puts them on (chamfer.hpp). When stage 1's set is
//          not consistent, a primal active-set search follows (add the most
//          penetrating site, drop the most negative normal force), then every
//          subset of the sites stage 1 left within 1e-4 of touching. Stage 1 is
//          skipped while the previous step's active set, or the primal search
//          started from it, ends on an equilibrium that passes the checks
//          (Newton from the previous step; when it does not, the step is
//          halved up to three times, the intermediate poses not recorded);
//          InsertionOptions::always_stage1
//          turns that off. With Ipopt, the one Ipopt application and problem
//          object of a run is reused from step to step (ReOptimizeTNLP).
//   • No sliding equilibrium at a step: every consistent active set needs
//     F_z < 0 (pulling) or a negative normal force. Then the touching contacts
//     are tested for wedging (a self-balanced force set inside their friction
//     cones); if they can wedge the outcome is Wedged, otherwise Jammed. That
//     last step is no equilibrium: it reports the stuck pose, the touching
//     sites and the springs' Fx and M there, but no F_z (no push moves the
//     pegs on: with the rigid axial support the force grows without bound),
//     no normal forces and no balance residual. The run's peak force is the
//     largest F_z on the way. Its diagram point is where the point goes as
//     the robot pushes harder: (0, Lc·sin θ / r).
//
//   • Events located: the steps of the grid are reached through internal
//     steps of an adaptive length (not recorded): doubling up to 1/8 of the
//     depth range while nothing changes, cut to just past the depth where an
//     event function (an open site's gap, a touching site's normal force and
//     its distance to its branch's end, the axial reaction), extrapolated
//     linearly, reaches zero. Where two solved depths differ in the touching
//     sites, in which of them are on a chamfer face or in sliding/stuck, the
//     change is located to 2.5e-11·max(1, range) in support depth by the
//     Illinois method on the first event function to cross (the old active
//     set followed past it by Newton; bisection on the change where none
//     crosses), and the steps on both sides are recorded with
//     InsertionStep::event. So the peak force (on a chamfer face it sits at
//     the corner's passing the lower edge) and every phase boundary are the
//     same for any number of steps.
// Validity: rigid parts, planar, quasi-static, Coulomb friction with the
// sliding sense fixed (insertion): InsertionStep::slip reports the actual slip
// of each contact so that a reversed slip (which the model does not cover) is
// seen; small-angle diagrams (the jamming region of the state) for the
// diagram point only — the forces are exact. No dynamics, no elastic parts
// (a wedged pair in reality deforms), axial support rigid.
//
// Typical use:
//   InsertionProblem p{g, Holes{5.025, 5.025}, Chamfer{0.5}, {kx, kθ, lc}, {ε0, θ0}, 10.0, 200};
//   validate(p);                       // InputError naming the field
//   InsertionResult r = insert(p);     // SolverError (with the depth) on failure
//   r.outcome == InsertionOutcome::Inserted, r.peak_fz, r.steps[i].forces ...
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "dualpeg/chamfer.hpp"
#include "dualpeg/diagram.hpp"
#include "dualpeg/row.hpp"
#include "dualpeg/states.hpp"

namespace dualpeg {

// The compliant support.
struct Compliance {
  double kx = 0;      // lateral stiffness at S (force / length), > 0
  double ktheta = 0;  // angular stiffness (moment / rad), > 0
  double lc = 0;      // height of S above O (the compliance centre), ≥ 0
};

// The robot's error relative to the holes when the pegs arrive.
struct SupportError {
  double eps0 = 0;    // lateral: the reference of S at x = ε0 in H
  double theta0 = 0;  // angular, rad (sign as Pose::theta)
};

struct InsertionProblem {
  Parts parts;          // the pegs and the holes' pitch (the depth is the run's)
  Friction friction;
  Holes holes;
  Chamfer chamfer;
  Compliance compliance;
  SupportError error;
  double depth_max = 0;  // the tips' nominal depth at the last step, > 0
  int steps = 0;         // number of depth steps, > 0 (steps + 1 records with the start)
};

// The same insertion for a row of pegs (row.hpp), each hole with its own
// chamfer: the support S on P's z axis at Lc above P's origin (for two pegs
// at ∓Sp/2, midway between the tips as above). For the pair given as a row
// (row_of) the run is the same physics through row_chamfer.hpp's kinematics:
// the same steps to round-off (tests/insertion/test_row_insertion.cpp).
inline constexpr int kMaxInsertionPegs = 8;  // 32 sites: the step solver's masks
struct RowInsertionProblem {
  Row row;
  Friction friction;
  Compliance compliance;
  SupportError error;
  double depth_max = 0;
  int steps = 0;
};

// Throws InputError naming the field: the parts (parts.hpp, chamfer.hpp),
// stiffnesses > 0 and finite with Kθ/(Kx·r²) and Lc/r within the scales
// double precision resolves (1e-12 to 1e12, as geometry.cpp's), Lc ≥ 0, depth_max > 0, steps in 1..10^6,
// |θ0| < 0.2 rad, and the error within the chamfer: "does not enter: lateral
// error 1.2 > chamfer 0.5 + clearance 0.05" (the tips' midpoint must land
// within W of the offsets that fit untilted). Fields (errors.hpp) a front end
// spells: "depth_max", and "error.eps0" ending the "does not enter" message.
void validate(const InsertionProblem& p);
// As for the pair, with validate(Row), at most kMaxInsertionPegs pegs (field
// "peg"), r the pegs' mean radius, and the landing within every hole's
// chamfer: x0 = ε0 + Lc·sin θ0 in [max_i (h_i − R_i − W_i − p_i + r_i),
// min_i (h_i + R_i + W_i − p_i − r_i)] (p, h the axes; "does not enter").
void validate(const RowInsertionProblem& p);

// Stage 1's solver: the dense active-set SQP of insertion_step.hpp (the
// default: no Ipopt in the run, thread-safe, no heap allocation a step, exact
// KKT), or Ipopt (StepNLP). The cross-check against Ipopt
// (tests/insertion/test_step_solver.cpp) and its differences are in
// benchmarks/results/insertion.md.
enum class StepSolver { ActiveSet, Ipopt };
std::string_view step_solver_name(StepSolver s);  // "active-set", "ipopt"
// Throws InputError naming `field` for any other name.
StepSolver parse_step_solver(std::string_view name, std::string_view field);

struct InsertionOptions {
  bool always_stage1 = false;  // stage 1 at every step (benchmarks, checks)
  // Ipopt's iteration limit (max_iter) of each stage-1 solve, ≥ 0. A solve
  // that stops on it is a failure: insert() throws SolverError naming the depth.
  int ipopt_max_iterations = 500;
  StepSolver solver = StepSolver::ActiveSet;
  // With the active-set solver: a step whose stage 1 it cannot solve is
  // solved by Ipopt (counted in InsertionStats::ipopt_solves; on the
  // cross-check the active-set solver alone fails on some inputs where Ipopt
  // succeeds, benchmarks/results/insertion.md). False: no Ipopt in the run.
  bool ipopt_fallback = true;
  // False: the result keeps only the last step, and the sliding steps are
  // not recorded (no forces, labels, margins, stability or slips: those of
  // InsertionStats stay 0, and phases is empty). The outcome, the depth, the
  // peak force and the reason are the same as a recorded run's: what a
  // tolerance study takes of a sample (tolerance_insertion.cpp).
  bool record_steps = true;
};

// The sites' naming of a run: the pair's eight named sites (Site, SiteSet,
// states.hpp's State), or a row's numbered ones (row.hpp: RowSite, RowSiteSet,
// RowState). One step and result type for both, the names its only difference.
struct PairSites {
  using Site = dualpeg::Site;
  using Set = SiteSet;
  using State = dualpeg::State;
};
struct RowSites {
  using Site = RowSite;
  using Set = RowSiteSet;
  using State = RowState;
};

// One touching site's forces on the pegs.
template <class Sites>
struct BasicSiteForce {
  typename Sites::Site site;
  ChamferKind kind = ChamferKind::Wall;
  double normal = 0;      // N ≥ 0
  double tangential = 0;  // friction magnitude along t (= μ·N, opposing insertion)
  Eigen::Vector2d p_H = Eigen::Vector2d::Zero();  // contact point in H
  Eigen::Vector2d n_H = Eigen::Vector2d::Zero();  // unit normal in H
  Eigen::Vector2d t_H = Eigen::Vector2d::Zero();  // unit friction direction in H
  double slip = 0;        // slip since the previous recorded step along −t (> 0: sliding in, as assumed)
};

template <class Sites>
struct BasicInsertionStep {
  double support_depth = 0;  // z_S − z_S(start) + start depth: the nominal tip depth
  Pose pose;                 // depth l (of O), offset x0, tilt θ
  typename Sites::Set active;
  bool on_chamfer = false;        // some active site is on a chamfer face
  typename Sites::State state;    // name_state of the active sites (tilt: sign of θ); a row's RowState
  std::string label;              // "free", "chamfer crossing", a mode name, or the state's name
  std::vector<BasicSiteForce<Sites>> forces;  // in site order (kAllSites; a row's index order; stuck step: the touching sites, no forces)
  // The support wrench at O, H axes: (Fx, Fz, M). On the final jam/wedge step
  // (sliding false) no equilibrium exists: Fz is NaN (the push it would take
  // is unbounded, the axial support being rigid), Fx and M are the springs'
  // at the stuck pose (M without the axial reaction's moment), the forces
  // carry no normal force (0) and balance_residual is empty.
  Eigen::Vector3d wrench = Eigen::Vector3d::Zero();
  // (Fx/Fz, M/(r·Fz)) when Fz > 0; on the final jam/wedge step its limit as
  // the push grows, (0, Lc·sin θ / r).
  std::optional<Eigen::Vector2d> diagram_point;
  std::optional<double> margin;                      // signed distance to the state's region
  ForceRatios ratios;  // the paper's k, q of a three-/four-point step (force_ratios); 1 otherwise
  std::optional<double> balance_residual;            // relative (see file comment); sliding steps only
  double min_gap = 0;                                // smallest gap of all sites
  bool sliding = true;                               // false on the final jam/wedge step
  // The second-order condition of the step's minimum (insertion_step.hpp's
  // reduced_hessian_min, friction frozen at the step before): true when the
  // reduced Hessian is positive, the equilibrium a strict local minimum;
  // empty on the final jam/wedge step.
  std::optional<bool> stable;
  std::string reason;                                // the final jam/wedge step: why, in words
  // A located event (insertion.hpp): "contact closes: SITES", "contact opens:
  // SITES", "chamfer face -> wall: SITES", "wall -> chamfer face: SITES"
  // (joined by "; "), or the onset of no sliding equilibrium, on the first
  // step after it; the last step before it has "before: " and the same text.
  // Empty on the grid's steps.
  std::string event;
  bool stage1 = false;  // stage 1 ran at this step or the unrecorded poses since the last record
  bool ipopt = false;                                // ... and it was Ipopt
};

using SiteForce = BasicSiteForce<PairSites>;
using InsertionStep = BasicInsertionStep<PairSites>;
using RowSiteForce = BasicSiteForce<RowSites>;
using RowInsertionStep = BasicInsertionStep<RowSites>;

enum class InsertionOutcome { Inserted, Jammed, Wedged };
std::string_view outcome_name(InsertionOutcome o);  // "inserted", "jammed", "wedged"

struct Phase {
  std::string state;  // the steps' label
  double from = 0, to = 0;  // depths l
};

struct InsertionStats {
  int stage1_solves = 0;       // stage-1 solves, either solver
  long sqp_iterations = 0;     // the active-set solver's SQP iterations, summed
  int ipopt_solves = 0;
  long ipopt_iterations = 0;   // Ipopt iterations, summed over the solves
  double ipopt_seconds = 0;    // inside OptimizeTNLP (first solve) / ReOptimizeTNLP (later ones)
  double setup_seconds = 0;    // IpoptApplication creation and Initialize
  int newton_solves = 0;
  int searched_steps = 0;      // steps (and half steps) settled by the primal active-set search from the
                               // previous step's set, without stage 1
  int halved_steps = 0;        // step halvings of that continuation (intermediate poses
                               // solved, not recorded) that avoided stage 1
  int reversed_slips = 0;      // contact-steps whose slip was against the assumed sense
  int event_solves = 0;        // steps solved to locate events (bisection)
  int unstable_steps = 0;      // recorded sliding steps that fail the second-order condition (stable false)
};

template <class Sites>
struct BasicInsertionResult {
  std::vector<BasicInsertionStep<Sites>> steps;
  InsertionOutcome outcome = InsertionOutcome::Inserted;
  double depth = 0;     // where it ended (l of the last step)
  double peak_fz = 0;   // the largest Fz of the sliding steps (a jam's force at the jam is unbounded)
  std::vector<Phase> phases;
  std::string reason;   // for a jam/wedge: which contacts, why
  InsertionStats stats;
};
using InsertionResult = BasicInsertionResult<PairSites>;
using RowInsertionResult = BasicInsertionResult<RowSites>;

// The paper's force ratios of a step in a three- or four-point mode, from
// the step's own normal forces by the mode table's ties (modes.hpp: three-point
// outer f3 = k·f2, three-point inner f3 = k·f1, four-point f3 = k·f1 and
// f4 = q·f2, the sites those of mode_contacts(mode, tilt of θ)): k = N_tied /
// N_base (+∞ when only the base is unloaded, 1 when both are). A ratio the
// mode does not have, or a step without a paper mode, gives 1. The diagram
// point's region (margin) uses these ratios; a final jam/wedge step (no
// forces) keeps the ratios of the last sliding step in the same mode.
ForceRatios force_ratios(const InsertionStep& s);
ForceRatios force_ratios(const RowInsertionStep& s);  // two pegs: the sites mapped (row_site)

// The geometry of a step's jamming diagram at tip depth `depth`: the parts and
// μ of p with the lever l the depth below the chamfer (the walls start at the
// chamfer's height h_c, chamfer.hpp), at least 1e-9·Sp.
Geometry diagram_geometry(const InsertionProblem& p, double depth);
// A row's lever: the depth below the deepest chamfer, at least 1e-9 of the
// holes' extent (row_diagram.hpp takes it as l).
double diagram_depth(const Row& row, double depth);

// Runs the insertion (validates p). Throws SolverError naming the depth when
// no checked equilibrium and no jam/wedge verdict can be established.
InsertionResult insert(const InsertionProblem& p, const InsertionOptions& opt = {});
// A row's: the steps named by row sites, the states row.hpp's (a paper mode
// for two pegs), the diagram point's margin from row_diagram.hpp's region.
RowInsertionResult insert(const RowInsertionProblem& p, const InsertionOptions& opt = {});

}  // namespace dualpeg
