// dualpeg — jamming diagrams: the slide region of a mode and the verdict on a
// measured wrench.
//
// Whitney's reading, used by the paper: a wrench whose normalised point
// (X, Y) = (Fx/Fz, M/(r·Fz)) lies inside the region bounded by the mode's two
// tilt lines and the one-point boundaries X = ±1/μ (eq. 3) lets the pegs slide
// in; outside it they jam; on the boundary they are in equilibrium. Each line
// bounds the region on its slide side (SlidingLine::jam_side).
//
// The region is an intersection of half-planes  a·(X, Y) ≤ b. It is a convex
// polygon when bounded (all modes but one-point), the strip |X| ≤ 1/μ for
// one-point contact, and empty where the two lines cross over the whole strip.
//
// Typical use:
//   Region region = jamming_region(Mode::TwoPointInner, g, {k, q});
//   Verdict v = classify(region, g, {fx, fz, m});
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string_view>
#include <vector>

#include "dualpeg/equilibrium.hpp"

namespace dualpeg {

struct HalfPlane {
  Eigen::Vector2d a;  // outward normal (not necessarily unit)
  double b;           // the half-plane is a·p ≤ b
};

struct Region {
  std::vector<HalfPlane> half_planes;
  bool bounded = true;                    // false for the one-point strip
  std::vector<Eigen::Vector2d> vertices;  // counter-clockwise in (X, Y); empty when empty
  double area = 0;                        // +∞ when unbounded
  bool empty() const { return bounded && vertices.size() < 3; }
};

// The convex polygon {p : a·p ≤ b for all half-planes} inside the strip
// |X| ≤ x_limit (x_limit = 1/μ). An empty vector when the intersection is
// empty or degenerate (a segment or a point).
std::vector<Eigen::Vector2d> clip_to_polygon(std::span<const HalfPlane> hp, double x_limit);
double polygon_area(std::span<const Eigen::Vector2d> v);

// The half-plane on the slide side of a line (the side that does not jam).
HalfPlane slide_side(const SlidingLine& line);

// The slide region of a mode: both tilts' lines and X = ±1/μ.
Region jamming_region(Mode m, const Geometry& g, ForceRatios kq = {});
// The region of an arbitrary set of lines inside |X| ≤ x_limit.
Region region_of_lines(std::span<const SlidingLine> lines, double x_limit);

enum class Status { Slide, Jam, Boundary, NoInsertionForce };
std::string_view status_name(Status s);  // "slide", "jam", "boundary", "no-insertion-force"

struct Verdict {
  Status status = Status::NoInsertionForce;
  double x = 0, y = 0;                 // the normalised point (when Fz > 0)
  std::optional<double> margin;        // signed distance in (X, Y) to the nearest
                                       // edge, > 0 inside; none when Fz ≤ 0 or the
                                       // region is empty
};

// Classifies w = (Fx, Fz, M) against a region. r normalises M (Geometry::r()).
// |margin| ≤ tolerance gives Status::Boundary. Fz ≤ 0 is NoInsertionForce.
// Throws InputError for a non-finite component. No heap allocation.
Verdict classify(const Region& region, double r, const Eigen::Vector3d& w,
                 double tolerance = 1e-9);

// Signed distance of p to the region's boundary, > 0 inside. No allocation.
double signed_margin(const Region& region, const Eigen::Vector2d& p);
// signed_margin(region_of_lines(lines, x_limit), p) without building the
// polygon where p is inside it (or the region is the unbounded strip): there
// the distance to the boundary is the least distance to the half-planes'
// lines (a redundant line is farther than the boundary). Outside a bounded
// region, the polygon's distance.
double signed_margin(std::span<const SlidingLine> lines, double x_limit, const Eigen::Vector2d& p);

}  // namespace dualpeg
