// lib/src/small_lu.hpp (internal to the library): the complete-pivoting LU in
// fixed storage claims Eigen 3.4's FullPivLU's rank to the bit and its
// solution to round-off. Checked against Eigen itself (a different
// implementation: the dynamic-size FullPivLU the insertion's Newton used
// before) on random, badly scaled, rank-deficient and tied matrices of every
// size the Newton takes (5 to 12) and the smaller ones: the rank; the
// solution's backward error, ‖A·y − b‖∞ ≤ 8·n·ε·(‖A‖∞·‖y‖∞ + ‖b‖∞), the
// bound of a backward-stable solve (Higham, Accuracy and Stability of
// Numerical Algorithms, 2nd ed., §9.3, with a margin); and the distance to
// Eigen's solution, no more than the two backward errors can explain
// (κ∞(A) times them, κ from Eigen's inverse).
#include <catch2/catch.hpp>

#include <Eigen/LU>
#include <cstdint>
#include <limits>
#include <random>

#include "../../lib/src/small_lu.hpp"

using dualpeg::insertion::SmallLU;

namespace {

constexpr int kCapacity = 12;
using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kCapacity, kCapacity>;
using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kCapacity, 1>;

// A random n × n matrix of one of four kinds: plain, rows scaled over 20
// decades (the Newton's force and gap rows), rank n − 1 (a row repeated),
// or with integer entries (ties in the pivot search).
Matrix random_matrix(std::mt19937_64& rng, int n, int kind) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> small(-2, 2);
  Matrix a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = kind == 3 ? small(rng) : u(rng);
  if (kind == 1)
    for (int i = 0; i < n; ++i) a.row(i) *= std::pow(10.0, 20.0 * (u(rng)));
  if (kind == 2 && n > 1) a.row(n - 1) = a.row(0);
  return a;
}

}  // namespace

TEST_CASE("small_lu: rank equals Eigen's FullPivLU's, the solution equals it to round-off", "[insertion][lu]") {
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> u(-1, 1);
  int compared = 0, full_rank = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const int n = 1 + trial % kCapacity, kind = (trial / kCapacity) % 4;
    const Matrix a = random_matrix(rng, n, kind);
    Vector b(n);
    for (int i = 0; i < n; ++i) b[i] = u(rng);
    const Eigen::FullPivLU<Matrix> eigen(a);
    SmallLU<kCapacity> ours;
    ours.compute(a);
    INFO("n " << n << ", kind " << kind << ", trial " << trial);
    REQUIRE(ours.rows() == n);
    REQUIRE(ours.rank() == eigen.rank());
    ++compared;
    if (ours.rank() < n) continue;  // the Newton refuses a rank-deficient Jacobian
    ++full_rank;
    const Vector x = eigen.solve(b), y = ours.solve(b);
    constexpr double eps = std::numeric_limits<double>::epsilon();
    const double norm_a = a.cwiseAbs().rowwise().sum().maxCoeff(), norm_b = b.lpNorm<Eigen::Infinity>();
    const auto backward = [&](const Vector& v) {
      return (a * v - b).lpNorm<Eigen::Infinity>() / (norm_a * v.lpNorm<Eigen::Infinity>() + norm_b);
    };
    CHECK(backward(y) <= 8 * n * eps);
    const double kappa = norm_a * eigen.inverse().cwiseAbs().rowwise().sum().maxCoeff();
    const double bound = kappa * (backward(x) + backward(y) + 8 * n * eps);
    CHECK((y - x).lpNorm<Eigen::Infinity>() <= bound * std::max(x.lpNorm<Eigen::Infinity>(), y.lpNorm<Eigen::Infinity>()));
  }
  CHECK(compared == 4000);
  CHECK(full_rank > 2000);  // the repeated-row quarter is rank-deficient, and some integer ones
}
