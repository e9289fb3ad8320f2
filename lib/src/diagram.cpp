#include "dualpeg/diagram.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <utility>

#include "dualpeg/errors.hpp"
#include "dualpeg/vocabulary.hpp"

namespace dualpeg {
namespace {

using Vec2 = Eigen::Vector2d;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Keeps the part of a convex polygon inside a·p ≤ b (Sutherland–Hodgman), in out.
void clip(const std::vector<Vec2>& poly, const HalfPlane& h, std::vector<Vec2>& out) {
  out.clear();
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& p = poly[i];
    const Vec2& q = poly[(i + 1) % n];
    const double sp = h.a.dot(p) - h.b, sq = h.a.dot(q) - h.b;
    if (sp <= 0) out.push_back(p);
    if ((sp < 0 && sq > 0) || (sp > 0 && sq < 0)) out.push_back(p + (sp / (sp - sq)) * (q - p));
  }
}

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Signed distance from p to the line through e0→e1, > 0 on its left.
double left_distance(const Vec2& p, const Vec2& e0, const Vec2& e1) {
  const Vec2 e = e1 - e0;
  return cross(e, p - e0) / e.norm();
}

double segment_distance(const Vec2& p, const Vec2& e0, const Vec2& e1) {
  const Vec2 e = e1 - e0;
  const double t = std::clamp(e.dot(p - e0) / e.squaredNorm(), 0.0, 1.0);
  return (p - (e0 + t * e)).norm();
}

}  // namespace

double polygon_area(std::span<const Vec2> v) {
  double a = 0;
  for (std::size_t i = 0; i < v.size(); ++i) a += cross(v[i], v[(i + 1) % v.size()]);
  return 0.5 * a;
}

std::vector<Vec2> clip_to_polygon(std::span<const HalfPlane> hp, double x_limit) {
  // A box tall enough to contain every line's value over the strip.
  double tall = 1;
  for (const auto& h : hp)
    if (h.a.y() != 0)
      for (double X : {-x_limit, x_limit})
        tall = std::max(tall, 2 * std::abs((h.b - h.a.x() * X) / h.a.y()) + 1);
  // Two buffers, clipped into in turn (a half-plane adds a vertex to a convex polygon at most).
  std::vector<Vec2> poly, next;
  poly.reserve(4 + hp.size());
  next.reserve(4 + hp.size());
  poly.assign({{-x_limit, -tall}, {x_limit, -tall}, {x_limit, tall}, {-x_limit, tall}});
  for (const auto& h : hp) {
    clip(poly, h, next);
    std::swap(poly, next);
    if (poly.empty()) return {};
  }
  // Merge vertices that clipping duplicated (a line through a corner).
  std::vector<Vec2>& v = next;
  v.clear();
  // Clipping through a vertex repeats it exactly (up to rounding): merge only
  // points a few ulps apart, so that even a very thin band survives.
  const double eps = 16 * std::numeric_limits<double>::epsilon() * (x_limit + tall);
  for (const auto& p : poly)
    if (v.empty() || (p - v.back()).norm() > eps) v.push_back(p);
  while (v.size() > 1 && (v.front() - v.back()).norm() <= eps) v.pop_back();
  if (v.size() < 3 || polygon_area(v) <= eps * eps) return {};
  return std::move(v);
}

HalfPlane slide_side(const SlidingLine& line) {
  const double s = line.jam_side;  // the slide side is opposite the jam side
  if (line.vertical) return {Vec2(s, 0), s * line.x};
  return {Vec2(-s * line.slope, s), s * line.intercept};
}

namespace {
// The half-planes of the slide region of `lines` in turn: the strip
// |X| ≤ x_limit's two, then each line's slide side. True when they bound it
// (a line bounds it from above and one from below).
template <class Visit>
bool for_each_half_plane(std::span<const SlidingLine> lines, double x_limit, const Visit& visit) {
  visit(HalfPlane{Vec2(1, 0), x_limit});
  visit(HalfPlane{Vec2(-1, 0), x_limit});
  bool above = false, below = false;
  for (const auto& line : lines) {
    const HalfPlane h = slide_side(line);
    above |= h.a.y() > 0;
    below |= h.a.y() < 0;
    visit(h);
  }
  return above && below;
}
}  // namespace

Region region_of_lines(std::span<const SlidingLine> lines, double x_limit) {
  Region region;
  region.half_planes.reserve(2 + lines.size());
  region.bounded = for_each_half_plane(lines, x_limit, [&](const HalfPlane& h) { region.half_planes.push_back(h); });
  if (!region.bounded) {
    region.area = kInf;
    return region;
  }
  region.vertices = clip_to_polygon(region.half_planes, x_limit);
  region.area = region.vertices.empty() ? 0.0 : polygon_area(region.vertices);
  return region;
}

Region jamming_region(Mode m, const Geometry& g, ForceRatios kq) {
  const SlidingLine lines[] = {mode_line(m, Tilt::Plus, g, kq), mode_line(m, Tilt::Minus, g, kq)};
  return region_of_lines(lines, 1.0 / g.friction.mu);
}

namespace {
constexpr Vocabulary<Status, 4> kStatuses = {{{Status::Slide, "slide"},
                                              {Status::Jam, "jam"},
                                              {Status::Boundary, "boundary"},
                                              {Status::NoInsertionForce, "no-insertion-force"}}};
static_assert(in_enum_order(kStatuses));
}  // namespace

std::string_view status_name(Status s) { return name_of(kStatuses, s); }

double signed_margin(const Region& region, const Vec2& p) {
  if (!region.bounded) {
    double d = kInf;
    for (const auto& h : region.half_planes) d = std::min(d, (h.b - h.a.dot(p)) / h.a.norm());
    return d;
  }
  const auto& v = region.vertices;
  const std::size_t n = v.size();
  double inside = kInf;
  for (std::size_t i = 0; i < n; ++i) inside = std::min(inside, left_distance(p, v[i], v[(i + 1) % n]));
  if (inside >= 0) return inside;
  double outside = kInf;
  for (std::size_t i = 0; i < n; ++i)
    outside = std::min(outside, segment_distance(p, v[i], v[(i + 1) % n]));
  return -outside;
}

double signed_margin(std::span<const SlidingLine> lines, double x_limit, const Vec2& p) {
  // The half-planes of region_of_lines, their distances as signed_margin
  // takes them for the strip.
  double d = kInf;
  const bool bounded = for_each_half_plane(lines, x_limit, [&](const HalfPlane& h) {
    d = std::min(d, (h.b - h.a.dot(p)) / h.a.norm());
  });
  if (!bounded || d > 0) return d;  // the strip, or inside: the nearest line bounds the region
  return signed_margin(region_of_lines(lines, x_limit), p);
}

Verdict classify(const Region& region, double r, const Eigen::Vector3d& w, double tolerance) {
  if (!w.allFinite())
    throw InputError(fmt::format("wrench ({}, {}, {}) must be finite", w(0), w(1), w(2)));
  Verdict v;
  if (!(w(1) > 0)) return v;
  v.x = w(0) / w(1);
  v.y = w(2) / (r * w(1));
  if (region.empty()) {
    v.status = Status::Jam;
    return v;
  }
  const double margin = signed_margin(region, Vec2(v.x, v.y));
  v.margin = margin;
  v.status = std::abs(margin) <= tolerance ? Status::Boundary
             : margin > 0                  ? Status::Slide
                                           : Status::Jam;
  return v;
}

}  // namespace dualpeg
