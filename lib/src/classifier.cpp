#include "dualpeg/classifier.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "dualpeg/errors.hpp"

namespace dualpeg {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// max and min as the processor's instructions, with no branch (GCC otherwise
// branches on random data, and mispredictions cost more than the arithmetic).
// Both return b when a or b is NaN, as std::max/std::min(a, b) with b second.
inline double branchless_max(double a, double b) {
#if defined(__SSE2__)
  return _mm_cvtsd_f64(_mm_max_sd(_mm_set_sd(a), _mm_set_sd(b)));
#else
  return std::max(a, b);
#endif
}
inline double branchless_min(double a, double b) {
#if defined(__SSE2__)
  return _mm_cvtsd_f64(_mm_min_sd(_mm_set_sd(a), _mm_set_sd(b)));
#else
  return std::min(a, b);
#endif
}
// The status codes the branch-free verdict of classify_all relies on.
static_assert(static_cast<int>(Status::Slide) == 0 && static_cast<int>(Status::Jam) == 1 &&
              static_cast<int>(Status::Boundary) == 2 && static_cast<int>(Status::NoInsertionForce) == 3);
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
  // Blocks of wrenches, each edge applied to a whole block: the inner loops run
  // over wrenches with no branch, so the compiler vectorises them (margin() is
  // the same arithmetic in the same order, one wrench at a time).
  constexpr std::size_t kBlock = 256;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double inside[kBlock], outside2[kBlock];
  for (std::size_t start = 0; start < n; start += kBlock) {
    std::size_t m = std::min(kBlock, n - start);
    const double* wb = w + 3 * start;
    bool stop = false;  // a non-finite row ends the work at that row
    for (std::size_t i = 0; i < m; ++i)
      if (!std::isfinite(wb[3 * i]) || !std::isfinite(wb[3 * i + 1]) || !std::isfinite(wb[3 * i + 2])) {
        m = i;
        stop = true;
        break;
      }
    double* xb = x + start;
    double* yb = y + start;
    for (std::size_t i = 0; i < m; ++i) {
      xb[i] = wb[3 * i] / wb[3 * i + 1];
      yb[i] = wb[3 * i + 2] / (r_ * wb[3 * i + 1]);
      inside[i] = outside2[i] = kInf;
    }
    for (const Edge& e : edges_)
      for (std::size_t i = 0; i < m; ++i) {
        const double d = e.nx * xb[i] + e.ny * yb[i] + e.c;
        const double t = e.ex * xb[i] + e.ey * yb[i] + e.t0;
        const double sq = branchless_max(branchless_max(-t, t - e.length), 0.0);
        inside[i] = branchless_min(d, inside[i]);
        outside2[i] = branchless_min(d * d + sq * sq, outside2[i]);
      }
    // The verdicts without a data-dependent branch (a trace crosses the
    // boundary at random): both margins and every status computed, then chosen.
    for (std::size_t i = 0; i < m; ++i) {
      const std::size_t k = start + i;
      const bool force = wb[3 * i + 1] > 0;
      const double outside = -std::sqrt(outside2[i]);
      const double d = inside[i] >= 0 || !bounded_ ? inside[i] : outside;
      // 0 slide (d > tol), 1 jam (d < -tol), 2 boundary (|d| <= tol); 3 no insertion force
      const int verdict = 2 * static_cast<int>(d <= tolerance_) - static_cast<int>(d < -tolerance_);
      const int code = empty_ ? static_cast<int>(Status::Jam) : verdict;
      status[k] = static_cast<std::int8_t>(force ? code : static_cast<int>(Status::NoInsertionForce));
      margin[k] = force && !empty_ ? d : nan;
      x[k] = force ? x[k] : nan;
      y[k] = force ? y[k] : nan;
    }
    if (stop) return start + m;
  }
  return n;
}

}  // namespace dualpeg
