// Stage 2 of insertion.hpp (insertion_equilibrium.hpp): Newton on the exact
// equilibrium of an active set, its checks, and the active-set searches.
#include "insertion_equilibrium.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <bit>
#include <limits>
#include <vector>

namespace dualpeg::insertion {

// ---------------------------------------------------------------------------
// Stage 2: Newton on the exact equilibrium of an active set.
//
// The residual and its exact Jacobian. With θ = θ0 + δθ, c = cos θ, s = sin θ,
// R = [[c, s], [−s, c]] (P → H) and R' = dR/dθ:
//   S = (ε0 + δx, l − Lc·c), O = S + R·(0, Lc) = (ε0 + δx + Lc·s, l);
//   ∂S/∂(δx, δθ, l) = [(1, 0), (0, Lc·s), (0, 1)], ∂O = [(1, 0), (Lc·c, 0), (0, 1)].
// A site on its line (insertion_step.hpp's StepContact, constant on the branch):
//   OnHoles (wall, chamfer face): n fixed in H, corner p = S + R·w,
//     gap = n·p − b, ∂p = ∂S + R'·w ∂θ, ∂n = 0;
//   OnPegs (mouth edge B): n = R·n_P, gap = b − n·(B − S), ∂n = R'·n_P ∂θ,
//     ∂gap = −∂n·(B − S) + n·∂S, and the contact point is the foot on the
//     peg's side, p = B − gap·n (chamfer.hpp's p_H), ∂p = −n·∂gap − gap·∂n.
// Friction (insertion_model.hpp): t = σ·J·n with J = [[0, −1], [1, 0]] and
// σ = +1 where n_x < 0, else −1 (t points up), constant off n_x = 0; so the
// contact force is f = N·A·n, A = I + μσJ, with ∂f = A·n ∂N + N·A·∂n. Its
// moment about O, m = d_z·f_x − d_x·f_z with d = p − O, has
// ∂m = ∂d_z·f_x + d_z·∂f_x − ∂d_x·f_z − d_x·∂f_z, ∂d = ∂p − ∂O.
// The support (Model::support_wrench): F_x = −Kx·δx, F_z, and
// M = −Kθ·δθ + d_z·F_x − d_x·F_z with d = S − O = (−Lc·s, −Lc·c):
//   ∂M/∂δx = −Kx·d_z, ∂M/∂δθ = −Kθ + Lc·s·F_x + Lc·c·F_z, ∂M/∂F_z = Lc·s.
// The axial row (S_z − z_S)/L: ∂/∂δθ = Lc·s/L, ∂/∂l = 1/L.
using Unknowns = NewtonVector;
using Jacobian = NewtonMatrix;
using Vec2 = Eigen::Vector2d;
using Block23 = Eigen::Matrix<double, 2, 3>;

ActiveSetEquations::ActiveSetEquations(const Model& m, SiteBits active, const Kinds& kinds, double z_s,
                                       const Eigen::Vector3d& at)
    : m_(m), active_(active), kinds_(kinds), z_s_(z_s) {
  for (std::size_t i = 0; i < m.n; ++i) {
    if (!active.contains(i)) continue;
    if (count_ == kMaxNewtonSites) {  // more than Newton takes (insertion_model.hpp): no solve
      open_ = true;
      break;
    }
    sites_[count_] = i;
    if (kinds[i] == ChamferKind::Open)
      open_ = true;
    else
      line_[count_] = m.line(at, i, kinds[i]);
    ++count_;
  }
}

template <class Vector, class Matrix>
void ActiveSetEquations::evaluate(const Vector& u, Vector& r, Matrix* jac) const {
  const RowInsertionProblem& p = m_.p;
  const int n = size(), k = static_cast<int>(count_);
  const double lc = p.compliance.lc, mu = p.friction.mu, kx = p.compliance.kx, kt = p.compliance.ktheta;
  const double th = p.error.theta0 + u[1], c = std::cos(th), s = std::sin(th);
  const auto turn = [&](const Vec2& w) { return Vec2(c * w.x() + s * w.y(), -s * w.x() + c * w.y()); };   // R·w
  const auto dturn = [&](const Vec2& w) { return Vec2(-s * w.x() + c * w.y(), -c * w.x() - s * w.y()); };  // R'·w
  const Vec2 S(p.error.eps0 + u[0], u[2] - lc * c), O(p.error.eps0 + u[0] + lc * s, u[2]);
  Block23 dS, dO;
  dS << 1, 0, 0, 0, lc * s, 1;
  dO << 1, lc * c, 0, 0, 0, 1;
  const double fx = -kx * u[0], fz = u[3 + k];
  const Vec2 ds(-lc * s, -lc * c);  // S − O
  Eigen::Vector3d w(fx, fz, -kt * u[1] + ds.y() * fx - ds.x() * fz);
  r.resize(n);
  if (jac) {
    jac->resize(n, n);
    jac->setZero();
    (*jac)(0, 0) = -kx;
    (*jac)(2, 0) = -kx * ds.y();
    (*jac)(2, 1) = -kt + lc * s * fx + lc * c * fz;
    (*jac)(1, 3 + k) = 1;
    (*jac)(2, 3 + k) = lc * s;
  }
  for (int j = 0; j < k; ++j) {
    const StepContact& line = line_[static_cast<std::size_t>(j)];
    const double normal = u[3 + j];
    Vec2 nh, pt;
    double gap;
    Block23 dn = Block23::Zero(), dp;
    Eigen::RowVector3d dgap;
    if (line.line == StepContact::Line::OnHoles) {
      nh = line.normal;
      pt = S + turn(line.point);
      gap = nh.dot(pt) - line.offset;
      dp = dS;
      dp.col(1) += dturn(line.point);
      dgap = nh.transpose() * dp;
    } else {
      nh = turn(line.normal);
      const Vec2 bs = line.point - S;
      gap = line.offset - nh.dot(bs);
      pt = line.point - gap * nh;
      dn.col(1) = dturn(line.normal);
      dgap = -bs.transpose() * dn + nh.transpose() * dS;
      dp = -nh * dgap - gap * dn;
    }
    const double sigma = nh.x() < 0 ? 1.0 : -1.0;
    const auto along = [&](const Vec2& v) { return Vec2(v.x() - mu * sigma * v.y(), v.y() + mu * sigma * v.x()); };  // A·v
    const Vec2 an = along(nh), f = normal * an, d = pt - O;
    w += Eigen::Vector3d(f.x(), f.y(), d.y() * f.x() - d.x() * f.y());
    r[3 + j] = gap / m_.length_scale;
    if (!jac) continue;
    const Block23 dd = dp - dO;
    for (int v = 0; v < 3; ++v) {
      const Vec2 df = normal * along(dn.col(v));
      (*jac)(0, v) += df.x();
      (*jac)(1, v) += df.y();
      (*jac)(2, v) += dd(1, v) * f.x() + d.y() * df.x() - dd(0, v) * f.y() - d.x() * df.y();
      (*jac)(3 + j, v) = dgap[v] / m_.length_scale;
    }
    (*jac)(0, 3 + j) = an.x();
    (*jac)(1, 3 + j) = an.y();
    (*jac)(2, 3 + j) = d.y() * an.x() - d.x() * an.y();
  }
  const double fs = m_.force_scale, ms = m_.force_scale * m_.moment_radius;
  r[0] = w[0] / fs;
  r[1] = w[1] / fs;
  r[2] = w[2] / ms;
  r[3 + k] = (S.y() - z_s_) / m_.length_scale;
  if (jac) {
    jac->row(0) /= fs;
    jac->row(1) /= fs;
    jac->row(2) /= ms;
    (*jac)(3 + k, 1) = lc * s / m_.length_scale;
    (*jac)(3 + k, 2) = 1 / m_.length_scale;
  }
}

Unknowns ActiveSetEquations::residual(const Unknowns& u) const {
  Unknowns r;
  evaluate(u, r, static_cast<Jacobian*>(nullptr));
  return r;
}

Jacobian ActiveSetEquations::jacobian(const Unknowns& u) const {
  Unknowns r;
  Jacobian jac;
  evaluate(u, r, &jac);
  return jac;
}

// Newton with the exact Jacobian, run until the residual stops falling
// (round-off of the actual forces, whatever their size) or the step is below
// round-off in every unknown; true when it got there and the scaled residual
// is small. The last factorised Jacobian (of this solve or, on the same
// active set and branches, of an earlier one: Model::newton_memo) is kept
// while its full step at least halves the residual (a warm start is close:
// the chord method saves a factorisation), and refreshed after a step that
// did not cut it kSlowChord-fold (the chord's rate is linear, Newton's
// quadratic; benchmarks/results/insertion.md measured 0.1 to 3e-4); when it
// does not halve it and the residual is already at 1e-14, the solve ends
// there. Once the residual is small a fresh step that does not lower it is
// halved 3 times at most (not 30: that stagnation test was half of a
// warm-started step's cost).
constexpr double kSlowChord = 1e-3;

namespace {
// A Newton or chord step below round-off in every unknown: |Δu_j| ≤ 4ε·|u_j|.
// Taking it changes u by an ulp or two; iterating further only chases the
// residual's round-off.
template <class Vector>
bool below_round_off(const Vector& u, const Vector& step) {
  constexpr double kUlps = 4 * std::numeric_limits<double>::epsilon();
  for (int j = 0; j < u.size(); ++j)
    if (!(std::abs(step[j]) <= kUlps * std::abs(u[j]))) return false;
  return true;
}

// The last step of a solve: below round-off itself, or, once the residual is
// below the 1e-10 the solve asks for and the iteration contracts at a rate
// θ = |Δu_k|/|Δu_{k−1}| ≤ 0.1 (measured on the last two full steps), with the
// steps after it, whose sum is at most θ/(1 − θ)·|Δu_k| (the a posteriori
// bound of the contraction mapping theorem), below round-off: then the
// residual at u + Δu_k is not evaluated, as it is not after a step below
// round-off.
class StepHistory {
 public:
  template <class Vector>
  bool last(const Vector& u, const Vector& r, const Vector& step) {
    const double norm = step.norm(), theta = previous_ > 0 ? norm / previous_ : 1.0;
    previous_ = norm;
    return below_round_off(u, step) || (r.template lpNorm<Eigen::Infinity>() <= 1e-10 && theta <= 0.1 &&
                                        below_round_off(u, Vector((theta / (1 - theta)) * step)));
  }
  void forget() { previous_ = 0; }  // a step cut short: no rate to measure

