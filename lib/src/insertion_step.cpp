// The frozen-friction step problem and its active-set SQP solver
// (insertion_step.hpp). Fixed-size Eigen types throughout: no heap allocation.
#include "dualpeg/insertion_step.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

namespace dualpeg {
namespace {

using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;

struct Turn {
  double c, s;
  explicit Turn(double theta) : c(std::cos(theta)), s(std::sin(theta)) {}
  Vec2 r(const Vec2& w) const { return {c * w.x() + s * w.y(), -s * w.x() + c * w.y()}; }   // R·w
  Vec2 dr(const Vec2& w) const { return {-s * w.x() + c * w.y(), -c * w.x() - s * w.y()}; }  // R'·w
};

Vec2 support_point(const StepProblem& p, const Vec2& d) { return {p.eps0 + d.x(), p.z_s}; }

GapDerivatives gap_at(const StepProblem& p, const StepContact& k, const Vec2& d, const Turn& t) {
  GapDerivatives out;
  const Vec2 s = support_point(p, d);
  if (k.line == StepContact::Line::OnHoles) {
    // gap = n·(S + R·w) − b; R'' = −R.
    const Vec2 rw = t.r(k.point);
    out.gap = k.normal.dot(s + rw) - k.offset;
    out.grad = {k.normal.x(), k.normal.dot(t.dr(k.point))};
    out.hess(1, 1) = -k.normal.dot(rw);
  } else {
    // gap = b − (R·n)·(B − S).
    const Vec2 m = t.r(k.normal), dm = t.dr(k.normal), bs = k.point - s;
    out.gap = k.offset - m.dot(bs);
    out.grad = {m.x(), -dm.dot(bs)};
    out.hess(0, 1) = out.hess(1, 0) = dm.x();
    out.hess(1, 1) = m.dot(bs);
  }
  return out;
}

// The energy U, its gradient and Hessian in d, and the sums of the absolute
// terms of each gradient row (the stationarity check's scale).
struct Energy {
  double value = 0;
  Vec2 grad = Vec2::Zero();
  Mat2 hess = Mat2::Zero();
  Vec2 size = Vec2::Zero();
};
Energy energy_at(const StepProblem& p, const Vec2& d, const Turn& t) {
  Energy e;
  const Vec2 s = support_point(p, d);
  e.value = 0.5 * (p.kx * d.x() * d.x() + p.ktheta * d.y() * d.y());
  e.grad = {p.kx * d.x(), p.ktheta * d.y()};
  e.size = e.grad.cwiseAbs();
  e.hess(0, 0) = p.kx;
  e.hess(1, 1) = p.ktheta;
  for (int j = 0; j < p.frozen; ++j) {
    const FrozenForce& f = p.friction[static_cast<std::size_t>(j)];
    const Vec2 rw = t.r(f.point);
    const Vec2 g(-f.force.x(), -f.force.dot(t.dr(f.point)));
    e.value -= f.force.dot(s + rw);
    e.grad += g;
    e.size += g.cwiseAbs();
    e.hess(1, 1) += f.force.dot(rw);
  }
  return e;
}

// Everything at one point, in the scaled variables v = Σ⁻¹·d (Σ = diag(1/√Kx,
// 1/√Kθ)): ∇_v = Σ·∇_d, ∇²_v = Σ·∇²_d·Σ.
struct Point {
  Vec2 d = Vec2::Zero();
  Energy u;
  std::array<GapDerivatives, kMaxStepSites> gap{};
};
Point evaluate(const StepProblem& p, const Vec2& d) {
  Point pt;
  pt.d = d;
  const Turn t(p.theta0 + d.y());
  pt.u = energy_at(p, d, t);
  for (int i = 0; i < p.contacts; ++i)
    pt.gap[static_cast<std::size_t>(i)] = gap_at(p, p.contact[static_cast<std::size_t>(i)], d, t);
  return pt;
}

double violation(const StepProblem& p, const Point& pt) {
  double v = 0;
  for (int i = 0; i < p.contacts; ++i) v += std::max(0.0, -pt.gap[static_cast<std::size_t>(i)].gap);
  return v;
}

// The Hessian of the Lagrangian U − Σ N_i·gap_i in d.
Mat2 lagrangian_hessian(const StepProblem& p, const Point& pt, const std::array<double, kMaxStepSites>& n) {
  Mat2 h = pt.u.hess;
  for (int i = 0; i < p.contacts; ++i) h -= n[static_cast<std::size_t>(i)] * pt.gap[static_cast<std::size_t>(i)].hess;
  return h;
}

double min_eigenvalue(const Mat2& h) {
  const double m = 0.5 * (h(0, 0) + h(1, 1)), d = 0.5 * (h(0, 0) - h(1, 1));
  return m - std::hypot(d, h(0, 1));
}

// The QP  min ½pᵀBp + hᵀp  s.t.  a_iᵀp + c_i ≥ 0  (B positive definite, 2
// variables): its solution has at most two active rows, so the working sets
// of size ≤ 2 are tried nearest to `warm` first (fewest rows added or dropped)
// and the first with multipliers ≥ 0 and every other row satisfied is the
// (unique) solution. Rows are scaled to unit normals by the caller.
struct QpResult {
  bool ok = false;
  Vec2 p = Vec2::Zero();
  std::uint32_t set = 0;
  std::array<double, kMaxStepSites> lambda{};
};
QpResult solve_qp(const Mat2& b, const Vec2& h, int m, const std::array<Vec2, kMaxStepSites>& a,
                  const std::array<double, kMaxStepSites>& c, std::uint32_t warm) {
  const Mat2 binv = b.inverse();
  const Vec2 p0 = -binv * h;
  const double tol_row = 1e-12 * (1 + p0.norm()), tol_lambda = 1e-12 * (1 + h.norm());
  QpResult out;
  const auto try_set = [&](std::uint32_t set) {
    int idx[2] = {0, 0}, k = 0;
    for (int i = 0; i < m && k < 2; ++i)
      if (set >> i & 1u) idx[k++] = i;
    Vec2 p = p0, lam = Vec2::Zero();
    if (k == 1) {
      const Vec2& ai = a[static_cast<std::size_t>(idx[0])];
      const double s = ai.dot(binv * ai);
      lam[0] = -(ai.dot(p0) + c[static_cast<std::size_t>(idx[0])]) / s;
      p = p0 + lam[0] * (binv * ai);
    } else if (k == 2) {
      Mat2 at;  // the two rows as columns
      at.col(0) = a[static_cast<std::size_t>(idx[0])];
      at.col(1) = a[static_cast<std::size_t>(idx[1])];
      const double det = at.determinant();
      if (!(std::abs(det) > 1e-12)) return false;  // parallel rows: no vertex
      p = -at.transpose().inverse() * Vec2(c[static_cast<std::size_t>(idx[0])], c[static_cast<std::size_t>(idx[1])]);
      lam = at.inverse() * (b * p + h);  // B·p + h = Aᵀ·λ
    }
    for (int j = 0; j < k; ++j)
      if (!(lam[j] >= -tol_lambda)) return false;
    for (int i = 0; i < m; ++i)
      if (!(set >> i & 1u) &&
          !(a[static_cast<std::size_t>(i)].dot(p) + c[static_cast<std::size_t>(i)] >= -tol_row))
        return false;
    out.ok = true;
    out.p = p;
    out.set = set;
    out.lambda.fill(0);
    for (int j = 0; j < k; ++j) out.lambda[static_cast<std::size_t>(idx[j])] = std::max(lam[j], 0.0);
    return true;
  };
  // Every set of at most two rows, nearest to the warm set first.
  constexpr int kSets = 1 + kMaxStepSites + kMaxStepSites * (kMaxStepSites - 1) / 2;
  std::array<std::uint32_t, kSets> sets{};
  int count = 0;
  sets[static_cast<std::size_t>(count++)] = 0;
  for (int i = 0; i < m; ++i) {
    sets[static_cast<std::size_t>(count++)] = 1u << i;
    for (int j = i + 1; j < m; ++j) sets[static_cast<std::size_t>(count++)] = 1u << i | 1u << j;
  }
  for (int distance = 0; distance <= std::popcount(warm) + 2; ++distance)
    for (int s = 0; s < count; ++s)
      if (std::popcount(sets[static_cast<std::size_t>(s)] ^ warm) == distance && try_set(sets[static_cast<std::size_t>(s)]))
        return out;
  return out;
}

struct Kkt {
  double stationarity = 0, min_gap = 0, active_gap = 0, min_normal = 0, complementarity = 0;
};
Kkt measure(const StepProblem& p, const Point& pt, std::uint32_t set, const std::array<double, kMaxStepSites>& n) {
  Kkt k;
  Vec2 r = pt.u.grad, size = pt.u.size;
  k.min_gap = 0;
  for (int i = 0; i < p.contacts; ++i) {
    const auto& g = pt.gap[static_cast<std::size_t>(i)];
    const double ni = n[static_cast<std::size_t>(i)];
    k.min_gap = std::min(k.min_gap, g.gap);
    if (!(set >> i & 1u)) continue;
    r -= ni * g.grad;
    size += (ni * g.grad).cwiseAbs();
    k.active_gap = std::max(k.active_gap, std::abs(g.gap));
    k.min_normal = std::min(k.min_normal, ni);
    k.complementarity = std::max(k.complementarity, std::abs(ni * g.gap));
  }
  for (int row = 0; row < 2; ++row)
    if (size[row] > 0) k.stationarity = std::max(k.stationarity, std::abs(r[row]) / size[row]);
  return k;
}

// `floor`: the least gap allowed on the inactive sites (−tol.gap·L unless given).
bool kkt_holds(const StepProblem& p, const Kkt& k, const StepTolerances& tol, double floor = 0) {
  const double gap_tol = tol.gap * p.length_scale;
  return k.stationarity <= tol.stationarity && k.min_gap >= std::min(-gap_tol, floor) && k.active_gap <= gap_tol &&
         k.min_normal >= -tol.normal * p.force_scale;
}

// Newton on the KKT equations of the working set (its gaps zero, the
// Lagrangian stationary), in d with the exact Jacobian: unknowns (δx, δθ,
// N_set...), a 4 × 4 system with unused multiplier slots fixed at 0. Runs
// until the scaled residual stops falling (round-off).
struct Polished {
  Point pt;
  std::array<double, kMaxStepSites> normal{};
  int iterations = 0;
};
// The Newton step of polish's KKT system at x (pt its point, n its normals):
// false when the Jacobian is singular.
bool kkt_newton_step(const StepProblem& p, const Point& pt, const std::array<double, kMaxStepSites>& n,
                     const int (&idx)[2], int k, const Eigen::Vector4d& x, Eigen::Vector4d& step) {
  Eigen::Matrix4d jac = Eigen::Matrix4d::Identity();
  Eigen::Vector4d f = Eigen::Vector4d::Zero();
  jac.topLeftCorner<2, 2>() = lagrangian_hessian(p, pt, n);
  f.head<2>() = pt.u.grad;
  for (int j = 0; j < k; ++j) {
    const auto& g = pt.gap[static_cast<std::size_t>(idx[j])];
    jac.block<2, 1>(0, 2 + j) = -g.grad;
    jac.block<1, 2>(2 + j, 0) = g.grad.transpose();
    jac(2 + j, 2 + j) = 0;
    f.head<2>() -= x[2 + j] * g.grad;
    f[2 + j] = g.gap;
  }
  const Eigen::FullPivLU<Eigen::Matrix4d> lu(jac);
  if (lu.rank() < 4) return false;
  step = lu.solve(-f);
  return true;
}

Polished polish(const StepProblem& p, const Vec2& d0, std::uint32_t set, const std::array<double, kMaxStepSites>& n0) {
  int idx[2] = {-1, -1}, k = 0;
  for (int i = 0; i < p.contacts && k < 2; ++i)
    if (set >> i & 1u) idx[k++] = i;
  Polished out;
  out.normal = n0;
  for (int i = 0; i < p.contacts; ++i)
    if (!(set >> i & 1u)) out.normal[static_cast<std::size_t>(i)] = 0;
  Eigen::Vector4d x(d0.x(), d0.y(), k > 0 ? n0[static_cast<std::size_t>(idx[0])] : 0.0,
                    k > 1 ? n0[static_cast<std::size_t>(idx[1])] : 0.0);
  const auto residual = [&](const Eigen::Vector4d& xx, Point& pt) {
    pt = evaluate(p, xx.head<2>());
    Vec2 st = pt.u.grad, size = pt.u.size + Vec2::Constant(1e-300);
    Eigen::Vector4d r = Eigen::Vector4d::Zero();
    for (int j = 0; j < k; ++j) {
      const auto& g = pt.gap[static_cast<std::size_t>(idx[j])];
      st -= xx[2 + j] * g.grad;
      size += (xx[2 + j] * g.grad).cwiseAbs();
      r[2 + j] = g.gap / p.length_scale;
    }
    r[0] = st[0] / size[0];
    r[1] = st[1] / size[1];
    return r;
  };
  Point pt;
  Eigen::Vector4d r = residual(x, pt);
  for (int it = 0; it < 30; ++it) {
    if (!r.allFinite() || r.lpNorm<Eigen::Infinity>() == 0) break;
    std::array<double, kMaxStepSites> n = out.normal;
    for (int j = 0; j < k; ++j) n[static_cast<std::size_t>(idx[j])] = x[2 + j];
    Eigen::Vector4d step;
    if (!kkt_newton_step(p, pt, n, idx, k, x, step)) break;
    double t = 1;
    bool better = false;
    Point trial_pt;
    Eigen::Vector4d trial, rt;
    for (int b = 0; b < 30 && !better; ++b, t *= 0.5) {
      trial = x + t * step;
      rt = residual(trial, trial_pt);
      better = rt.allFinite() && rt.norm() < r.norm();
    }
    if (!better) break;
    x = trial;
    r = rt;
    pt = trial_pt;
    ++out.iterations;
  }
  out.pt = pt;
  for (int j = 0; j < k; ++j) out.normal[static_cast<std::size_t>(idx[j])] = x[2 + j];
  return out;
}

}  // namespace

StepContact step_contact(const Pose& pose, const SiteState& st, ChamferKind kind, double lc, int site) {
  StepContact c;
  c.site = site;
  const Vec2 up(0, lc);  // O − S in P
  if (kind == ChamferKind::MouthEdge) {
    // gap = n_P·(foot − e), e the edge B in P: B = foot − gap·n_P in P.
    c.line = StepContact::Line::OnPegs;
    c.normal = st.n;
    c.point = to_hole_frame(pose, st.p_OC - st.gap * st.n);
    c.offset = st.n.dot(st.p_OC + up);
  } else {
    // Wall or chamfer face: gap = n_H·(corner − B), n_H fixed on the branch.
    c.line = StepContact::Line::OnHoles;
    c.normal = normal_in_hole_frame(pose, st);
    c.point = st.p_OC + up;
    c.offset = c.normal.dot(st.p_H) - st.gap;
  }
  return c;
}

GapDerivatives gap_derivatives(const StepProblem& p, const StepContact& c, const Eigen::Vector2d& d) {
  return gap_at(p, c, d, Turn(p.theta0 + d.y()));
}

namespace {

using Normals = std::array<double, kMaxStepSites>;

// The warm working set: the previous step's active contacts, at most two
// (the two largest normal forces), and their multipliers.
std::uint32_t warm_set(const StepProblem& p, const StepStart& start, Normals& lambda) {
  const int m = p.contacts;
  lambda = {};
  std::uint32_t set = 0;
  for (int i = 0; i < m; ++i)
    if (start.active >> i & 1u) lambda[static_cast<std::size_t>(i)] = std::max(start.normal[static_cast<std::size_t>(i)], 0.0);
  for (int pick = 0; pick < 2; ++pick) {
    int best = -1;
    for (int i = 0; i < m; ++i)
      if ((start.active >> i & 1u) && !(set >> i & 1u) &&
          (best < 0 || lambda[static_cast<std::size_t>(i)] > lambda[static_cast<std::size_t>(best)]))
        best = i;
    if (best >= 0) set |= 1u << best;
  }
  for (int i = 0; i < m; ++i)
    if (!(set >> i & 1u)) lambda[static_cast<std::size_t>(i)] = 0;
  return set;
}

// Newton on the KKT equations of `on` from `from`, checked; on success the
// answer (with F_z from the vertical balance of the normal and frozen
// friction forces) is written to ans.
bool polished_answer(const StepProblem& p, const Vec2& from, std::uint32_t on, const Normals& n0,
                     const StepTolerances& tol, StepAnswer& ans, double floor = 0) {
  Polished pol = polish(p, from, on, n0);
  ans.newton_iterations += pol.iterations;
  const Kkt k = measure(p, pol.pt, on, pol.normal);
  if (!kkt_holds(p, k, tol, floor) || !(std::abs(p.theta0 + pol.pt.d.y()) < 1)) return false;
  ans.ok = true;
  ans.deflection = pol.pt.d;
  ans.active = on;
  ans.normal = pol.normal;
  ans.stationarity = k.stationarity;
  ans.min_gap = k.min_gap;
  ans.active_gap = k.active_gap;
  ans.min_normal = k.min_normal;
  ans.complementarity = k.complementarity;
  const Turn t(p.theta0 + ans.deflection.y());
  double fz = 0;
  for (int i = 0; i < p.contacts; ++i) {
    const StepContact& sc = p.contact[static_cast<std::size_t>(i)];
    const Vec2 n = sc.line == StepContact::Line::OnHoles ? sc.normal : t.r(sc.normal);
    fz -= ans.normal[static_cast<std::size_t>(i)] * n.y();
  }
  for (int j = 0; j < p.frozen; ++j) fz -= p.friction[static_cast<std::size_t>(j)].force.y();
  ans.fz = fz;
  return true;
}

// One SQP iteration's QP in the scaled deflections v: B = Σ·∇²L·Σ made
// positive definite, first by the working rows' augmented-Lagrangian term
// (which leaves the step on them unchanged), then by a shift of the spectrum;
// the rows scaled to unit normals (`norm`: the scale of each).
struct SqpQp {
  Mat2 b;
  Vec2 h;
  std::array<Vec2, kMaxStepSites> a{};
  Normals c{}, norm{};
};
SqpQp sqp_qp(const StepProblem& p, const Point& pt, const Normals& lambda, std::uint32_t set, const Vec2& scale) {
  SqpQp q;
  q.b = scale.asDiagonal() * lagrangian_hessian(p, pt, lambda) * scale.asDiagonal();
  q.h = scale.cwiseProduct(pt.u.grad);
  for (int i = 0; i < p.contacts; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Vec2 ai = scale.cwiseProduct(pt.gap[k].grad);
    q.norm[k] = std::max(ai.norm(), 1e-300);
    q.a[k] = ai / q.norm[k];
    q.c[k] = pt.gap[k].gap / q.norm[k];
  }
  const double floor = 1e-8 * std::max(1.0, q.b.norm());
  if (min_eigenvalue(q.b) < floor) {
    const double rho = 2 * (floor - min_eigenvalue(q.b)) + q.b.norm();
    Mat2 aug = q.b;
    for (int i = 0; i < p.contacts; ++i)
      if (set >> i & 1u) aug += rho * q.a[static_cast<std::size_t>(i)] * q.a[static_cast<std::size_t>(i)].transpose();
    q.b = min_eigenvalue(aug) >= floor ? aug : Mat2(q.b + (floor - min_eigenvalue(q.b)) * Mat2::Identity());
  }
  return q;
}

// The linearised gaps admit no step (a start deep in the holes): the QP with
// every row relaxed by the least shift that admits one (found by bisection;
// the rows are unit distances in v), a restoration step.
QpResult restoration_qp(const SqpQp& q, int m, std::uint32_t set) {
  const auto shifted_by = [&](double shift) {
    Normals c = q.c;
    for (int i = 0; i < m; ++i) c[static_cast<std::size_t>(i)] += shift;
    return c;
  };
  double lo = 0, hi = 0;
  for (int i = 0; i < m; ++i) hi = std::max(hi, -q.c[static_cast<std::size_t>(i)]);
  hi = 1.01 * hi + 1e-300;
  for (int bis = 0; bis < 50 && hi - lo > 1e-9 * hi; ++bis) {
    const double mid = 0.5 * (lo + hi);
    (solve_qp(q.b, q.h, m, q.a, shifted_by(mid), set).ok ? hi : lo) = mid;
  }
  return solve_qp(q.b, q.h, m, q.a, shifted_by(hi), set);
}

// The ℓ1 merit U + ν·Σ max(0, −gap) along the step from pt, backtracking
// (Armijo) from the longest step `t0` that keeps |θ| ≤ 1; false when no step
// descends.
bool merit_line_search(const StepProblem& p, const Point& pt, const Vec2& step_d, double slope_u,
                       double penalty, double t0, Point& trial) {
  const double merit0 = pt.u.value + penalty * violation(p, pt);
  const double slope = slope_u - penalty * violation(p, pt);
  double t = t0;
  for (int bt = 0; bt < 40; ++bt, t *= 0.5) {
    trial = evaluate(p, pt.d + t * step_d);
    const double merit = trial.u.value + penalty * violation(p, trial);
    if (std::isfinite(merit) && merit <= merit0 + 1e-4 * t * std::min(slope, 0.0) + 1e-15 * (std::abs(merit0) + 1))
      return true;
  }
  return false;
}

// The last resort where the SQP stalls: several gaps tight at once to
// round-off, so that the QP's working set no longer moves the point (a
// corner at a chamfer's lower edge, where the wall and the edge on the peg's
// side are nearly the same constraint; a third contact closing at a located
// event). Every working set of at most two of the nearly touching contacts
// (gap ≤ 1e-6·L) is polished from the last point, and the KKT point of least
// energy is the answer. Failing that, three or more contacts whose curves
// leave no pose between them (a peg caught diagonally against a third
// contact: the pegs cannot reach this depth at all) make a `locked` answer:
// the pair's vertex that meets every KKT condition but the third gap, that
// gap short by at most kLockedGap·L.
constexpr double kLockedGap = 1e-4;
bool polish_near_sets(const StepProblem& p, const Point& pt, const Normals& lambda, const StepTolerances& tol,
                      StepAnswer& ans) {
  int near[kMaxStepSites], count = 0;
  for (int i = 0; i < p.contacts; ++i)
    if (pt.gap[static_cast<std::size_t>(i)].gap <= 1e-6 * p.length_scale) near[count++] = i;
  StepAnswer best, locked;
  double least = 0;
  const auto attempt = [&](std::uint32_t set) {
    StepAnswer a;
    if (polished_answer(p, pt.d, set, lambda, tol, a)) {
      const double u = evaluate(p, a.deflection).u.value;
      if (!best.ok || u < least) least = u, best = a;
    } else if (std::popcount(set) == 2 && count >= 3 &&
               polished_answer(p, pt.d, set, lambda, tol, a, -kLockedGap * p.length_scale) &&
               (!locked.ok || a.min_gap > locked.min_gap)) {
      locked = a;
    }
    ans.newton_iterations += a.newton_iterations;
  };
  attempt(0);
  for (int i = 0; i < count; ++i) {
    attempt(1u << near[i]);
    for (int j = i + 1; j < count; ++j) attempt(1u << near[i] | 1u << near[j]);
  }
  if (!best.ok && !locked.ok) return false;
  const int iterations = ans.iterations, newton = ans.newton_iterations;
  ans = best.ok ? best : locked;
  ans.iterations = iterations;
  ans.newton_iterations = newton;
  if (!best.ok) {
    ans.ok = false;
    ans.locked = true;
    ans.failure = "locked";
  }
  return best.ok;
}

}  // namespace

StepAnswer solve_step_problem(const StepProblem& p, const StepStart& start, const StepTolerances& tol) {
  StepAnswer ans;
  const int m = p.contacts;
  const Vec2 scale(1 / std::sqrt(p.kx), 1 / std::sqrt(p.ktheta));  // d = scale ⊙ v
  // |θ0 + δθ| ≤ 1 rad (Ipopt's bound): the steps are cut short of it.
  const auto room = [&](double dth, double step) {
    const double th = p.theta0 + dth, to = th + step;
    if (to > 1) return (1 - th) / step;
    if (to < -1) return (-1 - th) / step;
    return 1.0;
  };
  Normals lambda{};
  std::uint32_t set = warm_set(p, start, lambda);
  Point pt = evaluate(p, start.deflection);
  double penalty = 0;
  std::uint32_t last_set = start.active != 0 ? set : ~0u;  // a warm set confirmed by the first QP is polished
  constexpr int kIterations = 60;
  for (int it = 0; it < kIterations; ++it) {
    ans.iterations = it + 1;
    const SqpQp q = sqp_qp(p, pt, lambda, set, scale);
    QpResult qp = solve_qp(q.b, q.h, m, q.a, q.c, set);
    if (!qp.ok) {
      qp = restoration_qp(q, m, set);
      if (!qp.ok) {
        ans.failure = "no QP step";
        return ans;
      }
      last_set = ~0u;  // a restoration step: no polishing on its set
    }
    Normals lam_qp{};
    for (int i = 0; i < m; ++i)
      lam_qp[static_cast<std::size_t>(i)] = qp.lambda[static_cast<std::size_t>(i)] / q.norm[static_cast<std::size_t>(i)];
    // The working set repeats (or is the warm one): Newton on its KKT
    // equations, checked.
    if ((qp.set == last_set || qp.p.norm() <= 1e-14 * (1 + (pt.d.cwiseQuotient(scale)).norm())) &&
        polished_answer(p, pt.d, qp.set, lam_qp, tol, ans))
      return ans;
    last_set = qp.set;
    // The penalty ν above the multipliers.
    double lam_max = 0;
    for (int i = 0; i < m; ++i) lam_max = std::max(lam_max, lam_qp[static_cast<std::size_t>(i)]);
    penalty = std::max(penalty, 1.5 * lam_max + 1e-12 * p.force_scale);
    const Vec2 step_d = scale.cwiseProduct(qp.p);
    Point trial;
    if (!merit_line_search(p, pt, step_d, q.h.dot(qp.p), penalty, std::min(1.0, room(pt.d.y(), step_d.y())),
                           trial)) {
      // No descent on the merit (its curvature): the QP's set may still be the answer.
      if (polished_answer(p, pt.d, qp.set, lam_qp, tol, ans) || polish_near_sets(p, pt, lam_qp, tol, ans) ||
          ans.locked)
        return ans;
      ans.failure = "no descent";
      return ans;
    }
    pt = trial;
    lambda = lam_qp;
    set = qp.set;
  }
  if (polish_near_sets(p, pt, lambda, tol, ans) || ans.locked) return ans;
  ans.failure = "iteration limit";
  return ans;
}


double reduced_hessian_min(const StepProblem& p, const Eigen::Vector2d& d,
                           const std::array<double, kMaxStepSites>& normal, const StepTolerances& tol) {
  // One pass over the loaded contacts (N_i above the tolerance; the others'
  // multipliers are zero to it): their Hessians into the Lagrangian's, their
  // gradients in v, normalised, spanning the complement of the tangent space
  // (dimension 2, 1 or 0).
  const Turn t(p.theta0 + d.y());
  const Vec2 scale(1 / std::sqrt(p.kx), 1 / std::sqrt(p.ktheta));
  Mat2 h = energy_at(p, d, t).hess;
  Vec2 first = Vec2::Zero();
  for (int i = 0; i < p.contacts; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!(normal[k] > tol.normal * p.force_scale)) continue;
    const GapDerivatives gd = gap_at(p, p.contact[k], d, t);
    h -= normal[k] * gd.hess;
    const Vec2 g = scale.cwiseProduct(gd.grad);
    if (!(g.norm() > 0)) continue;
    if (first.isZero())
      first = g.normalized();
    else if (std::abs(first.x() * g.y() - first.y() * g.x()) > 1e-9 * g.norm())
      return std::numeric_limits<double>::infinity();  // a vertex: no tangent direction
  }
  h = scale.asDiagonal() * h * scale.asDiagonal();
  if (first.isZero()) return min_eigenvalue(h);
  const Vec2 v(-first.y(), first.x());
  return v.dot(h * v);
}

}  // namespace dualpeg
