#include "dualpeg/equilibrium.hpp"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <fmt/format.h>
#include <limits>

#include "dualpeg/errors.hpp"

namespace dualpeg {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double ratio_value(Ratio r, const ForceRatios& kq) {
  return r == Ratio::K ? kq.k : r == Ratio::Q ? kq.q : 1.0;
}

}  // namespace

void validate(const ForceRatios& kq) {
  for (auto [name, v] : {std::pair{"k", kq.k}, std::pair{"q", kq.q}})
    if (std::isnan(v) || v < 0)
      throw InputError(fmt::format("force ratio {} must be >= 0 (inf allowed); got {}", name, v));
}

EquilibriumSystem::EquilibriumSystem(std::span<const PlacedContact> contacts, double mu,
                                     ForceRatios kq)
    : mu_(mu) {
  validate(kq);
  const int n = static_cast<int>(contacts.size());
  if (n == 0) throw InputError("contact set is empty");
  if (n > kMaxContacts)
    throw InputError(fmt::format("contact set has {} contacts; at most {} are supported", n,
                                 kMaxContacts));
  // Groups: every untied contact starts one; a tied contact joins its base's.
  group_of_.setConstant(n, -1);
  int groups = 0;
  for (int i = 0; i < n; ++i)
    if (contacts[i].tied_to < 0) group_of_(i) = groups++;
  if (groups > kMaxGroups)
    throw InputError(fmt::format("contact set has {} independent normal forces; at most {}",
                                 groups, kMaxGroups));
  for (int i = 0; i < n; ++i) {
    const int base = contacts[i].tied_to;
    if (base < 0) continue;
    if (base >= n || contacts[base].tied_to >= 0)
      throw InputError(fmt::format(
          "contact {} is tied to contact {}, which is not an untied contact of the set", i + 1,
          base + 1));
    group_of_(i) = group_of_(base);
  }
  // Shares: f_i = share_i · g. Base weight 1, tied weight k (or q), normalised;
  // an infinite ratio takes the whole group force.
  share_.resize(n);
  for (int grp = 0; grp < groups; ++grp) {
    double total = 0;
    int infinite = 0;
    for (int i = 0; i < n; ++i) {
      if (group_of_(i) != grp) continue;
      const double w = contacts[i].tied_to < 0 ? 1.0 : ratio_value(contacts[i].ratio, kq);
      if (std::isinf(w)) ++infinite;
      else total += w;
    }
    for (int i = 0; i < n; ++i) {
      if (group_of_(i) != grp) continue;
      const double w = contacts[i].tied_to < 0 ? 1.0 : ratio_value(contacts[i].ratio, kq);
      share_(i) = infinite > 0 ? (std::isinf(w) ? 1.0 / infinite : 0.0) : w / total;
    }
  }
  // The columns are affine in μ: a_i(μ) = (n_i, 0, z_i·n_i) + μ·(0, −1, x_i).
  // The friction part is kept, reduced, for the jam-side test in sliding_line.
  a_.resize(3, n);
  c_.setZero(3, groups);
  c_friction_.setZero(3, groups);
  for (int i = 0; i < n; ++i) {
    const double x = contacts[i].p_OC.x(), z = contacts[i].p_OC.y(), n_x = contacts[i].n_x;
    const Eigen::Vector3d friction(0, -1, x);
    a_.col(i) = Eigen::Vector3d(n_x, 0, z * n_x) + mu * friction;
    c_.col(group_of_(i)) += share_(i) * a_.col(i);
    c_friction_.col(group_of_(i)) += share_(i) * friction;
  }
}

NormalForces EquilibriumSystem::normal_forces(const Eigen::Vector3d& w) const {
  NormalForces out;
  const auto g = c_.colPivHouseholderQr().solve(-w).eval();
  out.f.resize(a_.cols());
  for (int i = 0; i < a_.cols(); ++i) out.f(i) = share_(i) * g(group_of_(i));
  const double scale = std::max(w.norm(), std::numeric_limits<double>::min());
  out.residual = (c_ * g + w).norm() / scale;
  out.all_nonnegative = (out.f.array() >= -1e-12 * scale).all();
  return out;
}

