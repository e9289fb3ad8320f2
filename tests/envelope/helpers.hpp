// Shared helpers of the envelope tests: random geometries and ranges.
#pragma once

#include <cmath>
#include <random>

#include "dualpeg/envelope.hpp"

namespace envtest {

inline constexpr double kInf = INFINITY;
inline constexpr dualpeg::Mode kRatioModes[] = {dualpeg::Mode::ThreePointOuter,
                                                dualpeg::Mode::ThreePointInner,
                                                dualpeg::Mode::FourPoint};

// A geometry of the model's domain (geometry.hpp: validate). The Sp/Sh mode
// condition is irrelevant to the envelope's maths.
inline dualpeg::Geometry random_geometry(std::mt19937& rng, bool equal_pegs) {
  std::uniform_real_distribution<double> u(0, 1);
  dualpeg::Geometry g;
  g.friction.mu = 0.05 + 0.75 * u(rng);
  g.l = 0.5 + 20 * u(rng);
  g.r1 = 1 + 9 * u(rng);
  g.r2 = equal_pegs ? g.r1 : 1 + 9 * u(rng);
  g.sp = g.r1 + g.r2 + 40 * u(rng);
  g.sh = g.sp;
  return g;
}

inline dualpeg::Range random_ratio_range(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  const double lo = u(rng) < 0.25 ? 0.0 : 3 * u(rng);
  const double pick = u(rng);
  const double hi = pick < 0.2 ? kInf : pick < 0.3 ? lo : lo + 5 * u(rng);
  return {lo, hi};
}

inline dualpeg::ParameterBox random_box(std::mt19937& rng, dualpeg::Mode m, const dualpeg::Geometry& g,
                                        bool vary_mu) {
  std::uniform_real_distribution<double> u(0, 1);
  dualpeg::ParameterBox b;
  b.k = random_ratio_range(rng);
  if (dualpeg::mode_uses_q(m)) b.q = random_ratio_range(rng);
  if (vary_mu) b.mu = dualpeg::Range{g.friction.mu, g.friction.mu * (1.2 + 2 * u(rng))};
  return b;
}

// Boxes and options without designated initialisers (-Wmissing-field-initializers).
inline dualpeg::ParameterBox box(dualpeg::Range k, std::optional<dualpeg::Range> q = {},
                                 std::optional<dualpeg::Range> mu = {}) {
  dualpeg::ParameterBox b;
  b.k = k;
  b.q = q;
  b.mu = mu;
  return b;
}
inline dualpeg::EnvelopeOptions opts(dualpeg::Solver s, int max_iterations = 200,
                                     dualpeg::NloptGlobal global = dualpeg::NloptGlobal::DirectL) {
  dualpeg::EnvelopeOptions o;
  o.solver = s;
  o.max_iterations = max_iterations;
  o.nlopt_global = global;
  return o;
}

}  // namespace envtest
