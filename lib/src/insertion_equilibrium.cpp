// Stage 2 of insertion.hpp (insertion_equilibrium.hpp): Newton on the exact
// equilibrium of an active set, its checks, and the active-set searches.
#include "insertion_equilibrium.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <bit>

namespace dualpeg::insertion {
namespace {

// ---------------------------------------------------------------------------
// Stage 2: Newton on the exact equilibrium of an active set.
// Unknowns u = (δx, δθ, l, N_1..N_k, F_z); rows: balance (3, forces / F, moment
// / (F·r)), gaps (k, / L), axial constraint (1, / L). Sized at most
// 4 + kSites: no heap allocation.
using Unknowns = NewtonVector;
using Jacobian = NewtonMatrix;
class ActiveSetEquations {
 public:
  ActiveSetEquations(const Model& m, SiteSet active, const Kinds& kinds, double z_s)
      : m_(m), active_(active), kinds_(kinds), z_s_(z_s) {
    for (Site s : kAllSites)
      if (active.contains(s)) sites_[count_++] = static_cast<std::size_t>(index(s));
  }
  int size() const { return 4 + static_cast<int>(count_); }
  std::size_t site(int j) const { return sites_[static_cast<std::size_t>(j)]; }

  Unknowns residual(const Unknowns& u) const {
    const Eigen::Vector3d q = m_.pose_of(u.head<2>(), u[2]);
    const int k = static_cast<int>(count_);
    Eigen::Vector3d w = m_.support_wrench(q, u.head<2>(), u[3 + k]);
    Unknowns r(size());
    for (int j = 0; j < k; ++j) {
      const SiteState st = m_.site(q, site(j), kinds_[site(j)]);
      const Eigen::Vector2d n = normal_in_hole_frame(m_.pose(q), st);
      const Eigen::Vector2d f = u[3 + j] * (n + m_.p.friction.mu * friction_direction(n));
      w += contact_wrench(q, st.p_H, f);
      r[3 + j] = st.gap / m_.length_scale;
    }
    r[0] = w[0] / m_.force_scale;
    r[1] = w[1] / m_.force_scale;
    r[2] = w[2] / (m_.force_scale * m_.p.parts.r());
    r[3 + k] = (m_.support_point(q).y() - z_s_) / m_.length_scale;
    return r;
  }

  // Newton with a central-difference Jacobian, run until the residual stops
  // falling (round-off of the actual forces, whatever their size); true when it
  // got there and the scaled residual is small. The last Jacobian (of this
  // solve or, on the same active set and branches, of an earlier one:
  // Model::newton_memo) is kept while its full step at least halves the
  // residual (a warm start is close: each fresh Jacobian costs 2n residuals);
  // when it does not and the residual is already at 1e-14, the solve ends
  // there. Once the residual is small a fresh step that does not lower it is
  // halved 3 times at most (not 30: that stagnation test was half of a
  // warm-started step's cost).
  bool solve(Unknowns& u) const {
    const int n = size();
    Unknowns typical(n);
    typical << m_.length_scale, 1.0, m_.length_scale, Unknowns::Constant(n - 4, m_.force_scale),
        m_.force_scale;
    Unknowns r = residual(u);
    NewtonMemo& memo = m_.newton_memo;
    Eigen::FullPivLU<Jacobian>& lu = memo.lu;
    // lu holds a Jacobian from an earlier iterate of these equations
    bool kept = memo.valid && memo.active == active_.bits && memo.kinds == kinds_ && lu.rows() == n;
    for (int it = 0; it < 40; ++it) {
      if (!r.allFinite()) return false;
      if (r.lpNorm<Eigen::Infinity>() == 0) return true;
      if (kept) {
        const Unknowns trial = u + lu.solve(-r), rt = residual(trial);
        if (rt.allFinite() && rt.norm() <= 0.5 * r.norm()) {
          u = trial;
          r = rt;
          continue;
        }
        if (r.lpNorm<Eigen::Infinity>() <= 1e-14) break;
      }
      Jacobian jac(n, n);
      for (int c = 0; c < n; ++c) {
        const double h = 1e-7 * (std::abs(u[c]) + 1e-3 * typical[c]);
        Unknowns up = u, um = u;
        up[c] += h;
        um[c] -= h;
        jac.col(c) = (residual(up) - residual(um)) / (2 * h);
      }
      lu.compute(jac);
      kept = true;
      memo.valid = lu.rank() == n;
      memo.active = active_.bits;
      memo.kinds = kinds_;
      if (!memo.valid) return false;
      const Unknowns step = lu.solve(-r);
      // Backtrack on the residual norm (the kinematics is nonlinear in θ).
      double t = 1.0;
      Unknowns trial, rt;
      bool better = false;
      const int halvings = r.lpNorm<Eigen::Infinity>() <= 1e-10 ? 3 : 30;
      for (int b = 0; b < halvings && !better; ++b, t *= 0.5) {
        trial = u + t * step;
        rt = residual(trial);
        better = rt.allFinite() && rt.norm() < r.norm();
      }
      if (!better) break;  // stagnation: round-off reached
      u = trial;
      r = rt;
    }
    return r.lpNorm<Eigen::Infinity>() <= 1e-10;
  }

