// Chamfered mouths for a row (row_chamfer.hpp): chamfer.cpp's branches and
// gaps with the site's own hole's chamfer, over row.hpp's sites. The formulas
// are chamfer.cpp's (its file comment explains kinds, signs and limits).
#include "dualpeg/row_chamfer.hpp"

#include <cmath>
#include <limits>

#include "dualpeg/errors.hpp"

namespace dualpeg {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A site's hole's chamfer: its width, height and face (RowChamfers::Cut).
using Cut = RowChamfers::Cut;
Cut cut_of(const Row& row, RowSite s) {
  return RowChamfers::cut_of(row.holes[static_cast<std::size_t>(s.peg)].chamfer);
}
Cut cut_of(const RowChamfers& ch, RowSite s) { return ch.cut[static_cast<std::size_t>(s.peg)]; }

// chamfer.cpp's margin_at, the hole's cut and cos θ, sin θ given: a tip corner
// (x_s, 0) of P is at z_H = l − sin θ·x_s; the edge B = (x_w, h_c) of H is at
// z_P = sin θ·(x_w − x0) + cos θ·(h_c − l).
double margin_at(const Row& row, const Cut& k, const Pose& pose, RowSite s, double c, double sn) {
  if (s.level == Level::Tip) {
    if (k.width == 0) return kInf;
    return pose.l - sn * side_x(row, s) - k.height;
  }
  return -(sn * (wall_x(row, s) - pose.x0) + c * (k.height - pose.l));
}

// The face's normal in H, towards the axis and up: (−σ·h_c, −W)/|(W, h_c)|.
Eigen::Vector2d face_normal(const Cut& k, RowSite s) { return {-flank_sign(s.flank) * k.across, -k.up}; }

// chamfer.cpp's chamfered_site_state, the hole's cut and cos θ, sin θ given.
SiteState state_at(const Row& row, const Cut& k, const Pose& pose, RowSite s, ChamferKind kind, double c,
                   double sn) {
  const double hc = k.height;
  switch (kind) {
    case ChamferKind::Wall:
      return site_state(row, pose, s, c, sn);
    case ChamferKind::MouthEdge: {
      // row.hpp's mouth edge sits at z = 0; ours at z = h_c: measure in a hole
      // frame moved down by h_c, then move the point back.
      SiteState st = site_state(row, Pose{pose.x0, pose.l - hc, pose.theta}, s, c, sn);
      st.p_H.y() += hc;
      return st;
    }
    case ChamferKind::ChamferFace: {
      // The corner (x_s, 0) of P at (x0 + c·x_s, l − s·x_s) in H against the
      // face's line through B = (x_w, h_c).
      const Eigen::Vector2d n_H = face_normal(k, s), b(wall_x(row, s), hc);
      SiteState st;
      st.p_OC = {side_x(row, s), 0.0};
      st.p_H = {pose.x0 + c * st.p_OC.x(), pose.l - sn * st.p_OC.x()};
      st.gap = n_H.dot(st.p_H - b);
      st.gap_per_x0 = n_H.x();
      st.n = {c * n_H.x() - sn * n_H.y(), sn * n_H.x() + c * n_H.y()};  // R(θ)ᵀ·n_H
      return st;
    }
    case ChamferKind::Open: {
      SiteState st;
      st.gap = kInf;
      st.p_OC = st.n = st.p_H = Eigen::Vector2d::Zero();
      return st;
    }
  }
  throw SolverError("chamfered_site_state: unknown kind");
}

// state_at's gap alone (chamfered_gaps, on the insertion's hot path): the
// formulas of row_chamfer.hpp's gradient table.
double gap_at(const Row& row, const Cut& k, const Pose& pose, RowSite s, ChamferKind kind, double c,
              double sn) {
  const double sigma = flank_sign(s.flank), xs = side_x(row, s), xw = wall_x(row, s);
  switch (kind) {
    case ChamferKind::Wall:
      return sigma * (xw - pose.x0 - c * xs);
    case ChamferKind::ChamferFace: {
      const Eigen::Vector2d n = face_normal(k, s);
      return n.x() * (pose.x0 + c * xs - xw) + n.y() * (pose.l - sn * xs - k.height);
    }
    case ChamferKind::MouthEdge:
      return sigma * (c * (xw - pose.x0) - sn * (k.height - pose.l) - xs);
    case ChamferKind::Open:
      break;
  }
  return kInf;
}

// The gradients of row_chamfer.hpp's table, the hole's cut and cos θ, sin θ given.
Eigen::Vector3d gradient_at(const Row& row, const Cut& k, const Pose& pose, RowSite s, ChamferKind kind,
                            double c, double sn) {
  const double sigma = flank_sign(s.flank), xs = side_x(row, s);
  switch (kind) {
    case ChamferKind::Wall:
      return {-sigma, sigma * sn * xs, 0.0};
    case ChamferKind::ChamferFace: {
      const Eigen::Vector2d n = face_normal(k, s);
      return {n.x(), -xs * (sn * n.x() + c * n.y()), n.y()};
    }
    case ChamferKind::MouthEdge: {
      const double e_z = sn * (wall_x(row, s) - pose.x0) + c * (k.height - pose.l);  // z_P(B)
      return {-sigma * c, -sigma * e_z, sigma * sn};
    }
    case ChamferKind::Open:
      break;
  }
  return Eigen::Vector3d::Zero();
}

}  // namespace

