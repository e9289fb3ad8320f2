// Random insertion problems for the insertion tests (test_step_solver.cpp,
// test_equations.cpp, test_row_insertion.cpp): the issue-22 ranges, μ 0.1–0.4, Kx 0.1–1e4, Kθ 10–1e6,
// Lc 0–4000, unequal pegs and clearances, chamfers of width 0 or up to 1.
// The draws' order is fixed: a seed gives the same problem on every platform.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

#include "dualpeg/insertion.hpp"

namespace dualpeg_test {

// Uniform on [0, 1) from the generator's bits (the same on every platform).
struct Draw {
  std::mt19937_64 rng;
  explicit Draw(std::uint64_t seed) : rng(seed) {}
  double unit() { return static_cast<double>(rng() >> 11) * 0x1p-53; }
  double in(double a, double b) { return a + (b - a) * unit(); }
  double log_in(double a, double b) { return std::exp(in(std::log(a), std::log(b))); }
  double sign() { return unit() < 0.5 ? -1.0 : 1.0; }
};

// The parts, friction, chamfer (width 0 one time in five, else in
// [chamfer_min, 1]) and compliance of a random problem; the error, depth and
// steps are the caller's.
inline dualpeg::InsertionProblem random_parts_and_wrist(Draw& d, double chamfer_min) {
  dualpeg::InsertionProblem p;
  p.friction.mu = d.in(0.1, 0.4);
  p.parts.r1 = d.in(4, 6);
  p.parts.r2 = d.in(4, 6);
  p.parts.sp = d.in(20, 40);
  const double c1 = d.log_in(0.005, 0.05), c2 = d.log_in(0.005, 0.05);
  p.holes = {p.parts.r1 + c1, p.parts.r2 + c2};
  p.parts.sh = p.parts.sp + d.in(-0.9, 0.9) * (c1 + c2);
  p.chamfer = {d.unit() < 0.2 ? 0.0 : d.in(chamfer_min, 1), d.in(30, 60) * std::numbers::pi / 180};
  p.compliance = {d.log_in(0.1, 1e4), d.log_in(10, 1e6), d.unit() < 0.2 ? 0.0 : d.log_in(1, 4000)};
  return p;
}

// A whole random problem: random_parts_and_wrist with chamfers from 0, a
// tilt error of either sign (1e-4 to 1e-2 rad), the tips landing within the
// chamfer (insertion.hpp's "does not enter"), depth 1 to 12.
inline dualpeg::InsertionProblem random_problem(Draw& d, int steps) {
  dualpeg::InsertionProblem p = random_parts_and_wrist(d, 0);
  p.error.theta0 = d.sign() * d.log_in(1e-4, 1e-2);
  const dualpeg::FitInterval f = dualpeg::fit(p.parts, p.holes, 1.0, 0.0);
  const double x_land = d.in(f.lo - 0.95 * p.chamfer.width, f.hi + 0.95 * p.chamfer.width);
  p.error.eps0 = x_land - p.compliance.lc * std::sin(p.error.theta0);
  p.depth_max = d.in(1, 12);
  p.steps = steps;
  return p;
}

}  // namespace dualpeg_test