SlidingLine EquilibriumSystem::sliding_line(double r) const {
  SlidingLine line;
  double slope_g[2] = {0, 0}, offset_g[2] = {0, 0};  // g_j(X) at Fz = 1 (two groups)
  if (groups() == 1) {
    // Fx = −g·cx, Fz = −g·cz: the one-point boundary X = cx/cz (eq. 3).
    line.vertical = true;
    line.x = line.x_min = line.x_max = c_(0, 0) / c_(1, 0);
  } else if (groups() == 2) {
    // w = −C·g lies in the plane of the two columns: (c0 × c1)·w = 0.
    const Eigen::Vector3d v = c_.col(0).cross(c_.col(1));
    if (std::abs(v(2)) <= 1e-14 * v.norm())
      throw InputError("contact set puts no constraint on the moment: it gives no sliding line");
    line.slope = -v(0) / (r * v(2));
    line.intercept = -v(1) / (r * v(2));
    // Group forces along the line at Fz = 1 come from the ΣFx, ΣFz rows,
    // [cx0 cx1; cz0 cz1]·g = −(X, 1): g_j(X) = slope_j·X + offset_j, and
    // g_j ≥ 0 bounds X (for the paper's modes: |X| ≤ 1/μ).
    const double a = c_(0, 0), b = c_(0, 1), c = c_(1, 0), d = c_(1, 1);
    const double det = a * d - b * c;
    if (std::abs(det) <= 1e-14 * (std::abs(a * d) + std::abs(b * c)))
      throw InputError("contact set: the two groups' forces are parallel in (Fx, Fz); no sliding line");
    slope_g[0] = -d / det, slope_g[1] = c / det;
    offset_g[0] = b / det, offset_g[1] = -a / det;
    line.x_min = -kInf;
    line.x_max = kInf;
    for (int j = 0; j < 2; ++j) {
      if (slope_g[j] == 0) {
        if (offset_g[j] < 0) line.x_min = kInf, line.x_max = -kInf;
        continue;
      }
      const double root = -offset_g[j] / slope_g[j];
      if (slope_g[j] > 0) line.x_min = std::max(line.x_min, root);
      else line.x_max = std::min(line.x_max, root);
    }
  } else {
    throw InputError(fmt::format(
        "contact set has {} independent normal forces: its equilibria fill a region, not a line",
        groups()));
  }
  // The jam side: hold the group forces g of a point on the line but let the
  // friction drop below its limit, μ' = μ(1 − ε). That wrench is held
  // statically — it jams — and lies on the jam side. Its offset from the line,
  // to first order in ε, is the direction dw = ε·μ·C_friction·g (taken
  // directly, so that no cancellation against the point itself blurs it).
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxGroups, 1> g(groups());
  double X0 = 0;
  if (line.vertical) {
    X0 = line.x;
    g(0) = -1.0 / c_(1, 0);  // Fz = −g·cz = 1
  } else {
    if (std::isfinite(line.x_min) && std::isfinite(line.x_max)) X0 = 0.5 * (line.x_min + line.x_max);
    else if (std::isfinite(line.x_min)) X0 = line.x_min + 1;
    else if (std::isfinite(line.x_max)) X0 = line.x_max - 1;
    g << slope_g[0] * X0 + offset_g[0], slope_g[1] * X0 + offset_g[1];
  }
  const double Y0 = line.vertical ? 0.0 : line.at(X0);
  const Eigen::Vector3d dw = c_friction_ * g;  // (0, dFz, dM) at Fz = 1
  const double dX = -X0 * dw(1), dY = dw(2) / r - Y0 * dw(1);
  line.jam_side = (line.vertical ? dX : dY - line.slope * dX) > 0 ? +1 : -1;
  return line;
}

SlidingLine mode_line(Mode m, Tilt t, const Geometry& g, ForceRatios kq) {
  validate(g);
  // mode_contacts placed, in fixed storage: an insertion's record asks for
  // two lines at every step (insertion_driver.cpp).
  const std::span<const Contact> plus = mode_info(m).contacts;
  std::array<PlacedContact, kMaxModeContacts> placed;
  for (std::size_t i = 0; i < plus.size(); ++i) placed[i] = place(t == Tilt::Minus ? mirrored(plus[i]) : plus[i], g);
  return EquilibriumSystem(std::span(placed).first(plus.size()), g.friction.mu, kq).sliding_line(g.r());
}

}  // namespace dualpeg
