// The paper's closed forms as printed (see paper.hpp). Each function cites the
// equation; the symbols are the paper's: d = 2r, λ = l/(2rμ).
#include "dualpeg/paper.hpp"

#include <cmath>
#include <fmt/format.h>

#include "dualpeg/errors.hpp"

namespace dualpeg::paper {
namespace {

// k/(1+k), 1/(1+k), (1−k)/(1+k) and (k−1)/(k+1), with their limits at k = ∞.
double k_share(double k) { return std::isinf(k) ? 1.0 : k / (1 + k); }
double base_share(double k) { return std::isinf(k) ? 0.0 : 1 / (1 + k); }
double one_minus_over_plus(double k) { return std::isinf(k) ? -1.0 : (1 - k) / (1 + k); }

struct Symbols {
  double mu, l, r, d, sp, r1, r2, lambda;
};
Symbols symbols(const Geometry& g) {
  const double r = g.r();
  return {g.friction.mu, g.l, r, 2 * r, g.sp, g.r1, g.r2, g.l / (2 * r * g.friction.mu)};
}

}  // namespace

PrintedLine eq3(const Geometry& g) { return {.vertical = true, .x = -1 / g.friction.mu}; }

PrintedLine eq7(const Geometry& g) {
  const auto s = symbols(g);
  return {.slope = s.mu * (s.sp / s.d - s.lambda - 1), .intercept = s.lambda};
}

PrintedLine eq11(const Geometry& g) {
  const auto s = symbols(g);
  return {.slope = -s.mu * (s.sp / (2 * s.r) + s.lambda + 1), .intercept = s.lambda};
}

PrintedLine eq15(const Geometry& g, double k) {
  const auto s = symbols(g);
  return {.slope = -s.mu * (2 * k_share(k) * s.sp / (4 * s.r) + s.lambda + 1),
          .intercept = 2 * base_share(k) * s.sp / (4 * s.r) + s.lambda};
}

PrintedLine eq19(const Geometry& g, double k) {
  const auto s = symbols(g);
  return {.slope = s.mu * (2 * k_share(k) * s.sp / (4 * s.r) - s.lambda - 1),
          .intercept = 2 * base_share(k) * s.sp / (4 * s.r) + s.lambda};
}

PrintedLine eq23(const Geometry& g, double k, double q) {
  const auto s = symbols(g);
  const double slope =
      s.mu * ((one_minus_over_plus(q) - one_minus_over_plus(k)) * s.sp / (4 * s.r) - s.lambda -
              s.r1 / (2 * s.r) * (base_share(q) + base_share(k)) -
              s.r2 / (2 * s.r) * (k_share(q) + k_share(k)));
  const double intercept = (one_minus_over_plus(q) + one_minus_over_plus(k)) * s.sp / (4 * s.r) +
                           s.lambda + s.r1 / (2 * s.r) * (base_share(k) - base_share(q)) +
                           s.r2 / (2 * s.r) * (k_share(k) - k_share(q));
  return {.slope = slope, .intercept = intercept};
}

// The printed closed forms by their equation number; the mode table
// (modes.hpp) names each mode's equation.
PrintedLine printed_line(Mode m, const Geometry& g, ForceRatios kq) {
  switch (mode_equation(m)) {
    case 3: return eq3(g);
    case 7: return eq7(g);
    case 11: return eq11(g);
    case 15: return eq15(g, kq.k);
    case 19: return eq19(g, kq.k);
    case 23: return eq23(g, kq.k, kq.q);
  }
  throw InputError(fmt::format("the paper prints no eq. ({}) for mode {}", mode_equation(m),
                               mode_name(m)));
}

PrintedLine printed_other_tilt(const PrintedLine& line) {
  PrintedLine other = line;
  if (line.vertical) other.x = -line.x;
  else other.intercept = -line.intercept;
  return other;
}

// §2.4, under figure 8.
Greek greek_2_4(const Geometry& g, double k) {
  const auto s = symbols(g);
  const double zeta = 2 * base_share(k) * s.sp / (4 * s.r) + s.lambda;
  return {.alpha = s.sp / s.d + 2 * s.lambda + 1,
          .beta = zeta / (s.mu * (2 * k_share(k) * s.sp / (4 * s.r) + s.lambda + 1)),
          .gamma = -one_minus_over_plus(k) * s.sp / s.d + 1,  // printed (k−1)/(k+1)
          .zeta = zeta};
}

// §2.5, after eq. (19).
Greek greek_2_5(const Geometry& g, double k) {
  const auto s = symbols(g);
  const double zeta = 2 * base_share(k) * s.sp / (4 * s.r) + s.lambda;
  return {.alpha = one_minus_over_plus(k) * s.sp / s.d + 2 * s.lambda + 1,
          .beta = zeta / (s.mu * (s.lambda + 1 - 2 * k_share(k) * s.sp / (4 * s.r))),
          .gamma = s.sp / s.d - 1,
          .zeta = zeta};
}

// §2.6, under figure 12.
Greek greek_2_6(const Geometry& g, double k, double q) {
  const auto s = symbols(g);
  const double zeta = eq23(g, k, q).intercept;  // printed identical to eq. (23)'s intercept
  const double beta_den =
      s.mu * (s.lambda + s.r1 / (2 * s.r) * (base_share(q) + base_share(k)) +
              s.r2 / (2 * s.r) * (k_share(q) + k_share(k)) -
              (one_minus_over_plus(q) - one_minus_over_plus(k)) * s.sp / (4 * s.r));
  return {.alpha = 2 * s.lambda + one_minus_over_plus(k) * s.sp / (4 * s.r) +
                   s.r1 / s.r * base_share(k) + s.r2 / s.r * k_share(k),
          .beta = zeta / beta_den,
          .gamma = one_minus_over_plus(q) * s.sp / (4 * s.r) - s.r1 / s.r * base_share(q) -
                   s.r2 / s.r * k_share(q),
          .zeta = zeta};
}

// The α … ζ printed under a section's diagram, by the mode's section (modes.hpp).
Greek printed_greek(Mode m, const Geometry& g, ForceRatios kq) {
  const std::string_view section = mode_section(m);
  if (section == "2.4") return greek_2_4(g, kq.k);
  if (section == "2.5") return greek_2_5(g, kq.k);
  if (section == "2.6") return greek_2_6(g, kq.k, kq.q);
  throw InputError("the paper prints alpha, beta, gamma, zeta only for sections 2.4-2.6");
}

}  // namespace dualpeg::paper