 private:
  const Model& m_;
  SiteSet active_;
  Kinds kinds_;
  double z_s_;
  std::array<std::size_t, kSites> sites_{};
  std::size_t count_ = 0;
};

}  // namespace

Check judge(const Model& m, const Solution& sol, std::size_t* offender) {
  double worst = 0;
  std::size_t who = kSites;
  for (std::size_t i = 0; i < kSites; ++i) {
    if (sol.active.contains(kAllSites[i])) continue;
    const double gap = m.site(sol.q, i, sol.kinds[i]).gap;
    if (gap < m.gap_floor && gap < worst) worst = gap, who = i;
  }
  if (who < kSites) {
    if (offender) *offender = who;
    return Check::Penetration;
  }
  for (std::size_t i = 0; i < kSites; ++i)
    if (sol.active.contains(kAllSites[i]) && sol.normal[i] < worst) worst = sol.normal[i], who = i;
  if (who < kSites) {
    if (offender) *offender = who;
    return Check::NegativeNormal;
  }
  if (!sol.active.empty() && sol.fz < 0) return Check::Pulling;
  return Check::Ok;
}

bool solve_on_branch(const Model& m, SiteSet active, const Kinds& kinds, double z_s, const Solution& start,
                     Solution& out, int& newton_solves) {
  if (active.empty()) {
    out = Solution{};
    out.q = m.rest(z_s);
    out.kinds = m.kinds_at(out.q);
    return true;
  }
  ActiveSetEquations eq(m, active, kinds, z_s);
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

Check solve_active_set(const Model& m, SiteSet active, Kinds kinds, double z_s, Solution start,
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

ActiveSetSearch search_active_set(const Model& m, SiteSet set, Solution guess, double z_s,
                                  std::vector<SiteSet>& visited, int& newton_solves) {
  ActiveSetSearch out;
  for (int it = 0; it < 16; ++it) {
    if (std::find(visited.begin(), visited.end(), set) != visited.end()) break;
    visited.push_back(set);
    std::size_t who = kSites;
    out.set = set;
    out.last = solve_active_set(m, set, guess.kinds, z_s, guess, out.sol, newton_solves, &who);
    if (out.last == Check::Penetration) {
      set.insert(kAllSites[who]);
      out.added.insert(kAllSites[who]);
      guess.q = out.sol.q;
      guess.deflection = out.sol.deflection;
    } else if (out.last == Check::NegativeNormal) {
      set.erase(kAllSites[who]);
    } else {
      break;
    }
  }
  return out;
}

SubsetSearch search_subsets(const Model& m, SiteSet candidates, SiteSet reference, const Solution& guess,
                            double z_s, const std::vector<SiteSet>& visited, int& newton_solves) {
  std::vector<std::uint8_t> subsets;
  for (unsigned b = 0; b < 256; ++b)
    if ((b & ~candidates.bits) == 0) subsets.push_back(static_cast<std::uint8_t>(b));
  std::stable_sort(subsets.begin(), subsets.end(), [&](std::uint8_t a, std::uint8_t b) {
    return std::popcount(static_cast<unsigned>(a ^ reference.bits)) <
           std::popcount(static_cast<unsigned>(b ^ reference.bits));
  });
  SubsetSearch out;
  for (auto b : subsets) {
    const SiteSet cand{b};
    if (std::find(visited.begin(), visited.end(), cand) != visited.end()) continue;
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

Eigen::Vector3d project_onto_contacts(const Model& m, SiteSet touching, const Kinds& kinds,
                                      double z_s, Eigen::Vector3d q) {
  const auto constraints = [&](const Eigen::Vector3d& qq) {
    Eigen::VectorXd c(1 + touching.size());
    int j = 0;
    for (std::size_t i = 0; i < kSites; ++i)
      if (touching.contains(kAllSites[i])) c[j++] = m.site(qq, i, kinds[i]).gap / m.length_scale;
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
