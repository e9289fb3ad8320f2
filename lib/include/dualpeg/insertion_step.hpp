// dualpeg — one insertion step's frozen-friction problem (stage 1 of
// insertion.hpp) and its dense active-set SQP solver on Eigen.
//
// The problem (insertion.hpp's model, frames of parts.hpp): the support point
// S = (ε0 + δx, z_S) is at the step's depth z_S; the pegs turn about S by θ
// (the axial constraint S_z = z_S is eliminated exactly: l = z_S + Lc·cos θ).
// Over the deflections d = (δx, δθ = θ − θ0) it minimises
//     U(d) = ½Kx·δx² + ½Kθ·δθ² − Σ_j F_j·p_j(d)
// subject to gap_i(d) ≥ 0 for every candidate site i, with the friction forces
// F_j and their material points p_j frozen at the previous step, and
// |θ| ≤ 1 rad. This is Ipopt's StepNLP, l eliminated. Its multipliers N_i are
// the normal forces; the axial reaction is the multiplier of the eliminated
// constraint, F_z = −Σ N_i·n_i,z − Σ F_j,z (vertical balance).
//
// Every point is written relative to S in the pegs' frame turned by θ,
// R(θ) = [[cos, sin], [−sin, cos]] (P → H), so a gap and the friction work are
// affine in δx and trigonometric in θ, and their derivatives are exact:
//   OnHoles  a pegs' corner w (in P, from S) against a line of the holes
//            (unit normal n in H, offset b = n·B): gap = n·(S + R·w) − b
//            (a wall or a chamfer face);
//   OnPegs   an edge B of the holes (in H) against a line of the pegs (unit
//            normal n in P, offset b = n·w_side): gap = b − (R·n)·(B − S)
//            (a mouth edge against a peg's side).
//
// The solver (solve_step_problem): SQP in the scaled deflections
// v = (√Kx·δx, √Kθ·δθ) (elastic Hessian = I) with the exact Hessian of the
// Lagrangian, convexified where indefinite; each QP (2 variables, one row a
// site) is solved exactly by an active-set search that starts from the warm
// working set; the ℓ1 merit function with backtracking globalises it. When the
// linearised gaps admit no step (a start deep in the holes), the QP with every
// row relaxed by the least uniform shift that admits one is a restoration
// step. When the working set repeats (or the first QP confirms the warm one),
// Newton on that set's KKT equations (exact Jacobian) polishes the point to
// round-off, and the answer is accepted only if the KKT conditions hold with
// the tolerances of StepTolerances. Fixed-capacity Eigen
// types only (no heap allocation), no state between calls: thread-safe.
//
// Typical use (insertion_active_set.cpp builds the problem from the model):
//   StepProblem sp{...};  StepStart s0{prev_deflection, prev_active, prev_normals};
//   StepAnswer a = solve_step_problem(sp, s0);  if (a.ok) ... a.deflection, a.normal
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "dualpeg/chamfer.hpp"

