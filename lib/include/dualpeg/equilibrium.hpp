// dualpeg — the quasi-static equilibrium of a set of sliding contacts and the
// sliding line it gives in the jamming diagram.
//
// Each contact i contributes to the wrench balance the column
//     a_i = ( n_i,  −μ,  z_i·n_i + μ·x_i )        (ΣFx, ΣFz, ΣM rows)
// times its normal force f_i ≥ 0: the normal force n_i·f_i along x and the
// friction −μ·f_i along z applied at p_OC = (x_i, z_i), whose moment about O is
// z·F_x − x·F_z. Equilibrium with the applied wrench w = (Fx, Fz, M) at O is
//     A(geometry) · f = −w.
// Contacts tied by a force ratio (f_j = k·f_i, paper §2.4–2.6) share one
// unknown: the group's total force g, split as f_i = g/(1+k), f_j = g·k/(1+k)
// (k = ∞ puts the whole group force on f_j). A mode then has one (one-point) or
// two (all others) independent unknowns, and w must lie in the span of the
// group columns: for two groups this is one linear relation among Fx, Fz, M,
// the sliding line Y = m·X + c in X = Fx/Fz, Y = M/(r·Fz).
//
// Typical use:
//   EquilibriumSystem sys(place(mode_contacts(m, Tilt::Plus), g), g.mu, {k, q});
//   SlidingLine line = sys.sliding_line(g.r());
//   NormalForces f = sys.normal_forces({fx, fz, moment});
//
// No heap allocation after construction; sliding_line() and normal_forces()
// only use fixed-size Eigen types.
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "dualpeg/contacts.hpp"

namespace dualpeg {

// The paper's force ratios k (f3 = k·f_base) and q (f4 = q·f2). Both ≥ 0;
// +∞ is allowed and means the base contact carries no load.
struct ForceRatios {
  double k = 1.0;
  double q = 1.0;
};
// Throws InputError unless k, q are ≥ 0 and not NaN.
void validate(const ForceRatios& kq);

// A line of the diagram. For one contact group the line is vertical, X = x.
struct SlidingLine {
  bool vertical = false;
  double slope = 0;      // m in Y = m·X + c
  double intercept = 0;  // c
  double x = 0;          // the abscissa when vertical
  double x_min = 0;      // the X-range on which every normal force is ≥ 0
  double x_max = 0;
  // Which side of the line jams: +1 when the wrenches above the line jam (they
  // can be held with friction below its limit), −1 when those below jam.
  // For a vertical line: +1 when X > x jams.
  int jam_side = +1;
  double at(double X) const { return slope * X + intercept; }
};

// Normal forces that balance a wrench, and how well they do.
struct NormalForces {
  static constexpr int kMaxContacts = 64;
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxContacts, 1> f;  // one per contact
  double residual = 0;     // |A·f + w| / |w|: 0 when the wrench is on the line
  bool all_nonnegative = false;
};

class EquilibriumSystem {
 public:
  static constexpr int kMaxContacts = NormalForces::kMaxContacts;
  static constexpr int kMaxGroups = 8;
  using Matrix3N = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxContacts>;
  using Matrix3G = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxGroups>;

  // Throws InputError for an empty set, more than kMaxContacts contacts, a tie
  // to a contact that is itself tied or out of range, or invalid ratios.
  EquilibriumSystem(std::span<const PlacedContact> contacts, double mu, ForceRatios kq);

  // A: one column per contact, rows ΣFx, ΣFz, ΣM (see the file comment).
  const Matrix3N& contact_matrix() const { return a_; }
  // The reduced system: one column per independent unknown (group).
  const Matrix3G& group_matrix() const { return c_; }
  int groups() const { return static_cast<int>(c_.cols()); }

  // The sliding line, normalised by r (Y = M/(r·Fz)). Throws InputError when
  // the contact set does not give one line (more than two groups, or two
  // groups that put no constraint on M).
  SlidingLine sliding_line(double r) const;

  // The least-squares normal forces for the wrench w = (Fx, Fz, M).
  NormalForces normal_forces(const Eigen::Vector3d& w) const;

 private:
  Matrix3N a_;
  Matrix3G c_;
  Matrix3G c_friction_;  // ∂c_/∂μ: the friction part of the group columns
  Eigen::Matrix<int, Eigen::Dynamic, 1, 0, kMaxContacts, 1> group_of_;
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxContacts, 1> share_;
  double mu_;
};

// The sliding line of a mode for a tilt on a geometry (validates the inputs;
// does not check the mode's Sp/Sh condition — see check_mode_condition).
SlidingLine mode_line(Mode m, Tilt t, const Geometry& g, ForceRatios kq = {});

}  // namespace dualpeg
