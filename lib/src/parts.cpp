#include "dualpeg/parts.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <fmt/format.h>
#include <numbers>
#include <vector>

#include "dualpeg/errors.hpp"

namespace dualpeg {
namespace {

constexpr std::array<std::string_view, 8> kSiteNames = {
    "left.outer.tip",  "left.outer.mouth",  "left.inner.tip",  "left.inner.mouth",
    "right.outer.tip", "right.outer.mouth", "right.inner.tip", "right.inner.mouth"};

void require_finite(double v, std::string_view field) {
  if (!std::isfinite(v))
    throw InputError(fmt::format("{} must be a finite number (got {})", field, v));
}

}  // namespace

FitFault fit_fault(const Parts& g, const Holes& h) {
  if (!(h.R1 > g.r1)) return FitFault::LeftHole;
  if (!(h.R2 > g.r2)) return FitFault::RightHole;
  if (!(g.sh > h.R1 + h.R2)) return FitFault::HolesOverlap;
  // At θ = 0 the pair fits iff the offsets allowed by the two holes overlap:
  // |Sh − Sp| ≤ c1 + c2 (docs/states-closed-forms.md, eq. 3), to the round-off
  // of the numbers (a zero-width fit typed in decimals).
  if (!(std::abs(g.sh - g.sp) <= clearance_left(g, h) + clearance_right(g, h) + round_off(g, h)))
    return FitFault::Misfit;
  return FitFault::None;
}

void validate(const Parts& g, const Holes& h) {
  validate(g);
  require_finite(h.R1, "R1 (left hole radius)");
  require_finite(h.R2, "R2 (right hole radius)");
  switch (fit_fault(g, h)) {
    case FitFault::None: return;
    case FitFault::LeftHole:
      throw InputError(fmt::format(
          "holes: R1 (left hole radius) = {} must be larger than its peg's radius r1 = {}", h.R1,
          g.r1));
    case FitFault::RightHole:
      throw InputError(fmt::format(
          "holes: R2 (right hole radius) = {} must be larger than its peg's radius r2 = {}", h.R2,
          g.r2));
    case FitFault::HolesOverlap:
      throw InputError(fmt::format(
          "holes: the holes overlap: sh (hole centre distance) = {} must be > R1 + R2 = {}", g.sh,
          h.R1 + h.R2));
    case FitFault::Misfit: {
      const double room = clearance_left(g, h) + clearance_right(g, h);
      throw InputError(fmt::format(
          "holes: the pegs do not fit even untilted: |sh - sp| = {} exceeds the clearances "
          "c1 + c2 = {} by {}",
          std::abs(g.sh - g.sp), room, std::abs(g.sh - g.sp) - room));
    }
  }
}

void validate(const Pose& p) {
  require_finite(p.x0, "pose: offset x0");
  require_finite(p.l, "pose: depth");
  require_finite(p.theta, "pose: tilt theta");
  if (!(p.l > 0)) throw InputError(fmt::format("pose: depth must be > 0 (got {})", p.l));
  if (!(std::abs(p.theta) < std::numbers::pi / 2))
    throw InputError(fmt::format("pose: |tilt theta| must be < pi/2 (got {})", p.theta));
}

std::string_view site_name(Site s) { return kSiteNames[static_cast<std::size_t>(index(s))]; }

Site parse_site(std::string_view name) {
  for (Site s : kAllSites)
    if (site_name(s) == name) return s;
  throw InputError(fmt::format("unknown contact site '{}' (expected {})", name,
                               fmt::join(kSiteNames, ", ")));
}

Site mirrored(Site s) {
  s.peg = s.peg == Peg::Left ? Peg::Right : Peg::Left;
  return s;
}

int SiteSet::size() const { return std::popcount(bits); }

std::string site_names(SiteSet set, std::string_view sep) {
  std::vector<std::string_view> names;
  for (Site s : kAllSites)
    if (set.contains(s)) names.push_back(site_name(s));
  std::sort(names.begin(), names.end());
  return fmt::format("{}", fmt::join(names, sep));
}

Eigen::Vector2d to_hole_frame(const Pose& pose, const Eigen::Vector2d& p_P) {
  return to_hole_frame(pose, p_P, std::cos(pose.theta), std::sin(pose.theta));
}

Eigen::Vector2d to_peg_frame(const Pose& pose, const Eigen::Vector2d& p_H) {
  return to_peg_frame(pose, p_H, std::cos(pose.theta), std::sin(pose.theta));
}

SiteState site_state(const Parts& g, const Holes& h, const Pose& pose, Site site, double c,
                     double s) {
  const double xs = side_x(g, site), xw = wall_x(g, h, site), sigma = side_sign(site);
  SiteState st;
  if (site.level == Level::Tip) {
    // The corner (xs, 0) of P against the vertical wall x = xw of H; the wall
    // pushes horizontally towards the peg's axis, −sigma·x̂ in H, R(θ)ᵀ of it in P.
    st.p_OC = {xs, 0.0};
    st.p_H = to_hole_frame(pose, st.p_OC, c, s);
    st.gap = sigma * (xw - st.p_H.x());
    st.gap_per_x0 = -sigma;
    st.n = {-sigma * c, -sigma * s};
  } else {
    // The edge (xw, 0) of H against the side x = xs of P, measured in P along
    // the side's normal; the force is perpendicular to the side.
    const Eigen::Vector2d e = to_peg_frame(pose, {xw, 0.0}, c, s);
    st.gap = sigma * (e.x() - xs);
    st.gap_per_x0 = -sigma * c;
    st.p_OC = {xs, e.y()};
    st.p_H = to_hole_frame(pose, st.p_OC, c, s);
    st.n = {-sigma, 0.0};
  }
  return st;
}

SiteState site_state(const Parts& g, const Holes& h, const Pose& pose, Site site) {
  return site_state(g, h, pose, site, std::cos(pose.theta), std::sin(pose.theta));
}

std::array<OffsetBound, 8> offset_bounds(const Parts& g, const Holes& h, double l,
                                         double theta) {
  // site_state's gaps solved for x0 (gap = 0), written out so that one cos/sin
  // serves all eight (tests/states checks them against site_state):
  //   tip:   sigma·(x_wall − x0 − c·x_side) = 0      ⇒ x0 = x_wall − c·x_side
  //   mouth: sigma·(c·(x_wall − x0) + s·l − x_side) = 0 ⇒ x0 = x_wall + (s·l − x_side)/c
  const double c = std::cos(theta), s = std::sin(theta);
  std::array<OffsetBound, 8> out{};
  for (Site site : kAllSites) {
    const double xs = side_x(g, site), xw = wall_x(g, h, site), sigma = side_sign(site);
    const bool tip = site.level == Level::Tip;
    const double a = tip ? -sigma : -sigma * c;
    out[static_cast<std::size_t>(index(site))] = {tip ? xw - c * xs : xw + (s * l - xs) / c,
                                                  a > 0, a};
  }
  return out;
}

std::array<double, 8> gaps(const Parts& g, const Holes& h, const Pose& pose) {
  return gaps(g, h, pose, std::cos(pose.theta), std::sin(pose.theta));
}

std::array<double, 8> gaps(const Parts& g, const Holes& h, const Pose& pose, double c, double s) {
  std::array<double, 8> out{};
  for (Site site : kAllSites)
    out[static_cast<std::size_t>(index(site))] = site_state(g, h, pose, site, c, s).gap;
  return out;
}

double tilt_limit_in_hole(const Parts& g, double l, Tilt tilt) {
  // A tip corner at x_P rises to z_H = l − sin θ·x_P; the outer corner of the
  // peg on the rising side (x_P = +(Sp/2 + r2) for θ > 0) reaches z = 0 first.
  const double reach = g.sp / 2 + (tilt == Tilt::Plus ? g.r2 : g.r1);
  const double ratio = l / reach;
  return ratio >= 1 ? std::numbers::pi / 2 : std::asin(ratio);
}

double touch_tolerance(const Parts& g, const Holes& h) { return 1e-9 * (g.sh + h.R1 + h.R2); }

double round_off(const Parts& g, const Holes& h) {
  return 16 * std::numeric_limits<double>::epsilon() * (g.sh + h.R1 + h.R2);
}

}  // namespace dualpeg
