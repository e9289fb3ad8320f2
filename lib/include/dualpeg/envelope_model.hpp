// dualpeg — the envelope's model (dualpeg::model, no optimiser): the admissible
// ranges of the unknown force ratios k, q and friction μ, the share
// parametrisation, the tilt line as a function of (X; t_k, t_q, μ) with exact
// derivatives, and the problem the envelope solvers and references work on
// (envelope.hpp, dualpeg::solvers).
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
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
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
// height: 0 ≤ lo, hi < ∞). The message names the kind's quantity; `what` is
// its field (errors.hpp): the library's name, or a front end's own spelling.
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
  // The problem's parts and depth at friction μ (a point of the μ range).
  Geometry geometry_at(double mu) const { return {g_, {mu}, g_.l}; }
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

}  // namespace dualpeg
