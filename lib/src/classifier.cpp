#include "dualpeg/classifier.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>

#include "dualpeg/errors.hpp"

namespace dualpeg {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

Classifier::Classifier(const Region& region, double r, double tolerance)
    : bounded_(region.bounded), empty_(region.empty()), r_(r), tolerance_(tolerance) {
  if (!(r > 0) || !std::isfinite(r)) throw InputError(fmt::format("r must be finite and > 0 (got {})", r));
  if (!(tolerance >= 0) || !std::isfinite(tolerance))
    throw InputError(fmt::format("tolerance must be a finite number >= 0 (got {})", tolerance));
  if (!bounded_) {  // the strip: half-planes a·p ≤ b, normalised; no edge extent
    for (const auto& h : region.half_planes) {
      const double n = h.a.norm();
      edges_.push_back({-h.a.x() / n, -h.a.y() / n, h.b / n, 0, 0, 0, kInf});
    }
    return;
  }
  const auto& v = region.vertices;
  for (std::size_t i = 0; i < v.size() && !empty_; ++i) {
    const Eigen::Vector2d a = v[i], e = v[(i + 1) % v.size()] - a;
    const double length = e.norm();
    const Eigen::Vector2d u = e / length;  // counter-clockwise: the inside is on the left
    edges_.push_back({-u.y(), u.x(), u.y() * a.x() - u.x() * a.y(), u.x(), u.y(), -u.dot(a), length});
  }
}

double Classifier::margin(double x, double y) const {
  // One pass, no data-dependent branch (a wrench trace crosses the boundary
  // at random): the inside distance and the squared outside one together.
  double inside = kInf, outside2 = kInf;
  for (const Edge& e : edges_) {
    const double d = e.nx * x + e.ny * y + e.c;
    const double t = e.ex * x + e.ey * y + e.t0;
    const double s = std::max(0.0, std::max(-t, t - e.length));
    inside = std::min(inside, d);
    outside2 = std::min(outside2, d * d + s * s);
  }
  const double outside = -std::sqrt(outside2);
  return inside >= 0 || !bounded_ ? inside : outside;
}

Verdict Classifier::operator()(const Eigen::Vector3d& w) const {
  if (!w.allFinite())
    throw InputError(fmt::format("wrench ({}, {}, {}) must be finite", w(0), w(1), w(2)));
  Verdict v;
  if (!(w(1) > 0)) return v;
  v.x = w(0) / w(1);
  v.y = w(2) / (r_ * w(1));
  if (empty_) {
    v.status = Status::Jam;
    return v;
  }
  const double m = margin(v.x, v.y);
  v.margin = m;
  v.status = std::abs(m) <= tolerance_ ? Status::Boundary : m > 0 ? Status::Slide : Status::Jam;
  return v;
}

std::size_t Classifier::classify_all(std::size_t n, const double* w, std::int8_t* status, double* x,
                                     double* y, double* margin) const {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < n; ++i) {
    const double fx = w[3 * i], fz = w[3 * i + 1], m = w[3 * i + 2];
    if (!std::isfinite(fx) || !std::isfinite(fz) || !std::isfinite(m)) return i;
    if (!(fz > 0)) {
      status[i] = static_cast<std::int8_t>(Status::NoInsertionForce);
      x[i] = y[i] = margin[i] = nan;
      continue;
    }
    x[i] = fx / fz;
    y[i] = m / (r_ * fz);
    if (empty_) {
      status[i] = static_cast<std::int8_t>(Status::Jam);
      margin[i] = nan;
      continue;
    }
    const double d = this->margin(x[i], y[i]);
    margin[i] = d;
    status[i] = static_cast<std::int8_t>(std::abs(d) <= tolerance_ ? Status::Boundary
                                         : d > 0                    ? Status::Slide
                                                                    : Status::Jam);
  }
  return n;
}

}  // namespace dualpeg
