// The tests' brute-force largest tilt (a different algorithm from states.hpp's
// and row.hpp's certified steps): the first tilt of a sign at which `fits`
// fails, by a scan denser near zero (θ_i = 1.4·(i/n)^3, n = 20000) and then
// bisection; 1.4 (the search's top) if none fails.
#pragma once

#include <cmath>

namespace dualpeg_test {

template <class Fits>
double first_misfit_tilt(const Fits& fits, double sign) {
  const double top = 1.4;
  const int n = 20000;
  double prev = 0;
  for (int i = 1; i <= n; ++i) {
    const double th = top * std::pow(static_cast<double>(i) / n, 3);
    if (!fits(sign * th)) {
      double a = prev, b = th;
      for (int it = 0; it < 200; ++it) {
        const double m = 0.5 * (a + b);
        (fits(sign * m) ? a : b) = m;
      }
      return sign * a;
    }
    prev = th;
  }
  return sign * top;
}

}  // namespace dualpeg_test
