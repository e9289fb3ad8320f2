// The guide's worked insertion (docs/insertion.md, "Inserting with a compliance"), shared
// by the tests that run it: 10 mm pegs on a 30 mm pitch, holes 30.02 apart (the
// bundled two-point-inner geometry), μ = 0.2, holes 10.05 mm with 0.5 mm × 45°
// chamfers, a wrist of Kx = 10 N/mm, Kθ = 1e4 N·mm/rad with its centre 50 mm
// above the tips, errors 0.3 mm and 2 mrad, 240 steps to depth 12.
#pragma once

#include <numbers>

#include "dualpeg/geometry.hpp"
#include "dualpeg/insertion.hpp"

namespace dualpeg::test {

inline InsertionProblem worked_insertion() {
  InsertionProblem p;
  p.g = default_geometry(Mode::TwoPointInner);
  p.holes = {5.025, 5.025};
  p.chamfer = {0.5, std::numbers::pi / 4};
  p.compliance = {10, 1e4, 50};
  p.error = {0.3, 0.002};
  p.depth_max = 12;
  p.steps = 240;
  return p;
}

}  // namespace dualpeg::test
