// Seeded uniform draws for the row tests (test_row.cpp, test_row_chamfer.cpp):
// std's distributions over one mt19937_64.
#pragma once

#include <cstdint>
#include <random>

namespace dualpeg_test {

struct Rng {
  std::mt19937_64 rng;
  explicit Rng(std::uint64_t seed) : rng(seed) {}
  double u(double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(rng); }
  int i(int lo, int hi) { return std::uniform_int_distribution<>(lo, hi)(rng); }
  double sign() { return i(0, 1) ? 1.0 : -1.0; }
};

}  // namespace dualpeg_test
