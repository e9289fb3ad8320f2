// An LU factorisation with complete pivoting of a small square matrix, in
// fixed storage (internal to lib/src): stage 2's Newton (insertion_equilibrium.cpp)
// factorises and solves systems of 5 to 12 unknowns a thousand times a run,
// where Eigen's FullPivLU on a dynamic-size matrix spent most of its time in
// the size-generic triangular solves (benchmarks/results/insertion.md).
//
// The factorisation is Eigen 3.4's FullPivLU algorithm operation for
// operation (FullPivLU.h: computeInPlace), so that the pivots and the rank
// are Eigen's to the bit: the pivot is the first largest |a_ij| of the
// remaining corner in column order, the column below it divided by it, the
// corner updated by the outer product; the rank counts the pivots above
// ε·n·(largest pivot). The solve permutes, substitutes forward (unit lower)
// and back (upper) row by row, multiplying by the pivots' reciprocals, and
// permutes back: the same answer to a few ulps times the condition number,
// not to the bit (Eigen divides; a chain of dependent divisions was most of
// a chord step's time, benchmarks/results/insertion.md).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

namespace dualpeg::insertion {

template <int Capacity>
class SmallLU {
 public:
  int rows() const { return n_; }
  int rank() const { return rank_; }

  // Factorises the n × n matrix a (any type with a(i, j) and rows()).
  template <class Matrix>
  void compute(const Matrix& a) {
    n_ = static_cast<int>(a.rows());
    for (int j = 0; j < n_; ++j)
      for (int i = 0; i < n_; ++i) at(i, j) = a(i, j);
    int nonzero = n_;
    double max_pivot = 0;
    for (int k = 0; k < n_; ++k) {
      int pr = k, pc = k;
      double biggest = std::abs(at(k, k));
      for (int j = k; j < n_; ++j)
        for (int i = (j == k ? k + 1 : k); i < n_; ++i)
          if (std::abs(at(i, j)) > biggest) biggest = std::abs(at(i, j)), pr = i, pc = j;
      if (biggest == 0) {
        nonzero = k;
        for (int i = k; i < n_; ++i) row_swap_[i] = col_swap_[i] = i;
        break;
      }
      max_pivot = std::max(max_pivot, biggest);
      row_swap_[k] = pr;
      col_swap_[k] = pc;
      if (pr != k)
        for (int j = 0; j < n_; ++j) std::swap(at(k, j), at(pr, j));
      if (pc != k)
        for (int i = 0; i < n_; ++i) std::swap(at(i, k), at(i, pc));
      const double pivot = at(k, k);
      for (int i = k + 1; i < n_; ++i) at(i, k) /= pivot;
      for (int j = k + 1; j < n_; ++j)
        for (int i = k + 1; i < n_; ++i) at(i, j) -= at(i, k) * at(k, j);
    }
    for (int i = 0; i < n_; ++i) row_perm_[i] = col_perm_[i] = i;
    for (int k = 0; k < n_; ++k) std::swap(row_perm_[k], row_perm_[row_swap_[k]]);
    for (int k = n_ - 1; k >= 0; --k) std::swap(col_perm_[k], col_perm_[col_swap_[k]]);
    const double threshold = max_pivot * (std::numeric_limits<double>::epsilon() * n_);
    rank_ = 0;
    for (int i = 0; i < nonzero; ++i) rank_ += std::abs(at(i, i)) > threshold;
    for (int i = 0; i < n_; ++i) inverse_pivot_[i] = 1 / at(i, i);
  }

  // x with A·x = b for a full-rank factorisation (b of size rows()): P·b
  // gathered, the two substitutions, Q·c gathered; the size a template
  // argument, so that the loops unroll (the chord steps solve with one
  // factorisation thousands of times a run).
  template <class Vector>
  Vector solve(const Vector& b) const {
    Vector x(n_);
    switch (n_) {
      case 1: solve_sized<1>(b, x); break;
      case 2: solve_sized<2>(b, x); break;
      case 3: solve_sized<3>(b, x); break;
      case 4: solve_sized<4>(b, x); break;
      case 5: solve_sized<5>(b, x); break;
      case 6: solve_sized<6>(b, x); break;
      case 7: solve_sized<7>(b, x); break;
      case 8: solve_sized<8>(b, x); break;
      case 9: solve_sized<9>(b, x); break;
      case 10: solve_sized<10>(b, x); break;
      case 11: solve_sized<11>(b, x); break;
      case 12: solve_sized<12>(b, x); break;
      default: break;
    }
    return x;
  }

 private:
  static_assert(Capacity <= 12, "solve() instantiates the sizes up to 12");
  double& at(int i, int j) { return a_[j * Capacity + i]; }
  double at(int i, int j) const { return a_[j * Capacity + i]; }

  template <int N, class Vector>
  void solve_sized(const Vector& b, Vector& x) const {
    double c[N];
    for (int i = 0; i < N; ++i) c[i] = b[row_perm_[i]];
    forward<N>(c);
    back<N>(c);
    for (int i = 0; i < N; ++i) x[i] = c[col_perm_[i]];
  }

  // L·y = c in place, L unit lower, row by row (a dot product each: no
  // dependent chain of updates).
  template <int N>
  void forward(double* c) const {
    for (int i = 1; i < N; ++i) {
      double t = c[i];
      for (int j = 0; j < i; ++j) t -= at(i, j) * c[j];
      c[i] = t;
    }
  }

  // U·x = y in place, U upper, from the last row up, each row scaled by its
  // pivot's reciprocal (taken once by compute()): a multiplication, where a
  // division's latency chained the rows.
  template <int N>
  void back(double* c) const {
    for (int i = N - 1; i >= 0; --i) {
      double t = c[i];
      for (int j = i + 1; j < N; ++j) t -= at(i, j) * c[j];
      c[i] = t * inverse_pivot_[i];
    }
  }

  int n_ = 0, rank_ = 0;
  std::array<double, Capacity * Capacity> a_{};
  std::array<double, Capacity> inverse_pivot_{};  // 1 / U(i, i)
  // The transpositions of the pivoting, and P and Q as index maps: (P·b)_i =
  // b[row_perm_[i]], (Q·c)_i = c[col_perm_[i]].
  std::array<int, Capacity> row_swap_{}, col_swap_{}, row_perm_{}, col_perm_{};
};

}  // namespace dualpeg::insertion
