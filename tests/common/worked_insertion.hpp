// The guide's worked insertion (docs/insertion.md, "Inserting with a compliance"), shared
// by the tests that run it: 10 mm pegs on a 30 mm pitch, holes 30.02 apart (the
// bundled two-point-inner geometry), μ = 0.2, holes 10.05 mm with 0.5 mm × 45°
// chamfers, a wrist of Kx = 10 N/mm, Kθ = 1e4 N·mm/rad with its centre 50 mm
// above the tips, errors 0.3 mm and 2 mrad, 240 steps to depth 12.
#pragma once

#include <numbers>

#include "dualpeg/design.hpp"
#include "dualpeg/geometry.hpp"
#include "dualpeg/insertion.hpp"

namespace dualpeg::test {

inline InsertionProblem worked_insertion() {
  InsertionProblem p;
  const Geometry g = default_geometry(Mode::TwoPointInner);
  p.parts = g;
  p.friction = g.friction;
  p.holes = {5.025, 5.025};
  p.chamfer = {0.5, std::numbers::pi / 4};
  p.compliance = {10, 1e4, 50};
  p.error = {0.3, 0.002};
  p.depth_max = 12;
  p.steps = 240;
  return p;
}

// A cheap design over the same parts: only Kx free (log scale, 1..100), the centre at
// the tips, a 2 x 2 error box of ±0.3 mm and ±2 mrad, μ = 0.2, 30 steps to depth 6.
inline DesignProblem small_design() {
  DesignProblem d;
  d.parts = default_geometry(Mode::TwoPointInner);
  d.holes = {5.025, 5.025};
  d.chamfer = {0.5, std::numbers::pi / 4};
  d.errors = {{-0.3, 0.3}, {-0.002, 0.002}};
  d.mu = {0.2, 0.2};
  d.bounds = {{1, 100}, {1e3, 1e3}, {0, 0}};
  d.depth_max = 6;
  d.steps = 30;
  d.box_points = 2;
  d.mu_points = 1;
  return d;
}

}  // namespace dualpeg::test
