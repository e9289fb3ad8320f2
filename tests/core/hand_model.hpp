// An independent, hand-written model of each mode for the tests: the contact
// positions typed in from the paper's stated moment arms (not from the lib's
// site table), the normal forces solved by hand from ΣFx = 0 and ΣFz = 0 with
// Cramer's rule, and M taken from ΣM = 0 — the textbook route, not the lib's
// cross-product route.
#pragma once

#include <cmath>
#include <vector>

#include "dualpeg/geometry.hpp"

namespace hand {

struct C {
  double x, z, n;  // position (z down) and normal direction along x
  int group;       // 0 or 1: which independent force it belongs to
  double weight;   // f = weight · g_group
};

inline double share_tied(double k) { return std::isinf(k) ? 1.0 : k / (1 + k); }
inline double share_base(double k) { return std::isinf(k) ? 0.0 : 1 / (1 + k); }

// Tilt "+": tips shifted to +x. Positions from the arms printed in §2.2–2.6.
inline std::vector<C> contacts(dualpeg::Mode m, const dualpeg::Geometry& g, double k, double q) {
  const double s = g.sp / 2, r1 = g.r1, r2 = g.r2, l = g.l;
  using dualpeg::Mode;
  switch (m) {
    case Mode::TwoPointInner:  // r_a = 0, r_b = r_d = Sp/2 - r, r_c = l
      return {{-(s - r1), 0, -1, 0, 1}, {s - r2, -l, +1, 1, 1}};
    case Mode::TwoPointOuter:  // r_a = l, r_b = r_c = Sp/2 + r
      return {{-(s + r1), -l, +1, 0, 1}, {s + r2, 0, -1, 1, 1}};
    case Mode::ThreePointOuter:  // r_a = l, r_c = Sp/2 - r, r_b = r_d = Sp/2 + r; f3 = k f2
      return {{-(s + r1), -l, +1, 0, 1},
              {-(s - r1), 0, -1, 1, share_base(k)},
              {s + r2, 0, -1, 1, share_tied(k)}};
    case Mode::ThreePointInner:  // r_a = Sp/2 + r, r_b = r_e = l, r_c = r_d = Sp/2 - r; f3 = k f1
      return {{-(s + r1), -l, +1, 0, share_base(k)},
              {-(s - r1), 0, -1, 1, 1},
              {s - r2, -l, +1, 0, share_tied(k)}};
    case Mode::FourPoint:  // r_b = Sp/2 + r1, r_c = Sp/2 - r1, r_d = Sp/2 - r2, r_f = Sp/2 + r2
      return {{-(s + r1), -l, +1, 0, share_base(k)},
              {-(s - r1), 0, -1, 1, share_base(q)},
              {s - r2, -l, +1, 0, share_tied(k)},
              {s + r2, 0, -1, 1, share_tied(q)}};
    default: return {};
  }
}

struct Line {
  double slope, intercept;
};

// Y(X) = M/(r Fz) with Fz = 1: solve the group forces from
//   Fx + Σ n_i f_i = 0,   Fz − μ Σ f_i = 0,
// then M from  M + Σ (z_i n_i f_i − x_i (−μ f_i)) = 0.
inline double y_at(const std::vector<C>& cs, const dualpeg::Geometry& g, double X) {
  double a[2] = {0, 0};  // Σ n_i weight_i per group
  double b[2] = {0, 0};  // Σ weight_i per group
  for (const auto& c : cs) a[c.group] += c.n * c.weight, b[c.group] += c.weight;
  // a0 g0 + a1 g1 = −X ;  μ (b0 g0 + b1 g1) = 1
  const double det = a[0] * b[1] - a[1] * b[0];
  const double g0 = (-X * b[1] - a[1] / g.friction.mu) / det;
  const double g1 = (a[0] / g.friction.mu + X * b[0]) / det;
  const double gs[2] = {g0, g1};
  double moment_of_contacts = 0;
  for (const auto& c : cs) {
    const double f = c.weight * gs[c.group];
    moment_of_contacts += c.z * (c.n * f) - c.x * (-g.friction.mu * f);
  }
  return -moment_of_contacts / g.r();
}

// The line through Y(−1/μ) and Y(+1/μ), the ends of the valid range (a
// difference over the whole range keeps rounding small even for tiny μ).
inline Line line(dualpeg::Mode m, const dualpeg::Geometry& g, double k, double q) {
  const auto cs = contacts(m, g, k, q);
  const double xl = 1 / g.friction.mu, y_left = y_at(cs, g, -xl), y_right = y_at(cs, g, xl);
  return {(y_right - y_left) / (2 * xl), 0.5 * (y_left + y_right)};
}

}  // namespace hand