namespace dualpeg {

// The most sites a step carries: four a peg of a row of at most
// kMaxInsertionPegs (insertion.hpp); the pair's eight only fill a part of it.
constexpr int kMaxStepSites = 32;
static_assert(kMaxStepSites <= 32, "sets of contacts are 32-bit masks");

struct StepContact {
  enum class Line : std::uint8_t { OnHoles, OnPegs };
  Line line = Line::OnHoles;
  Eigen::Vector2d normal = Eigen::Vector2d::Zero();  // OnHoles: in H; OnPegs: in P (unit)
  Eigen::Vector2d point = Eigen::Vector2d::Zero();   // OnHoles: the corner in P from S; OnPegs: B in H
  double offset = 0;                                 // b (see the file comment)
  int site = 0;                                      // the caller's index of the site
};

struct FrozenForce {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  // the material point in P, from S
  Eigen::Vector2d force = Eigen::Vector2d::Zero();  // μ·N̂·t̂ in H
};

struct StepProblem {
  double kx = 0, ktheta = 0;  // > 0
  double eps0 = 0, theta0 = 0, z_s = 0;
  int contacts = 0;  // sites in use, ≤ kMaxStepSites
  std::array<StepContact, kMaxStepSites> contact{};
  int frozen = 0;    // frozen friction forces in use, ≤ kMaxStepSites
  std::array<FrozenForce, kMaxStepSites> friction{};
  double length_scale = 1;  // L: the extent of the points about S (Sh + R1 + R2 + Lc), for tolerances
  double force_scale = 1;   // a typical support force F (tolerances)
};

// The warm start: the start deflections (Ipopt's start) and the previous
// step's active contacts (bit k = contact k) with their normal forces.
struct StepStart {
  Eigen::Vector2d deflection = Eigen::Vector2d::Zero();
  std::uint32_t active = 0;
  std::array<double, kMaxStepSites> normal{};
};

// The KKT conditions an answer meets (all measured on the final point):
//   stationarity   |∂U/∂d_r − Σ N_i·∂gap_i/∂d_r| ≤ stationarity × (Σ |terms of row r|)
//                  for the force row (δx) and the moment row (δθ);
//   primal         gap_i ≥ −gap × L for every site, |gap_i| ≤ gap × L on the active ones;
//   dual           N_i ≥ −normal × F on the active sites (0 on the others);
//   complementary  |N_i·gap_i| ≤ gap × L × N_i (follows from the two above; reported),
// with L = StepProblem::length_scale and F = StepProblem::force_scale.
struct StepTolerances {
  double stationarity = 1e-11;
  double gap = 2.5e-14;
  double normal = 1e-12;
};

struct StepAnswer {
  bool ok = false;  // converged and the KKT conditions hold
  const char* failure = "";  // otherwise why: "no QP step", "no descent", "iteration limit", "locked"
  // Not ok, but no pose exists near the start: three or more contacts leave
  // none between them (the pegs cannot reach this depth). The answer is the
  // vertex of two of them that meets the KKT conditions but for the others'
  // gaps, short by at most 1e-4·L (insertion_step.cpp).
  bool locked = false;
  Eigen::Vector2d deflection = Eigen::Vector2d::Zero();  // (δx, δθ)
  std::uint32_t active = 0;                              // bit k: contact k carries N_k ≥ 0
  std::array<double, kMaxStepSites> normal{};            // N_k (0 off the active set)
  double fz = 0;                                         // the axial reaction
  int iterations = 0;                                    // SQP iterations
  int newton_iterations = 0;                             // polishing iterations
  // The KKT measures of the answer (StepTolerances): the worst stationarity
  // row (relative), the most negative gap, the largest |gap| of an active
  // site, the most negative multiplier (0 if none) and max |N_i·gap_i|.
  double stationarity = 0, min_gap = 0, active_gap = 0, min_normal = 0, complementarity = 0;
};

// The gap of a contact and its first and second derivatives in d = (δx, δθ).
struct GapDerivatives {
  double gap = 0;
  Eigen::Vector2d grad = Eigen::Vector2d::Zero();
  Eigen::Matrix2d hess = Eigen::Matrix2d::Zero();
};
GapDerivatives gap_derivatives(const StepProblem& p, const StepContact& c, const Eigen::Vector2d& d);

// A site on its branch as a step contact, from its state at `pose` (the line
// data are constant on a branch: chamfer.hpp); `lc` places S. Not for Open.
StepContact step_contact(const Pose& pose, const SiteState& st, ChamferKind kind, double lc, int site);

StepAnswer solve_step_problem(const StepProblem& p, const StepStart& start, const StepTolerances& tol = {});

// The second-order condition at a KKT point (deflection d, normal forces N in
// contact order): the least eigenvalue of the Hessian of the Lagrangian
// U − Σ N_i·gap_i reduced to the tangent space of the contacts that carry a
// load (N_i > tol.normal·F: the null space of their gap gradients), in the
// scaled deflections (elastic Hessian = I, so the value is relative to the
// springs). +∞ where two independent loaded contacts leave no tangent
// direction (a vertex: a strict minimum whenever the multipliers are
// positive). The point is a strict local minimum (a stable equilibrium of the
// frozen-friction problem) when it is positive; 0 to round-off is the
// boundary (a fold of the branch).
double reduced_hessian_min(const StepProblem& p, const Eigen::Vector2d& d,
                           const std::array<double, kMaxStepSites>& normal, const StepTolerances& tol = {});

}  // namespace dualpeg
