// dualpeg — classifying many wrenches against one slide region, fast.
//
// classify() (diagram.hpp) judges one wrench from the region's vertices,
// recomputing each edge's length on every call. A force-control loop or a
// logged trace judges millions of wrenches against the SAME region, so
// Classifier precomputes, once, every edge's unit inward normal n̂, direction ê
// and length L. For p = (X, Y):
//   distance to edge i's line (> 0 inside):  d_i = n̂_i·(p − a_i)
//   inside (all d_i ≥ 0):                     margin = min_i d_i
//   outside:  margin = −min_i √(d_i² + s_i²),  s_i = max(0, −t_i, t_i − L_i),
//             t_i = ê_i·(p − a_i)  (the distance to the segment, split into its
//             parts across and along the edge; one square root per wrench).
// The one-point strip (unbounded) uses the normalised half-planes. The verdict
// is classify()'s: Fz ≤ 0 → NoInsertionForce, |margin| ≤ tolerance → Boundary,
// an empty region → Jam without margin. Results agree with classify() to
// round-off (≈1e-15 relative; tested on 10^5 random wrenches per mode).
//
// Typical use:
//   const Classifier judge(jamming_region(m, g, kq), g.r());
//   Verdict v = judge(w);                                   // one wrench, no allocation
//   judge.classify_all(n, wrenches, status, x, y, margin);  // n×3 row-major array
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "dualpeg/diagram.hpp"

namespace dualpeg {

class Classifier {
 public:
  // r: the moment normaliser (Geometry::r()). Throws InputError for a
  // non-finite or negative tolerance or r ≤ 0.
  Classifier(const Region& region, double r, double tolerance = 1e-9);

  // The verdict on w = (Fx, Fz, M); throws InputError for a non-finite
  // component. No heap allocation.
  Verdict operator()(const Eigen::Vector3d& w) const;
  // Signed distance of (X, Y) to the region's boundary, > 0 inside.
  double margin(double x, double y) const;

  // n wrenches, row-major (Fx, Fz, M) at wrenches[3i..3i+2]. Writes status[i]
  // (the Status as an integer), x[i], y[i] (NaN when Fz ≤ 0) and margin[i] (NaN
  // when there is none). Returns n, or the index of the first row with a
  // non-finite component (rows before it are written, nothing after it).
  std::size_t classify_all(std::size_t n, const double* wrenches, std::int8_t* status, double* x,
                           double* y, double* margin) const;

 private:
  struct Edge {
    double nx, ny, c;   // d = nx·X + ny·Y + c, the inward distance to the line
    double ex, ey, t0;  // t = ex·X + ey·Y + t0, the position along the edge
    double length;
  };
  std::vector<Edge> edges_;
  bool bounded_ = true, empty_ = false;
  double r_ = 1, tolerance_ = 1e-9;
};

}  // namespace dualpeg
