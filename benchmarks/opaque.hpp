// A double the optimiser must treat as unknown, for a benchmark's input.
//
// benchmark::DoNotOptimize(double&) of Debian 12's Google Benchmark 1.7.1
// under GCC 12 can leave the double zeroed: its asm constraint "+m,r" lets the
// compiler pick a general register for it (seen: `double t = 1e-3;
// benchmark::DoNotOptimize(t);` then printed t = 0, so a benchmark of
// forming_depth(θ) may time θ = 0). A read through a volatile costs one load.
#pragma once

namespace bench {

inline double opaque(double v) {
  volatile double x = v;
  return x;
}

}  // namespace bench
