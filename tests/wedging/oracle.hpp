// Independent references for the wedging tests: the cone test, the balance of
// a witness, and a second exact decision by a different algorithm.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <vector>

#include "dualpeg/wedging.hpp"

namespace wedge_test {

using dualpeg::ContactForce;
using dualpeg::FrictionContact;

// The tangent convention written out again: n turned a quarter turn ↶+.
inline Eigen::Vector2d tangent(const Eigen::Vector2d& n) { return {n.y(), -n.x()}; }

// Largest violation of a witness: |ΣF|, |ΣM about O| (M = p_z F_x − p_x F_z),
// negative normals, friction beyond μ·normal, and |Σ normal − 1|.
struct WitnessCheck {
  double force = 0, moment = 0, cone = 0, sum = 0;
};
inline WitnessCheck check_witness(const std::vector<FrictionContact>& cs,
                                  const std::vector<ContactForce>& w) {
  WitnessCheck c;
  Eigen::Vector2d F = Eigen::Vector2d::Zero();
  double M = 0, total = 0;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const Eigen::Vector2d f = w[i].normal * cs[i].n + w[i].tangential * tangent(cs[i].n);
    F += f;
    M += cs[i].p.y() * f.x() - cs[i].p.x() * f.y();
    total += w[i].normal;
    c.cone = std::max({c.cone, -w[i].normal, std::abs(w[i].tangential) - cs[i].mu * w[i].normal});
  }
  c.force = F.norm();
  c.moment = std::abs(M);
  c.sum = std::abs(total - 1);
  return c;
}

// A second exact decision (not an LP): the edge wrenches v_j ∈ R³ admit a
// non-zero w ≥ 0 with Σ w_j v_j = 0 iff some minimal such set exists, and a
// minimal one has at most 4 = 3 + 1 members (Carathéodory): a subset S whose
// matrix has a one-dimensional kernel spanned by a vector of one strict sign.
// Enumerates all subsets of 2…4 edges. Contacts must all have μ > 0 here.
inline bool circuit_wedging(const std::vector<FrictionContact>& cs) {
  std::vector<Eigen::Vector3d> v;
  for (const auto& c : cs) {
    const Eigen::Vector2d t = tangent(c.n);
    for (double s : {1.0, -1.0}) {
      const Eigen::Vector2d e = c.n + s * c.mu * t;
      v.emplace_back(e.x(), e.y(), c.p.y() * e.x() - c.p.x() * e.y());
    }
  }
  const int k = static_cast<int>(v.size());
  std::vector<int> pick;
  bool found = false;
  auto test = [&] {
    Eigen::MatrixXd A(3, static_cast<Eigen::Index>(pick.size()));
    for (std::size_t j = 0; j < pick.size(); ++j) A.col(static_cast<Eigen::Index>(j)) = v[static_cast<std::size_t>(pick[j])];
    Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
    lu.setThreshold(1e-10);
    const Eigen::MatrixXd ker = lu.kernel();
    if (ker.cols() != 1 || lu.rank() != static_cast<Eigen::Index>(pick.size()) - 1) return false;
    const Eigen::VectorXd w = ker.col(0) / ker.col(0).cwiseAbs().maxCoeff();
    return w.minCoeff() > 1e-9 || w.maxCoeff() < -1e-9;
  };
  auto rec = [&](auto&& self, int from, int size) -> void {
    if (found) return;
    if (static_cast<int>(pick.size()) == size) {
      found = test();
      return;
    }
    for (int j = from; j < k && !found; ++j) {
      pick.push_back(j);
      self(self, j + 1, size);
      pick.pop_back();
    }
  };
  for (int size = 2; size <= 4 && !found; ++size) rec(rec, 0, size);
  return found;
}

inline Eigen::Vector2d unit(double angle) { return {std::cos(angle), std::sin(angle)}; }

}  // namespace wedge_test
