#include "dualpeg/chamfer.hpp"

#include <cmath>
#include <fmt/format.h>
#include <limits>

#include "dualpeg/errors.hpp"
#include "dualpeg/vocabulary.hpp"

namespace dualpeg {

double Chamfer::height() const { return width == 0 ? 0.0 : width / std::tan(angle); }

void validate(const Parts& g, const Holes& h, const Chamfer& ch) {
  if (!std::isfinite(ch.width) || ch.width < 0)
    throw InputError(fmt::format("chamfer: width must be a finite number >= 0 (got {})", ch.width));
  if (!std::isfinite(ch.angle) || !(ch.angle > 0) || !(ch.angle < std::numbers::pi / 2))
    throw InputError(fmt::format(
        "chamfer: angle must be between 0 and 90 degrees from the hole axis (got {} deg)",
        ch.angle * 180 / std::numbers::pi));
  require_wall_between_holes(ch.width, g.sh, h.R1, h.R2, "chamfer");
}

void require_wall_between_holes(double width, double sh, double R1, double R2,
                                std::string_view field, std::string_view where) {
  const double wall = sh - R1 - R2;
  if (!(2 * width < wall))
    throw InputError(fmt::format("{}: width {} leaves no wall between the holes: 2 x width must "
                                 "be < sh - R1 - R2 = {}{}",
                                 field, width, wall, where));
}

namespace {
constexpr Vocabulary<ChamferKind, 4> kChamferKinds = {{{ChamferKind::Wall, "wall"},
                                                       {ChamferKind::ChamferFace, "chamfer-face"},
                                                       {ChamferKind::MouthEdge, "mouth-edge"},
                                                       {ChamferKind::Open, "open"}}};
static_assert(in_enum_order(kChamferKinds));
}  // namespace

std::string_view chamfer_kind_name(ChamferKind k) { return name_of(kChamferKinds, k); }

double branch_margin(const Parts& g, const Holes& h, const Chamfer& ch, const Pose& pose, Site s) {
  return branch_margin(g, h, ch, ch.height(), pose, s);
}

// branch_margin with cos θ and sin θ given (one sincos serves the eight sites:
// natural_kinds, the insertion's model): a tip corner (x_s, 0) of P is at z_H = l − sin θ·x_s; the
// edge B = (x_w, h_c) of H is at z_P = sin θ·(x_w − x0) + cos θ·(h_c − l)
// (parts.hpp's to_hole_frame and to_peg_frame).
double branch_margin(const Parts& g, const Holes& h, const Chamfer& ch, double hc, const Pose& pose, Site s,
                     double c, double sn) {
  if (s.level == Level::Tip) {
    if (ch.width == 0) return std::numeric_limits<double>::infinity();
    return pose.l - sn * side_x(g, s) - hc;
  }
  return -(sn * (wall_x(g, h, s) - pose.x0) + c * (hc - pose.l));
}

double branch_margin(const Parts& g, const Holes& h, const Chamfer& ch, double hc, const Pose& pose,
                     Site s) {
  return branch_margin(g, h, ch, hc, pose, s, std::cos(pose.theta), std::sin(pose.theta));
}

ChamferKind natural_kind(const Parts& g, const Holes& h, const Chamfer& ch, const Pose& pose,
                         Site s) {
  return natural_kind(g, h, ch, ch.height(), pose, s);
}

ChamferKind natural_kind(const Parts& g, const Holes& h, const Chamfer& ch, double height,
                         const Pose& pose, Site s) {
  return kind_of_margin(s.level, branch_margin(g, h, ch, height, pose, s));
}

std::array<ChamferKind, 8> natural_kinds(const Parts& g, const Holes& h, const Chamfer& ch, double height,
                                         const Pose& pose) {
  return natural_kinds(g, h, ch, height, pose, std::cos(pose.theta), std::sin(pose.theta));
}

std::array<ChamferKind, 8> natural_kinds(const Parts& g, const Holes& h, const Chamfer& ch, double height,
                                         const Pose& pose, double c, double sn) {
  std::array<ChamferKind, 8> out{};
  for (Site s : kAllSites)
    out[static_cast<std::size_t>(index(s))] =
        kind_of_margin(s.level, branch_margin(g, h, ch, height, pose, s, c, sn));
  return out;
}

SiteState chamfered_site_state(const Parts& g, const Holes& h, const Chamfer& ch,
                               const Pose& pose, Site s, ChamferKind kind) {
  return chamfered_site_state(g, h, ch, ch.height(), pose, s, kind);
}

namespace {
// A tip site on its chamfer face, cos θ and sin θ given: the corner
// (x_s, 0) of P at (x0 + cos θ·x_s, l − sin θ·x_s) in H (parts.hpp's
// to_hole_frame) against the face's line through B = (x_w, h_c).
SiteState face_state(const Parts& g, const Holes& h, const Chamfer& ch, double hc, const Pose& pose, Site s,
                     double c, double sn) {
  const double sigma = side_sign(s), xw = wall_x(g, h, s);
  const double len = std::hypot(ch.width, hc);
  const Eigen::Vector2d n_H(-sigma * hc / len, -ch.width / len);
  const Eigen::Vector2d b(xw, hc);
  SiteState st;
  st.p_OC = {side_x(g, s), 0.0};
  st.p_H = {pose.x0 + c * st.p_OC.x(), pose.l - sn * st.p_OC.x()};
  st.gap = n_H.dot(st.p_H - b);
  st.gap_per_x0 = n_H.x();
  st.n = {c * n_H.x() - sn * n_H.y(), sn * n_H.x() + c * n_H.y()};  // R(θ)ᵀ·n_H
  return st;
}
}  // namespace

std::array<double, 8> chamfered_gaps(const Parts& g, const Holes& h, const Chamfer& ch, double hc,
                                     const Pose& pose, const std::array<ChamferKind, 8>& kinds) {
  return chamfered_gaps(g, h, ch, hc, pose, kinds, std::cos(pose.theta), std::sin(pose.theta));
}

std::array<double, 8> chamfered_gaps(const Parts& g, const Holes& h, const Chamfer& ch, double hc,
                                     const Pose& pose, const std::array<ChamferKind, 8>& kinds, double c, double sn) {
  // chamfered_site_state's gaps, each site's on its branch alone: parts.hpp's
  // site_state at the walls and, in the frame moved down by h_c, the mouth
  // edges; the faces' lines.
  const Pose at_edge{pose.x0, pose.l - hc, pose.theta};
  std::array<double, 8> out{};
  for (Site s : kAllSites) {
    const auto i = static_cast<std::size_t>(index(s));
    switch (kinds[i]) {
      case ChamferKind::Wall: out[i] = site_state(g, h, pose, s, c, sn).gap; break;
      case ChamferKind::MouthEdge: out[i] = site_state(g, h, at_edge, s, c, sn).gap; break;
      case ChamferKind::ChamferFace: out[i] = face_state(g, h, ch, hc, pose, s, c, sn).gap; break;
      case ChamferKind::Open: out[i] = std::numeric_limits<double>::infinity(); break;
    }
  }
  return out;
}

SiteState chamfered_site_state(const Parts& g, const Holes& h, const Chamfer& ch, double hc,
                               const Pose& pose, Site s, ChamferKind kind) {
  return chamfered_site_state(g, h, ch, hc, pose, s, kind, std::cos(pose.theta), std::sin(pose.theta));
}

SiteState chamfered_site_state(const Parts& g, const Holes& h, const Chamfer& ch, double hc,
                               const Pose& pose, Site s, ChamferKind kind, double c, double sn) {
  switch (kind) {
    case ChamferKind::Wall:
      // A tip gap is horizontal and does not depend on the depth (parts.hpp).
      return site_state(g, h, pose, s, c, sn);
    case ChamferKind::MouthEdge: {
      // parts.hpp's mouth edge sits at z = 0; ours at z = h_c: measure in a
      // hole frame moved down by h_c, then move the point back.
      SiteState st = site_state(g, h, Pose{pose.x0, pose.l - hc, pose.theta}, s, c, sn);
      st.p_H.y() += hc;
      return st;
    }
    case ChamferKind::ChamferFace:
      return face_state(g, h, ch, hc, pose, s, c, sn);
    case ChamferKind::Open: {
      SiteState st;
      st.gap = std::numeric_limits<double>::infinity();
      st.p_OC = Eigen::Vector2d::Zero();
      st.n = Eigen::Vector2d::Zero();
      st.p_H = Eigen::Vector2d::Zero();
      return st;
    }
  }
  throw SolverError("chamfered_site_state: unknown kind");
}

Eigen::Vector2d normal_in_hole_frame(const Pose& pose, const SiteState& s) {
  return normal_in_hole_frame(s, std::cos(pose.theta), std::sin(pose.theta));
}

}  // namespace dualpeg