RowChamfers::Cut RowChamfers::cut_of(const Chamfer& ch) {
  const double hc = ch.height(), len = std::hypot(ch.width, hc);
  return {ch.width, hc, hc / len, ch.width / len};
}

RowChamfers::RowChamfers(const Row& row) {
  for (std::size_t i = 0; i < row.holes.size() && i < cut.size(); ++i) cut[i] = cut_of(row.holes[i].chamfer);
}

ChamferKind natural_kind(const Row& row, const Pose& pose, RowSite s) {
  return kind_of_margin(s.level, branch_margin(row, pose, s));
}
ChamferKind natural_kind(const Row& row, const RowChamfers& ch, const Pose& pose, RowSite s) {
  return kind_of_margin(s.level, branch_margin(row, ch, pose, s));
}

double branch_margin(const Row& row, const Pose& pose, RowSite s) {
  return margin_at(row, cut_of(row, s), pose, s, std::cos(pose.theta), std::sin(pose.theta));
}
double branch_margin(const Row& row, const RowChamfers& ch, const Pose& pose, RowSite s) {
  return margin_at(row, cut_of(ch, s), pose, s, std::cos(pose.theta), std::sin(pose.theta));
}
double branch_margin(const Row& row, const RowChamfers& ch, const Pose& pose, RowSite s, double c, double sn) {
  return margin_at(row, cut_of(ch, s), pose, s, c, sn);
}

SiteState chamfered_site_state(const Row& row, const Pose& pose, RowSite s, ChamferKind kind) {
  return state_at(row, cut_of(row, s), pose, s, kind, std::cos(pose.theta), std::sin(pose.theta));
}
SiteState chamfered_site_state(const Row& row, const RowChamfers& ch, const Pose& pose, RowSite s,
                               ChamferKind kind) {
  return state_at(row, cut_of(ch, s), pose, s, kind, std::cos(pose.theta), std::sin(pose.theta));
}
SiteState chamfered_site_state(const Row& row, const RowChamfers& ch, const Pose& pose, RowSite s,
                               ChamferKind kind, double c, double sn) {
  return state_at(row, cut_of(ch, s), pose, s, kind, c, sn);
}

std::array<double, kMaxRowSites> chamfered_gaps(const Row& row, const RowChamfers& ch, const Pose& pose,
                                                const std::array<ChamferKind, kMaxRowSites>& kinds) {
  return chamfered_gaps(row, ch, pose, kinds, std::cos(pose.theta), std::sin(pose.theta));
}
std::array<double, kMaxRowSites> chamfered_gaps(const Row& row, const RowChamfers& ch, const Pose& pose,
                                                const std::array<ChamferKind, kMaxRowSites>& kinds, double c,
                                                double sn) {
  std::array<double, kMaxRowSites> out;
  out.fill(kInf);
  for (int i = 0; i < 4 * row.size(); ++i) {
    const RowSite s = row_site_at(i);
    const auto k = static_cast<std::size_t>(i);
    out[k] = gap_at(row, cut_of(ch, s), pose, s, kinds[k], c, sn);
  }
  return out;
}

std::array<ChamferKind, kMaxRowSites> natural_kinds(const Row& row, const RowChamfers& ch, const Pose& pose) {
  return natural_kinds(row, ch, pose, std::cos(pose.theta), std::sin(pose.theta));
}
std::array<ChamferKind, kMaxRowSites> natural_kinds(const Row& row, const RowChamfers& ch, const Pose& pose, double c,
                                                    double sn) {
  std::array<ChamferKind, kMaxRowSites> out;
  out.fill(ChamferKind::Open);
  for (int i = 0; i < 4 * row.size(); ++i) {
    const RowSite s = row_site_at(i);
    out[static_cast<std::size_t>(i)] = kind_of_margin(s.level, margin_at(row, cut_of(ch, s), pose, s, c, sn));
  }
  return out;
}

Eigen::Vector3d gap_gradient(const Row& row, const Pose& pose, RowSite s, ChamferKind kind) {
  return gradient_at(row, cut_of(row, s), pose, s, kind, std::cos(pose.theta), std::sin(pose.theta));
}
Eigen::Vector3d gap_gradient(const Row& row, const RowChamfers& ch, const Pose& pose, RowSite s,
                             ChamferKind kind) {
  return gradient_at(row, cut_of(ch, s), pose, s, kind, std::cos(pose.theta), std::sin(pose.theta));
}

}  // namespace dualpeg