 private:
  double previous_ = 0;  // the last full step's norm
};
}  // namespace

template <class Vector>
bool ActiveSetEquations::solve_sized(Vector& u) const {
  using Matrix = Eigen::Matrix<double, Vector::RowsAtCompileTime, Vector::RowsAtCompileTime>;
  const int n = size();
  Vector r;
  evaluate(u, r, static_cast<Matrix*>(nullptr));
  const auto residual_at = [&](const Vector& v) {
    Vector out;
    evaluate(v, out, static_cast<Matrix*>(nullptr));
    return out;
  };
  NewtonMemo& memo = m_.newton_memo;
  auto& lu = memo.lu;
  // lu holds a Jacobian from an earlier iterate of these equations
  bool kept = memo.valid && memo.active == active_.bits && memo.kinds == kinds_ && lu.rows() == n;
  StepHistory steps;
  for (int it = 0; it < 40; ++it) {
    if (!r.allFinite()) return false;
    if (r.template lpNorm<Eigen::Infinity>() == 0) return true;
    if (kept) {
      const Vector step = lu.solve(Vector(-r));
      if (steps.last(u, r, step)) {
        u += step;
        return r.template lpNorm<Eigen::Infinity>() <= 1e-10;
      }
      const Vector trial = u + step, rt = residual_at(trial);
      if (rt.allFinite() && rt.norm() <= 0.5 * r.norm()) {
        if (rt.norm() > kSlowChord * r.norm()) kept = false;  // slow: a fresh Jacobian next
        u = trial;
        r = rt;
        continue;
      }
      if (r.template lpNorm<Eigen::Infinity>() <= 1e-14) break;
      steps.forget();
    }
    Matrix jac;
    evaluate(u, r, &jac);
    lu.compute(jac);
    kept = true;
    memo.valid = lu.rank() == n;
    memo.active = active_.bits;
    memo.kinds = kinds_;
    if (!memo.valid) return false;
    const Vector step = lu.solve(Vector(-r));
    if (steps.last(u, r, step)) {
      u += step;
      return r.template lpNorm<Eigen::Infinity>() <= 1e-10;
    }
    // Backtrack on the residual norm (the kinematics is nonlinear in θ).
    double t = 1.0;
    Vector trial, rt;
    bool better = false;
    const int halvings = r.template lpNorm<Eigen::Infinity>() <= 1e-10 ? 3 : 30;
    for (int b = 0; b < halvings && !better; ++b, t *= 0.5) {
      trial = u + t * step;
      rt = residual_at(trial);
      better = rt.allFinite() && rt.norm() < r.norm();
    }
    if (!better) break;  // stagnation: round-off reached
    if (t != 0.5) steps.forget();  // the full step was cut
    u = trial;
    r = rt;
  }
  return r.template lpNorm<Eigen::Infinity>() <= 1e-10;
}

// Newton in fixed-size vectors of the equations' size (the loop's copies and
// norms were a third of a dynamic-size solve's time).
bool ActiveSetEquations::solve(Unknowns& u) const {
  if (open_) return false;
  const auto sized = [&]<int N>() {
    Eigen::Matrix<double, N, 1> v = u;
    const bool ok = solve_sized(v);
    u = v;
    return ok;
  };
  static_assert(4 + kMaxNewtonSites == 12, "one case a size below");
  switch (size()) {
    case 5: return sized.template operator()<5>();
    case 6: return sized.template operator()<6>();
    case 7: return sized.template operator()<7>();
    case 8: return sized.template operator()<8>();
    case 9: return sized.template operator()<9>();
    case 10: return sized.template operator()<10>();
    case 11: return sized.template operator()<11>();
    case 12: return sized.template operator()<12>();
    default: return false;
  }
}

Check judge(const Model& m, const Solution& sol, std::size_t* offender) {
  double worst = 0;
  std::size_t who = m.n;
  const std::array<double, kMaxSites> gaps = m.gaps(sol.q, sol.kinds);
  for (std::size_t i = 0; i < m.n; ++i) {
    if (sol.active.contains(i)) continue;
    const double gap = gaps[i];
    if (gap < m.gap_floor && gap < worst) worst = gap, who = i;
  }
  if (who < m.n) {
    if (offender) *offender = who;
    return Check::Penetration;
  }
  for (std::size_t i = 0; i < m.n; ++i)
    if (sol.active.contains(i) && sol.normal[i] < worst) worst = sol.normal[i], who = i;
  if (who < m.n) {
    if (offender) *offender = who;
    return Check::NegativeNormal;
  }
  if (!sol.active.empty() && sol.fz < 0) return Check::Pulling;
  return Check::Ok;
}

bool solve_on_branch(const Model& m, SiteBits active, const Kinds& kinds, double z_s, const Solution& start,
                     Solution& out, int& newton_solves) {
  if (active.empty()) {
    out = Solution{};
    out.q = m.rest(z_s);
    out.kinds = m.kinds_at(out.q);
    return true;
  }
  const ActiveSetEquations eq(m, active, kinds, z_s, start.q);
  const int k = eq.size() - 4;
  Unknowns u(eq.size());
  u.head<2>() = start.deflection;
  u[2] = start.q[2];
  for (int j = 0; j < k; ++j) u[3 + j] = std::max(start.normal[eq.site(j)], 0.0);
  u[3 + k] = start.fz;
  ++newton_solves;
  if (!eq.solve(u)) return false;
  out = Solution{};
  out.q = m.pose_of(u.head<2>(), u[2]);
  out.deflection = u.head<2>();
  out.active = active;
  out.kinds = kinds;
  out.fz = u[3 + k];
  for (int j = 0; j < k; ++j) out.normal[eq.site(j)] = u[3 + j];
  return relative_balance(m, out) <= 1e-10;
}

Check solve_active_set(const Model& m, SiteBits active, Kinds kinds, double z_s, Solution start,
                       Solution& out, int& newton_solves, std::size_t* offender) {
  if (active.empty()) {
    // No contact: the springs at rest, exactly (Newton would stop at
    // round-off-sized forces, whose relative balance means nothing).
    out = Solution{};
    out.q = m.rest(z_s);
    out.kinds = m.kinds_at(out.q);
    return judge(m, out, offender);
  }
  for (int round = 0; round < 4; ++round) {
    if (!solve_on_branch(m, active, kinds, z_s, start, out, newton_solves)) return Check::NotConverged;
    const Kinds now = m.kinds_at(out.q);
    if (now == kinds) return judge(m, out, offender);
    // A corner passed B, or B passed the tip plane: re-solve on the new branch.
    kinds = now;
    start = out;
  }
  return Check::KindChanged;
}

ActiveSetSearch search_active_set(const Model& m, SiteBits set, Solution guess, double z_s,
                                  VisitedSets& visited, int& newton_solves) {
  ActiveSetSearch out;
  for (int it = 0; it < kSearchRounds; ++it) {
    if (visited.contains(set)) break;
    visited.insert(set);
    std::size_t who = m.n;
    out.set = set;
    out.last = solve_active_set(m, set, guess.kinds, z_s, guess, out.sol, newton_solves, &who);
    if (out.last == Check::Penetration) {
      set.insert(who);
      out.added.insert(who);
      guess.q = out.sol.q;
      guess.deflection = out.sol.deflection;
    } else if (out.last == Check::NegativeNormal) {
      set.erase(who);
    } else {
      break;
    }
  }
  return out;
}

SubsetSearch search_subsets(const Model& m, SiteBits candidates, SiteBits reference, const Solution& guess,
                            double z_s, const VisitedSets& visited, int& newton_solves) {
  // More candidates than kMaxSubsetSites (a row pinched at a zero-width fit
  // touches at many sites): the reference's and those nearest to touching.
  if (candidates.size() > kMaxSubsetSites) {
    const std::array<double, kMaxSites> gaps = m.gaps(guess.q, guess.kinds);
    SiteBits kept{candidates.bits & reference.bits};
    while (kept.size() < kMaxSubsetSites) {
      std::size_t best = m.n;
      for (std::size_t i = 0; i < m.n; ++i)
        if (candidates.contains(i) && !kept.contains(i) && (best == m.n || gaps[i] < gaps[best])) best = i;
      if (best == m.n) break;
      kept.insert(best);
    }
    candidates = kept;
  }
  // Its subsets in increasing order (b ↦ (b − c) & c steps through the
  // submasks of c upwards), then by their distance from the reference.
  std::vector<std::uint32_t> subsets;
  for (std::uint32_t b = 0;; b = (b - candidates.bits) & candidates.bits) {
    subsets.push_back(b);
    if (b == candidates.bits) break;
  }
  std::stable_sort(subsets.begin(), subsets.end(), [&](std::uint32_t a, std::uint32_t b) {
    return std::popcount(a ^ reference.bits) < std::popcount(b ^ reference.bits);
  });
  SubsetSearch out;
  for (auto b : subsets) {
    const SiteBits cand{b};
    if (visited.contains(cand)) continue;
    Solution sol;
    const Check c = solve_active_set(m, cand, guess.kinds, z_s, guess, sol, newton_solves);
    if (c == Check::Ok) {
      out.found = sol;
      return out;
    }
    if (!out.pulling && c == Check::Pulling) out.pulling = sol;  // sol.active = cand
  }
  return out;
}

Eigen::Vector3d project_onto_contacts(const Model& m, SiteBits touching, const Kinds& kinds,
                                      double z_s, Eigen::Vector3d q) {
  const auto constraints = [&](const Eigen::Vector3d& qq) {
    Eigen::VectorXd c(1 + touching.size());
    int j = 0;
    for (std::size_t i = 0; i < m.n; ++i)
      if (touching.contains(i)) c[j++] = m.site(qq, i, kinds[i]).gap / m.length_scale;
    c[j] = (m.support_point(qq).y() - z_s) / m.length_scale;
    return c;
  };
  for (int it = 0; it < 20; ++it) {
    const Eigen::VectorXd c = constraints(q);
    if (c.lpNorm<Eigen::Infinity>() <= 1e-15) break;
    Eigen::MatrixXd jac(c.size(), 3);
    for (int k = 0; k < 3; ++k) {
      const double h = 1e-7 * (std::abs(q[k]) + (k == 1 ? 1e-3 : 1e-3 * m.length_scale));
      Eigen::Vector3d qp = q, qm = q;
      qp[k] += h;
      qm[k] -= h;
      jac.col(k) = (constraints(qp) - constraints(qm)) / (2 * h);
    }
    q += jac.completeOrthogonalDecomposition().solve(-c);
  }
  return q;
}

}  // namespace dualpeg::insertion
