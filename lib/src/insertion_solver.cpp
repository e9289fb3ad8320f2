// The quasi-static insertion of insertion.hpp: stage 1 (the active-set SQP of
// insertion_step.hpp, or Ipopt) names the active set, Newton solves the exact
// frictional equilibrium on it, every step is checked.
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numbers>
#include <optional>

#include "dualpeg/cancel.hpp"
#include "dualpeg/contacts.hpp"
#include "dualpeg/errors.hpp"
#include "dualpeg/insertion.hpp"
#include "dualpeg/insertion_step.hpp"
#include "dualpeg/parse.hpp"
#include "dualpeg/wedging.hpp"
#include "ipopt_lock.hpp"

namespace dualpeg {
namespace {

using Kinds = std::array<ChamferKind, 8>;
constexpr std::size_t kSites = 8;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The problem's fixed numbers and the pieces of the model every stage shares.
struct Model {
  const InsertionProblem& p;
  double length_scale;  // Sh + R1 + R2: the parts' extent
  double force_scale;   // typical support force: normalises the residual rows
  double gap_floor;     // −2.5e-14·length_scale (−1e-12 for parts 40 units across):
                        // the most negative gap a check accepts

  explicit Model(const InsertionProblem& pr) : p(pr) {
    length_scale = pr.g.sh + pr.holes.R1 + pr.holes.R2;
    const double room = std::max({std::abs(pr.error.eps0), pr.chamfer.width,
                                  clearance_left(pr.g, pr.holes), 1e-3 * length_scale});
    force_scale = pr.compliance.kx * room +
                  pr.compliance.ktheta * std::max(std::abs(pr.error.theta0), 1e-3) / pr.g.r();
    gap_floor = -2.5e-14 * length_scale;
  }

  Pose pose(const Eigen::Vector3d& q) const { return {q[0], q[2], q[1]}; }  // q = (x0, θ, l)

  Kinds kinds_at(const Eigen::Vector3d& q) const {
    Kinds k{};
    for (Site s : kAllSites)
      k[static_cast<std::size_t>(index(s))] = natural_kind(p.g, p.holes, p.chamfer, pose(q), s);
    return k;
  }
  SiteState site(const Eigen::Vector3d& q, std::size_t i, ChamferKind kind) const {
    return chamfered_site_state(p.g, p.holes, p.chamfer, pose(q), kAllSites[i], kind);
  }

  // Support point S in H and the spring forces on the pegs.
  Eigen::Vector2d support_point(const Eigen::Vector3d& q) const {
    return {q[0] - p.compliance.lc * std::sin(q[1]), q[2] - p.compliance.lc * std::cos(q[1])};
  }
  // The springs' deflections (δx, δθ) = (S_x − ε0, θ − θ0) of a pose, and the
  // pose of deflections at depth l. Newton works in deflections: a stiff
  // spring times a deflection formed as a difference of poses would lose the
  // balance to round-off (Kθ = 1e9 and θ ≈ θ0 to 1e-16 of θ).
  Eigen::Vector2d deflection_of(const Eigen::Vector3d& q) const {
    return {support_point(q).x() - p.error.eps0, q[1] - p.error.theta0};
  }
  Eigen::Vector3d pose_of(const Eigen::Vector2d& dfl, double l) const {
    const double th = p.error.theta0 + dfl[1];
    return {p.error.eps0 + dfl[0] + p.compliance.lc * std::sin(th), th, l};
  }
  // The support wrench at O in H axes, (Fx, Fz, M): the lateral spring force and
  // the axial reaction fz applied at S, plus the angular spring's moment.
  Eigen::Vector3d support_wrench(const Eigen::Vector3d& q, const Eigen::Vector2d& dfl,
                                 double fz) const {
    const Eigen::Vector2d d = support_point(q) - Eigen::Vector2d(q[0], q[2]);
    const double fx = -p.compliance.kx * dfl[0];
    return {fx, fz, -p.compliance.ktheta * dfl[1] + d.y() * fx - d.x() * fz};  // M = p_z·F_x − p_x·F_z
  }
  // The rest pose for a support depth z_S (no contact).
  Eigen::Vector3d rest(double z_s) const {
    const double th = p.error.theta0, lc = p.compliance.lc;
    return {p.error.eps0 + lc * std::sin(th), th, z_s + lc * std::cos(th)};
  }
};

// Friction direction: ⊥ n, pointing up (−z in H): opposes insertion.
Eigen::Vector2d friction_direction(const Eigen::Vector2d& n_H) {
  Eigen::Vector2d t(-n_H.y(), n_H.x());
  return t.y() < 0 ? t : Eigen::Vector2d(-t);
}

// A contact's force on the pegs and its moment about O = (x0, l).
Eigen::Vector3d contact_wrench(const Eigen::Vector3d& q, const Eigen::Vector2d& p_H,
                               const Eigen::Vector2d& f) {
  const Eigen::Vector2d d = p_H - Eigen::Vector2d(q[0], q[2]);
  return {f.x(), f.y(), d.y() * f.x() - d.x() * f.y()};
}

// A candidate equilibrium.
struct Solution {
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
  Eigen::Vector2d deflection = Eigen::Vector2d::Zero();  // (δx, δθ): Model::deflection_of(q)
  std::array<double, kSites> normal{};  // 0 for inactive sites
  double fz = 0;
  SiteSet active;
  Kinds kinds{};
};

// ---------------------------------------------------------------------------
// Stage 2: Newton on the exact equilibrium of an active set.
// Unknowns u = (δx, δθ, l, N_1..N_k, F_z); rows: balance (3, forces / F, moment
// / (F·r)), gaps (k, / L), axial constraint (1, / L).
class ActiveSetEquations {
 public:
  ActiveSetEquations(const Model& m, SiteSet active, const Kinds& kinds, double z_s)
      : m_(m), kinds_(kinds), z_s_(z_s) {
    for (Site s : kAllSites)
      if (active.contains(s)) sites_.push_back(static_cast<std::size_t>(index(s)));
  }
  int size() const { return 4 + static_cast<int>(sites_.size()); }
  const std::vector<std::size_t>& sites() const { return sites_; }

  Eigen::VectorXd residual(const Eigen::VectorXd& u) const {
    const Eigen::Vector3d q = m_.pose_of(u.head<2>(), u[2]);
    const int k = static_cast<int>(sites_.size());
    Eigen::Vector3d w = m_.support_wrench(q, u.head<2>(), u[3 + k]);
    Eigen::VectorXd r(size());
    for (int j = 0; j < k; ++j) {
      const SiteState st = m_.site(q, sites_[static_cast<std::size_t>(j)],
                                   kinds_[sites_[static_cast<std::size_t>(j)]]);
      const Eigen::Vector2d n = normal_in_hole_frame(m_.pose(q), st);
      const Eigen::Vector2d f = u[3 + j] * (n + m_.p.g.mu * friction_direction(n));
      w += contact_wrench(q, st.p_H, f);
      r[3 + j] = st.gap / m_.length_scale;
    }
    r[0] = w[0] / m_.force_scale;
    r[1] = w[1] / m_.force_scale;
    r[2] = w[2] / (m_.force_scale * m_.p.g.r());
    r[3 + k] = (m_.support_point(q).y() - z_s_) / m_.length_scale;
    return r;
  }

  // Newton with a central-difference Jacobian, run until the residual stops
  // falling (round-off of the actual forces, whatever their size); true when it
  // got there and the scaled residual is small.
  bool solve(Eigen::VectorXd& u) const {
    const int n = size();
    Eigen::VectorXd typical(n);
    typical << m_.length_scale, 1.0, m_.length_scale, Eigen::VectorXd::Constant(n - 4, m_.force_scale),
        m_.force_scale;
    Eigen::VectorXd r = residual(u);
    for (int it = 0; it < 40; ++it) {
      if (!r.allFinite()) return false;
      if (r.lpNorm<Eigen::Infinity>() == 0) return true;
      Eigen::MatrixXd jac(n, n);
      for (int c = 0; c < n; ++c) {
        const double h = 1e-7 * (std::abs(u[c]) + 1e-3 * typical[c]);
        Eigen::VectorXd up = u, um = u;
        up[c] += h;
        um[c] -= h;
        jac.col(c) = (residual(up) - residual(um)) / (2 * h);
      }
      Eigen::FullPivLU<Eigen::MatrixXd> lu(jac);
      if (lu.rank() < n) return false;
      const Eigen::VectorXd step = lu.solve(-r);
      // Backtrack on the residual norm (the kinematics is nonlinear in θ).
      double t = 1.0;
      Eigen::VectorXd trial, rt;
      bool better = false;
      for (int b = 0; b < 30 && !better; ++b, t *= 0.5) {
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
  Kinds kinds_;
  double z_s_;
  std::vector<std::size_t> sites_;
};

// |Σ wrenches| / Σ |wrench| over the support and the contact forces, moments
// divided by r: the balance check of insertion.hpp.
double relative_balance(const Model& m, const Solution& sol) {
  const double r = m.p.g.r();
  const auto scaled = [r](const Eigen::Vector3d& w) { return Eigen::Vector3d(w[0], w[1], w[2] / r); };
  Eigen::Vector3d sum = scaled(m.support_wrench(sol.q, sol.deflection, sol.fz));
  double size = sum.norm();
  for (std::size_t i = 0; i < kSites; ++i) {
    if (!sol.active.contains(kAllSites[i])) continue;
    const SiteState st = m.site(sol.q, i, sol.kinds[i]);
    const Eigen::Vector2d n = normal_in_hole_frame(m.pose(sol.q), st);
    const Eigen::Vector3d w =
        scaled(contact_wrench(sol.q, st.p_H, sol.normal[i] * (n + m.p.g.mu * friction_direction(n))));
    sum += w;
    size += w.norm();
  }
  return size > 0 ? sum.norm() / size : 0.0;
}

enum class Check { Ok, NotConverged, NegativeNormal, Pulling, Penetration, KindChanged };

// The checks of a solved set: no inactive site penetrates, no normal force is
// negative, the contacts push (F_z ≥ 0).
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

// Solves an active set from a start and checks the result (insertion.hpp).
// `offender`: the most penetrating inactive site, or the most negative normal.
Check solve_active_set(const Model& m, SiteSet active, Kinds kinds, double z_s, Solution start,
                       Solution& out, int& newton_solves, std::size_t* offender = nullptr) {
  if (active.empty()) {
    // No contact: the springs at rest, exactly (Newton would stop at
    // round-off-sized forces, whose relative balance means nothing).
    out = Solution{};
    out.q = m.rest(z_s);
    out.kinds = m.kinds_at(out.q);
    return judge(m, out, offender);
  }
  for (int round = 0; round < 4; ++round) {
    ActiveSetEquations eq(m, active, kinds, z_s);
    const int k = static_cast<int>(eq.sites().size());
    Eigen::VectorXd u(eq.size());
    u.head<2>() = start.deflection;
    u[2] = start.q[2];
    for (int j = 0; j < k; ++j) u[3 + j] = std::max(start.normal[eq.sites()[static_cast<std::size_t>(j)]], 0.0);
    u[3 + k] = start.fz;
    ++newton_solves;
    if (!eq.solve(u)) return Check::NotConverged;
    out = Solution{};
    out.q = m.pose_of(u.head<2>(), u[2]);
    out.deflection = u.head<2>();
    out.active = active;
    out.kinds = kinds;
    out.fz = u[3 + k];
    for (int j = 0; j < k; ++j) out.normal[eq.sites()[static_cast<std::size_t>(j)]] = u[3 + j];
    if (relative_balance(m, out) > 1e-10) return Check::NotConverged;
    const Kinds now = m.kinds_at(out.q);
    if (now == kinds) return judge(m, out, offender);
    // A corner passed B, or B passed the tip plane: re-solve on the new branch.
    kinds = now;
    start = out;
  }
  return Check::KindChanged;
}

// A primal active-set search: solve `set` from `guess`; on a penetration add
// the most penetrating site (and restart from the penetrating pose), on a
// negative normal force drop that site, until the set is consistent (Ok), its
// contacts would have to pull (Pulling), a set repeats (`visited`) or 16
// rounds pass. Every answer passes solve_active_set's checks.
struct ActiveSetSearch {
  Check last = Check::NotConverged;
  Solution sol;  // of the last set solved
  SiteSet set;   // the last set solved
  SiteSet added; // the sites added for penetrating
};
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

// The subsets of `candidates` not yet `visited`, nearest to `reference` first
// (fewest sites added or dropped), each solved from `guess` until one is
// consistent (found). `pulling`: the first subset whose contacts would have to
// pull, with its pose (where the pegs stick), when one was met.
struct SubsetSearch {
  std::optional<Solution> found;
  std::optional<Solution> pulling;
};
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

// ---------------------------------------------------------------------------
// Stage 1: the energy with the friction work frozen, minimised.
struct FrozenFriction {
  Eigen::Vector2d p_P;  // the material point of the pegs at the contact (P)
  Eigen::Vector2d force;  // μ·N̂·t̂ in H
};
struct FrozenFrictionSet {  // fixed capacity: no allocation a step
  std::array<FrozenFriction, kSites> item{};
  std::size_t size = 0;
};
static_assert(kSites <= static_cast<std::size_t>(kMaxStepSites));

FrozenFrictionSet frozen_friction(const Model& m, const Solution& prev) {
  FrozenFrictionSet out;
  for (std::size_t i = 0; i < kSites; ++i) {
    if (!prev.active.contains(kAllSites[i]) || prev.normal[i] <= 0) continue;
    const SiteState st = m.site(prev.q, i, prev.kinds[i]);
    const Eigen::Vector2d n = normal_in_hole_frame(m.pose(prev.q), st);
    out.item[out.size++] = {st.p_OC, m.p.g.mu * prev.normal[i] * friction_direction(n)};
  }
  return out;
}

// A stage-1 solver: from `start` (the previous step `prev` moved down with
// the support), the minimum on the branches `kinds`; its pose and
// multipliers (the normal forces) in q and normal. False when it fails.
class StageOne {
 public:
  virtual ~StageOne() = default;
  virtual bool solve(const Kinds& kinds, double z_s, const Eigen::Vector3d& start, const Solution& prev) = 0;
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
  std::array<double, kSites> normal{};
  std::string_view failure;  // why the last solve failed, when the solver says
};

class StepNLP : public Ipopt::TNLP {
 public:
  // One object for the whole run, so that Ipopt keeps its algorithm and MUMPS
  // objects between steps (IpoptApplication::ReOptimizeTNLP needs the same
  // TNLP with the same structure): every site has a gap row; an Open site's
  // row is the constant 1 (no contact possible) with a zero Jacobian row.
  explicit StepNLP(const Model& m) : m_(m) {}
  const Model& model() const { return m_; }
  // The step to solve: branches, the support depth, the start pose and the
  // friction frozen at the previous step.
  void set_step(const Kinds& kinds, double z_s, const Eigen::Vector3d& start,
                const FrozenFrictionSet& friction) {
    kinds_ = kinds;
    z_s_ = z_s;
    start_ = start;
    friction_ = friction;
    finished = false;
  }
  // Ipopt's variables u are the spring deflections scaled to unit energy,
  //   u0 = √Kx·(S_x − ε0),  u1 = √Kθ·(θ − θ0),  u2 = l,
  // so that the elastic energy is ½(u0² + u1²): well conditioned for any
  // stiffnesses and Lc (in (x0, θ) a large Lc makes a long flat valley).
  Eigen::Vector3d q_of(const double* u) const {
    const double th = m_.p.error.theta0 + u[1] / std::sqrt(m_.p.compliance.ktheta);
    return {m_.p.error.eps0 + u[0] / std::sqrt(m_.p.compliance.kx) + m_.p.compliance.lc * std::sin(th),
            th, u[2]};
  }
  Eigen::Vector3d u_of(const Eigen::Vector3d& qq) const {
    return {std::sqrt(m_.p.compliance.kx) * (m_.support_point(qq).x() - m_.p.error.eps0),
            std::sqrt(m_.p.compliance.ktheta) * (qq[1] - m_.p.error.theta0), qq[2]};
  }
  // Jᵀ·g for J = ∂q/∂u: a gradient in q to one in u.
  Eigen::Vector3d to_u(const Eigen::Vector3d& qq, const Eigen::Vector3d& g_q) const {
    const double a = 1 / std::sqrt(m_.p.compliance.kx), b = 1 / std::sqrt(m_.p.compliance.ktheta);
    return {a * g_q[0], m_.p.compliance.lc * std::cos(qq[1]) * b * g_q[0] + b * g_q[1], g_q[2]};
  }
  Eigen::Vector3d q;                    // the solution
  std::array<double, kSites> normal{};  // −multiplier of each gap row
  bool finished = false;

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& mm, Ipopt::Index& nnz_jac,
                    Ipopt::Index& nnz_h, IndexStyleEnum& style) override {
    n = 3;
    mm = static_cast<Ipopt::Index>(kSites) + 1;
    nnz_jac = 3 * mm;
    nnz_h = 0;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index mm,
                       Ipopt::Number* gl, Ipopt::Number* gu) override {
    for (int i = 0; i < 3; ++i) xl[i] = -1e19, xu[i] = 1e19;
    // |θ| < 1 rad keeps the kinematics away from π/2.
    const double sk = std::sqrt(m_.p.compliance.ktheta);
    xl[1] = sk * (-1.0 - m_.p.error.theta0), xu[1] = sk * (1.0 - m_.p.error.theta0);
    for (Ipopt::Index r = 0; r + 1 < mm; ++r) gl[r] = 0, gu[r] = 1e19;
    gl[mm - 1] = gu[mm - 1] = 0;  // axial: S_z − z_S = 0
    return true;
  }
  bool get_starting_point(Ipopt::Index, bool, Ipopt::Number* x, bool, Ipopt::Number*,
                          Ipopt::Number*, Ipopt::Index, bool, Ipopt::Number*) override {
    const Eigen::Vector3d u = u_of(start_);
    for (int i = 0; i < 3; ++i) x[i] = u[i];
    return true;
  }
  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    const Eigen::Vector3d qq = q_of(x);
    f = 0.5 * (x[0] * x[0] + x[1] * x[1]);
    for (std::size_t j = 0; j < friction_.size; ++j)
      f -= friction_.item[j].force.dot(to_hole_frame(m_.pose(qq), friction_.item[j].p_P));
    f /= energy_scale();
    return true;
  }
  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    const Eigen::Vector3d qq = q_of(x);
    const double c = std::cos(qq[1]), s = std::sin(qq[1]);
    Eigen::Vector3d grad = Eigen::Vector3d::Zero();  // of the friction work, in q
    for (std::size_t j = 0; j < friction_.size; ++j) {
      const FrozenFriction& fr = friction_.item[j];
      // ∂p_H/∂(x0, θ, l) for p_H = (x0 + c·px + s·pz, l − s·px + c·pz).
      const Eigen::Vector2d dth_p(-s * fr.p_P.x() + c * fr.p_P.y(), -c * fr.p_P.x() - s * fr.p_P.y());
      grad -= Eigen::Vector3d(fr.force.x(), fr.force.dot(dth_p), fr.force.y());
    }
    const Eigen::Vector3d gu = to_u(qq, grad) + Eigen::Vector3d(x[0], x[1], 0);
    for (int i = 0; i < 3; ++i) g[i] = gu[i] / energy_scale();
    return true;
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index mm, Ipopt::Number* g) override {
    const Eigen::Vector3d qq = q_of(x);
    for (std::size_t i = 0; i < kSites; ++i)
      g[i] = kinds_[i] == ChamferKind::Open ? 1.0 : m_.site(qq, i, kinds_[i]).gap / m_.length_scale;
    g[mm - 1] = (m_.support_point(qq).y() - z_s_) / m_.length_scale;
    return true;
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index mm, Ipopt::Index,
                  Ipopt::Index* row, Ipopt::Index* col, Ipopt::Number* v) override {
    if (!v) {
      for (Ipopt::Index r = 0; r < mm; ++r)
        for (int c = 0; c < 3; ++c) row[3 * r + c] = r, col[3 * r + c] = c;
      return true;
    }
    const Eigen::Vector3d qq = q_of(x);
    for (std::size_t i = 0; i < kSites; ++i) {
      const Eigen::Vector3d gr = to_u(qq, gap_gradient(qq, i));  // zero for Open
      for (int c = 0; c < 3; ++c) v[3 * i + static_cast<std::size_t>(c)] = gr[c] / m_.length_scale;
    }
    // S_z = l − Lc·cos θ.
    const Eigen::Vector3d ga = to_u(qq, {0.0, m_.p.compliance.lc * std::sin(qq[1]), 1.0});
    const std::size_t a = 3 * kSites;
    for (std::size_t c = 0; c < 3; ++c) v[a + c] = ga[static_cast<Eigen::Index>(c)] / m_.length_scale;
    (void)mm;
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index, const Ipopt::Number* x,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index,
                         const Ipopt::Number*, const Ipopt::Number* lambda, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    q = q_of(x);
    normal.fill(0);
    // Ipopt's Lagrangian is f + λᵀg: an active lower bound has λ ≤ 0. Undo the
    // scaling: the gap row is gap/L, the objective U/E.
    for (std::size_t i = 0; i < kSites; ++i)
      normal[i] = kinds_[i] == ChamferKind::Open ? 0.0 : -lambda[i] * energy_scale() / m_.length_scale;
    finished = true;
  }

 private:
  double energy_scale() const { return m_.force_scale * m_.length_scale; }
  // Exact gradient of a site's gap in (x0, θ, l) on its branch (chamfer.hpp).
  Eigen::Vector3d gap_gradient(const Eigen::Vector3d& qq, std::size_t i) const {
    const double c = std::cos(qq[1]), s = std::sin(qq[1]);
    const SiteState st = m_.site(qq, i, kinds_[i]);
    const Eigen::Vector2d n = normal_in_hole_frame(m_.pose(qq), st);
    switch (kinds_[i]) {
      case ChamferKind::Wall:
      case ChamferKind::ChamferFace: {
        // gap = n_H·(c_H − B) with n_H fixed (horizontal on the wall):
        // ∂c_H/∂θ = (−s·xs, −c·xs) for the corner (xs, 0).
        const double xs = st.p_OC.x();
        return {n.x(), n.dot(Eigen::Vector2d(-s * xs, -c * xs)), n.y()};
      }
      case ChamferKind::MouthEdge: {
        // gap = σ·(e_x − xs), e = R(θ)ᵀ·(B − O); n_P = (−σ, 0).
        const double sigma = -st.n.x();
        const Eigen::Vector2d e = to_peg_frame(m_.pose(qq), st.p_H);  // (xs, e_y): the edge in P
        const double ey = e.y();
        return {-sigma * c, -sigma * ey, sigma * s};
      }
      case ChamferKind::Open: break;
    }
    return Eigen::Vector3d::Zero();
  }

  const Model& m_;
  Kinds kinds_{};
  double z_s_ = 0;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();
  FrozenFrictionSet friction_;
};

class IpoptStage final : public StageOne {
 public:
  IpoptStage(const Model& m, int max_iterations, InsertionStats& stats)
      : nlp_(new StepNLP(m)), stats_(stats) {
    const auto t0 = std::chrono::steady_clock::now();
    app_ = IpoptApplicationFactory();
    auto o = app_->Options();
    o->SetStringValue("sb", "yes");
    o->SetIntegerValue("print_level", 0);
    o->SetStringValue("hessian_approximation", "limited-memory");
    o->SetNumericValue("tol", 1e-8);  // Ipopt names the active set; Newton polishes
    // Adaptive barrier with Mehrotra's probing oracle: one extra back-solve an
    // iteration where the default quality-function oracle's golden-section
    // search makes several. On this 3-variable problem half of Ipopt's time is
    // fixed cost per MUMPS call (MUMPS 5.5's save/restore bookkeeping) and
    // Ipopt 3.11's timers (getrusage), not arithmetic (perf), so fewer calls
    // is what counts: 13 ms a solve against 20 (100 steps, Ipopt at each).
    o->SetStringValue("mu_strategy", "adaptive");
    o->SetStringValue("mu_oracle", "probing");
    o->SetNumericValue("bound_relax_factor", 0.0);
    o->SetStringValue("honor_original_bounds", "yes");
    o->SetIntegerValue("max_iter", max_iterations);
    if (app_->Initialize("") != Ipopt::Solve_Succeeded)
      throw SolverError("Ipopt could not be initialised");
    stats_.setup_seconds += seconds_since(t0);
  }
  // Solves one step (StepNLP::set_step). The first solve builds Ipopt's
  // algorithm objects, the later ones reuse them (ReOptimizeTNLP: same TNLP,
  // same structure).
  bool solve(const Kinds& kinds, double z_s, const Eigen::Vector3d& start, const Solution& prev) override {
    nlp_->set_step(kinds, z_s, start, frozen_friction(nlp_->model(), prev));
    const auto t0 = std::chrono::steady_clock::now();
    const auto status = stats_.ipopt_solves == 0 ? app_->OptimizeTNLP(nlp_) : app_->ReOptimizeTNLP(nlp_);
    stats_.ipopt_seconds += seconds_since(t0);
    ++stats_.ipopt_solves;
    ++stats_.stage1_solves;
    if (auto st = app_->Statistics(); IsValid(st)) stats_.ipopt_iterations += st->IterationCount();
    q = nlp_->q;
    normal = nlp_->normal;
    return nlp_->finished && (status == Ipopt::Solve_Succeeded ||
                              status == Ipopt::Solved_To_Acceptable_Level);
  }

 private:
  LockedIpopt app_;  // ipopt_lock.hpp: one solve at a time
  Ipopt::SmartPtr<StepNLP> nlp_;
  InsertionStats& stats_;
};

// The same minimum by the active-set SQP of insertion_step.hpp (l eliminated:
// the axial constraint is linear in l), warm-started from the previous step's
// active set and normal forces.
class ActiveSetStage final : public StageOne {
 public:
  ActiveSetStage(const Model& m, InsertionStats& stats) : m_(m), stats_(stats) {}
  bool solve(const Kinds& kinds, double z_s, const Eigen::Vector3d& start, const Solution& prev) override {
    const InsertionProblem& p = m_.p;
    const double lc = p.compliance.lc;
    StepProblem sp;
    sp.kx = p.compliance.kx;
    sp.ktheta = p.compliance.ktheta;
    sp.eps0 = p.error.eps0;
    sp.theta0 = p.error.theta0;
    sp.z_s = z_s;
    sp.length_scale = m_.length_scale + lc;
    sp.force_scale = m_.force_scale;
    StepStart s0;
    s0.deflection = m_.deflection_of(start);
    const Pose pose = m_.pose(start);
    for (std::size_t i = 0; i < kSites; ++i) {
      if (kinds[i] == ChamferKind::Open) continue;
      const auto k = static_cast<std::size_t>(sp.contacts++);
      sp.contact[k] = step_contact(pose, m_.site(start, i, kinds[i]), kinds[i], lc, static_cast<int>(i));
      if (prev.active.contains(kAllSites[i])) {
        s0.active |= 1u << k;
        s0.normal[k] = prev.normal[i];
      }
    }
    const FrozenFrictionSet fr = frozen_friction(m_, prev);
    for (std::size_t j = 0; j < fr.size; ++j)
      sp.friction[static_cast<std::size_t>(sp.frozen++)] = {fr.item[j].p_P + Eigen::Vector2d(0, lc), fr.item[j].force};
    StepAnswer a = solve_step_problem(sp, s0);
    // A start deep in the holes can leave the SQP at a local minimum of the
    // violation (a peg caught diagonally, where Ipopt's restoration snaps the
    // pegs upright): then from the springs at rest, then the depth followed
    // from the previous step's pose in sub-steps, each warm-started.
    if (!a.ok) a = solve_step_problem(sp, StepStart{});
    const double z_prev = m_.support_point(prev.q).y();
    for (int subs = 8; !a.ok && subs <= 64 && z_prev != z_s; subs *= 8) {
      StepStart s = s0;
      for (int k = 1; k <= subs; ++k) {
        sp.z_s = z_prev + (z_s - z_prev) * k / subs;
        a = solve_step_problem(sp, s);
        if (!a.ok) break;
        s.deflection = a.deflection;
        s.active = a.active;
        s.normal = a.normal;
      }
    }
    ++stats_.stage1_solves;
    stats_.sqp_iterations += a.iterations;
    failure = a.failure;
    if (!a.ok) return false;
    const double th = p.error.theta0 + a.deflection.y();
    q = m_.pose_of(a.deflection, z_s + lc * std::cos(th));
    normal.fill(0);
    for (int k = 0; k < sp.contacts; ++k)
      normal[static_cast<std::size_t>(sp.contact[static_cast<std::size_t>(k)].site)] = a.normal[static_cast<std::size_t>(k)];
    return true;
  }

 private:
  const Model& m_;
  InsertionStats& stats_;
};

// ---------------------------------------------------------------------------
// The step outcome.
struct StepResult {
  bool sliding = false;
  Solution sol;     // sliding: the checked equilibrium; not sliding: the stuck pose
  SiteSet touching; // not sliding: the contacts that hold
  bool stage1 = false;
  bool ipopt = false;
};

// The pose nearest q (least-norm Gauss–Newton steps) on which the touching
// sites' gaps and the axial constraint are zero: where Ipopt's approximate pose
// of a stuck step (gaps met to its tolerance only) puts the pegs exactly.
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

// The continuation without Ipopt: the free pose while nothing touches, else
// the previous active set and (when it no longer holds) the primal search
// from it. When that does not end on a checked equilibrium the step is
// halved (at most `halvings` times, the intermediate poses not recorded);
// nullopt sends the step to Ipopt.
std::optional<Solution> continue_without_ipopt(const Model& m, double z_s, const Solution& prev,
                                               InsertionStats& stats, int halvings) {
  if (prev.active.empty()) {
    Solution free;
    free.q = m.rest(z_s);
    free.kinds = m.kinds_at(free.q);
    bool clear = true;
    for (std::size_t i = 0; i < kSites; ++i)
      clear = clear && m.site(free.q, i, free.kinds[i]).gap >= m.gap_floor;
    if (clear) return free;
  }
  const double z_prev = m.support_point(prev.q).y();
  Solution guess = prev;
  guess.q[2] += z_s - z_prev;  // move down with the support
  guess.kinds = m.kinds_at(guess.q);
  std::vector<SiteSet> visited;
  const ActiveSetSearch search = search_active_set(m, prev.active, guess, z_s, visited, stats.newton_solves);
  if (search.last == Check::Ok) {
    if (visited.size() > 1) ++stats.searched_steps;
    return search.sol;
  }
  if (halvings == 0) return std::nullopt;
  const auto mid = continue_without_ipopt(m, 0.5 * (z_prev + z_s), prev, stats, halvings - 1);
  if (!mid) return std::nullopt;
  ++stats.halved_steps;
  return continue_without_ipopt(m, z_s, *mid, stats, halvings - 1);
}

StepResult solve_step(const Model& m, double z_s, const Solution& prev, StageOne& stage1,
                      const InsertionOptions& opt, InsertionStats& stats) {
  StepResult res;
  Solution start = prev;
  start.q[2] += z_s - m.support_point(prev.q).y();  // move down with the support
  if (!opt.always_stage1) {
    if (auto sol = continue_without_ipopt(m, z_s, prev, stats, 3)) {
      res.sliding = true;
      res.sol = *sol;
      return res;
    }
  }
  // Stage 1.
  res.stage1 = true;
  res.ipopt = opt.solver == StepSolver::Ipopt;
  // Stage 1 measures each gap on the branch of its start pose; when its answer
  // lies on other branches (a corner passed a chamfer's lower edge within the
  // step), it is solved again from that answer on the answer's branches.
  Kinds kinds = m.kinds_at(start.q);
  Eigen::Vector3d from = start.q;
  const StageOne& nlp = stage1;
  for (int round = 0; round < 4; ++round) {
    if (!stage1.solve(kinds, z_s, from, prev))
      throw SolverError(fmt::format("{} did not converge at depth {:.6g}{}",
                                    res.ipopt ? "Ipopt" : "the active-set step solver", start.q[2],
                                    stage1.failure.empty() ? "" : fmt::format(" ({})", stage1.failure)));
    const Kinds now = m.kinds_at(nlp.q);
    if (now == kinds) break;
    kinds = now;
    from = nlp.q;
  }
  Solution guess = start;
  guess.q = nlp.q;
  guess.deflection = m.deflection_of(nlp.q);
  guess.kinds = m.kinds_at(nlp.q);
  SiteSet named, near;
  for (std::size_t i = 0; i < kSites; ++i) {
    const double gap = m.site(nlp.q, i, guess.kinds[i]).gap;
    if (gap <= 1e-6 * m.length_scale && nlp.normal[i] > 1e-9 * m.force_scale)
      named.insert(kAllSites[i]);
    if (gap <= 1e-4 * m.length_scale) near.insert(kAllSites[i]);
    guess.normal[i] = std::max(nlp.normal[i], prev.normal[i]);
  }
  guess.fz = std::max(prev.fz, 0.0);
  // The primal active-set search from Ipopt's set.
  std::vector<SiteSet> visited;
  const ActiveSetSearch search = search_active_set(m, named, guess, z_s, visited, stats.newton_solves);
  if (search.last == Check::Ok) {
    res.sliding = true;
    res.sol = search.sol;
    return res;
  }
  near.bits = static_cast<std::uint8_t>(near.bits | search.added.bits);
  bool stuck_pose_found = false;
  if (search.last == Check::Pulling) {
    res.sol = search.sol;  // the pose the touching contacts fix: where the pegs stick
    stuck_pose_found = true;
    named = search.set;
  }
  // Then every subset of the near sites, by how much it differs from Ipopt's.
  const SubsetSearch sub = search_subsets(m, near, named, guess, z_s, visited, stats.newton_solves);
  if (sub.found) {
    res.sliding = true;
    res.sol = *sub.found;
    return res;
  }
  if (!stuck_pose_found && sub.pulling) {
    res.sol = *sub.pulling;
    stuck_pose_found = true;
    named = sub.pulling->active;
  }
  res.touching = named.empty() ? near : named;
  if (res.touching.empty())
    throw SolverError(fmt::format(
        "no checked equilibrium at depth {:.6g}: Ipopt's pose touches nothing but the free pose "
        "penetrates", guess.q[2]));
  if (!stuck_pose_found) {
    res.sol = guess;
    res.sol.q = project_onto_contacts(m, res.touching, guess.kinds, z_s, guess.q);
    if (!res.sol.q.allFinite())
      throw SolverError(fmt::format(
          "no checked equilibrium at depth {:.6g}: the stuck pose on {} could not be found",
          guess.q[2], site_names(res.touching)));
    res.sol.deflection = m.deflection_of(res.sol.q);
  }
  // A mouth site whose edge B is below the peg's tip at the stuck pose (Open:
  // its gap is +∞) touches nothing there; it carries no force and has no normal.
  const Kinds at_stuck = m.kinds_at(res.sol.q);
  for (std::size_t i = 0; i < kSites; ++i)
    if (at_stuck[i] == ChamferKind::Open) res.touching.erase(kAllSites[i]);
  if (res.touching.empty())
    throw SolverError(fmt::format("no checked equilibrium at depth {:.6g}: the stuck pose touches nothing",
                                  res.sol.q[2]));
  res.sol.active = res.touching;
  return res;
}

std::string step_label(const InsertionStep& s) {
  if (s.active.empty()) return "free";
  if (s.on_chamfer) return "chamfer crossing";
  if (s.state.mode) return std::string(mode_name(*s.state.mode));
  return s.state.name;
}

// The slide region of the step's state, for its diagram point: the paper
// mode's region, the one line of a two-site state, or none.
std::optional<Region> state_region(const InsertionStep& s, const InsertionProblem& p) {
  if (s.active.empty() || s.on_chamfer) return std::nullopt;
  Geometry g = p.g;
  g.l = std::max(s.pose.l - p.chamfer.height(), 1e-9 * p.g.sp);
  try {
    if (s.state.mode) return jamming_region(*s.state.mode, g, s.ratios);
    const auto line = state_line(s.state, g);
    if (line) {
      const SlidingLine lines[] = {*line};
      return region_of_lines(lines, 1.0 / g.mu);
    }
    if (s.active.size() == 1) return jamming_region(Mode::OnePoint, g);
  } catch (const InputError&) {
  }
  return std::nullopt;
}

}  // namespace

ForceRatios force_ratios(const InsertionStep& s) {
  ForceRatios kq;
  if (!s.state.mode) return kq;
  const std::vector<Contact> contacts =
      mode_contacts(*s.state.mode, s.pose.theta >= 0 ? Tilt::Plus : Tilt::Minus);
  const auto normal_at = [&s](Site site) {
    for (const SiteForce& f : s.forces)
      if (f.site == site) return f.normal;
    return 0.0;
  };
  for (const Contact& c : contacts) {
    if (c.ratio == Ratio::None) continue;
    const double tied = normal_at(site_of(c));
    const double base = normal_at(site_of(contacts[static_cast<std::size_t>(c.tied_to)]));
    const double ratio = base > 0 ? tied / base : tied > 0 ? std::numeric_limits<double>::infinity() : 1.0;
    (c.ratio == Ratio::K ? kq.k : kq.q) = ratio;
  }
  return kq;
}

std::string_view step_solver_name(StepSolver s) { return s == StepSolver::Ipopt ? "ipopt" : "active-set"; }

StepSolver parse_step_solver(std::string_view name, std::string_view field) {
  if (name == "active-set") return StepSolver::ActiveSet;
  if (name == "ipopt") return StepSolver::Ipopt;
  throw InputError(fmt::format("{} must be active-set or ipopt (got '{}')", field, echo(name)));
}

std::string_view outcome_name(InsertionOutcome o) {
  switch (o) {
    case InsertionOutcome::Inserted: return "inserted";
    case InsertionOutcome::Jammed: return "jammed";
    case InsertionOutcome::Wedged: return "wedged";
  }
  return "?";
}

void validate(const InsertionProblem& p) {
  validate(p.g, p.holes);
  validate(p.g, p.holes, p.chamfer);
  const auto positive = [](double v, const char* field) {
    if (!std::isfinite(v) || !(v > 0))
      throw InputError(fmt::format("{} must be a finite number > 0 (got {})", field, v));
  };
  positive(p.compliance.kx, "compliance: KX (lateral stiffness)");
  positive(p.compliance.ktheta, "compliance: KTHETA (angular stiffness)");
  if (!std::isfinite(p.compliance.lc) || p.compliance.lc < 0)
    throw InputError(fmt::format("compliance: LC (height of the compliance centre above the tips) "
                                 "must be a finite number >= 0 (got {})", p.compliance.lc));
  if (!std::isfinite(p.error.eps0))
    throw InputError(fmt::format("error: EPS0 (lateral error) must be finite (got {})", p.error.eps0));
  if (!std::isfinite(p.error.theta0) || !(std::abs(p.error.theta0) < 0.2))
    throw InputError(fmt::format(
        "error: THETA0 (angular error) must be finite with |THETA0| < 0.2 rad (got {})",
        p.error.theta0));
  positive(p.depth_max, "depth-max");
  if (p.steps <= 0 || p.steps > 1000000)
    throw InputError(fmt::format("steps must be between 1 and 1000000 (got {})", p.steps));
  // The tips' midpoint lands at x = ε0 + Lc·sin θ0; the offsets that fit
  // untilted are [lo, hi] (states.hpp: fit at θ = 0, independent of depth).
  const FitInterval f = fit(p.g, p.holes, 1.0, 0.0);
  const double x_land = p.error.eps0 + p.compliance.lc * std::sin(p.error.theta0);
  const double clearance = x_land >= 0 ? f.hi : -f.lo;
  if (std::abs(x_land) > clearance + p.chamfer.width)
    throw InputError(fmt::format(
        "does not enter: lateral error {:.6g} > chamfer {:.6g} + clearance {:.6g} (--error EPS0)",
        std::abs(x_land), p.chamfer.width, clearance));
  if (p.chamfer.width == 0) {
    const double start = std::sin(std::abs(p.error.theta0)) * (p.g.sp / 2 + std::max(p.g.r1, p.g.r2));
    if (!(p.depth_max > start))
      throw InputError(fmt::format(
          "depth-max {} must exceed the depth {:.6g} at which the tilted tips are below the "
          "sharp mouth edges", p.depth_max, start));
  }
}

InsertionResult insert(const InsertionProblem& p, const InsertionOptions& opt) {
  validate(p);
  const Model m(p);
  InsertionResult out;
  if (opt.ipopt_max_iterations < 0)
    throw InputError(fmt::format("the Ipopt iteration limit must be >= 0 (got {})", opt.ipopt_max_iterations));
  // Stage 1's solver for the run (Ipopt's application is built only when asked for).
  std::optional<IpoptStage> ipopt;
  std::optional<ActiveSetStage> active_set;
  if (opt.solver == StepSolver::Ipopt)
    ipopt.emplace(m, opt.ipopt_max_iterations, out.stats);
  else
    active_set.emplace(m, out.stats);
  StageOne& stage1 = ipopt ? static_cast<StageOne&>(*ipopt) : *active_set;
  // The nominal tip depth of the first record: the top surface with a chamfer,
  // just below the sharp edges without one (tilted tips all in their holes).
  const double start =
      p.chamfer.width > 0
          ? 0.0
          : std::sin(std::abs(p.error.theta0)) * (p.g.sp / 2 + std::max(p.g.r1, p.g.r2)) * (1 + 1e-9) +
                1e-9 * m.length_scale;
  const double lc = p.compliance.lc, th0 = p.error.theta0;
  Solution prev;
  prev.q = m.rest(start - lc * std::cos(th0));
  prev.kinds = m.kinds_at(prev.q);
  double last_fz = 0;
  for (int k = 0; k <= p.steps; ++k) {
    poll_cancel();
    const double nominal = start + (p.depth_max - start) * k / p.steps;
    const double z_s = nominal - lc * std::cos(th0);
    const StepResult sr = solve_step(m, z_s, prev, stage1, opt, out.stats);
    InsertionStep st;
    st.support_depth = nominal;
    st.stage1 = sr.stage1;
    st.ipopt = sr.ipopt;
    st.sliding = sr.sliding;
    st.pose = m.pose(sr.sol.q);
    st.active = sr.sliding ? sr.sol.active : sr.touching;
    st.state = name_state(st.active, st.pose.theta >= 0 ? Tilt::Plus : Tilt::Minus);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double magnitude = 0;
    const double r = p.g.r();
    const auto scaled = [r](const Eigen::Vector3d& w) { return Eigen::Vector3d(w[0], w[1], w[2] / r); };
    const Kinds kinds = m.kinds_at(sr.sol.q);
    for (std::size_t i = 0; i < kSites; ++i) {
      if (!st.active.contains(kAllSites[i])) continue;
      const SiteState ss = m.site(sr.sol.q, i, kinds[i]);
      if (kinds[i] == ChamferKind::ChamferFace) st.on_chamfer = true;
      SiteForce f;
      f.site = kAllSites[i];
      f.kind = kinds[i];
      f.p_H = ss.p_H;
      f.n_H = normal_in_hole_frame(st.pose, ss);
      f.t_H = friction_direction(f.n_H);
      if (sr.sliding) {
        f.normal = sr.sol.normal[i];
        f.tangential = p.g.mu * f.normal;
        const Eigen::Vector3d w = contact_wrench(sr.sol.q, f.p_H, f.normal * f.n_H + f.tangential * f.t_H);
        sum += scaled(w);
        magnitude += scaled(w).norm();
        if (k > 0) {
          const Eigen::Vector2d before = to_hole_frame(m.pose(prev.q), ss.p_OC);
          f.slip = -(f.p_H - before).dot(f.t_H);
          if (prev.active.contains(kAllSites[i]) && f.slip < -1e-12 * m.length_scale)
            ++out.stats.reversed_slips;
        }
      }
      st.forces.push_back(f);
    }
    st.wrench = m.support_wrench(sr.sol.q, sr.sol.deflection, sr.sliding ? sr.sol.fz : last_fz);
    if (sr.sliding) {
      sum += scaled(st.wrench);
      magnitude += scaled(st.wrench).norm();
      st.balance_residual = magnitude > 0 ? sum.norm() / magnitude : 0.0;
    }
    st.min_gap = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < kSites; ++i)
      st.min_gap = std::min(st.min_gap, m.site(sr.sol.q, i, kinds[i]).gap);
    st.label = step_label(st);
    if (sr.sliding)
      st.ratios = force_ratios(st);
    else if (!out.steps.empty() && out.steps.back().state.mode == st.state.mode)
      st.ratios = out.steps.back().ratios;
    if (st.wrench[1] > 0) {
      st.diagram_point = Eigen::Vector2d(st.wrench[0] / st.wrench[1], st.wrench[2] / (r * st.wrench[1]));
      if (const auto region = state_region(st, p)) st.margin = signed_margin(*region, *st.diagram_point);
    }
    out.peak_fz = std::max(out.peak_fz, st.wrench[1]);
    out.steps.push_back(st);
    if (!sr.sliding) {
      // Wedging: can the touching contacts hold a self-balanced force set
      // inside their friction cones (wedging.hpp, exact LP)?
      std::vector<FrictionContact> contacts;
      for (const SiteForce& f : st.forces)
        contacts.push_back({std::string(site_name(f.site)),
                            f.p_H - Eigen::Vector2d(st.pose.x0, st.pose.l), f.n_H, p.g.mu});
      const WedgingResult wr = wedging_test(contacts);
      const bool wedge = wr.possible;
      out.outcome = wedge ? InsertionOutcome::Wedged : InsertionOutcome::Jammed;
      out.reason = fmt::format(
          "{} at depth {:.6g}: no sliding equilibrium with a push on {} ({})",
          wedge ? "wedged" : "jammed", st.pose.l, site_names(st.active),
          wedge ? "the contacts wedge: " + wr.reason
                : std::string("the support wrench is outside the state's slide region"));
      break;
    }
    last_fz = sr.sol.fz;
    prev = sr.sol;
  }
  out.depth = out.steps.back().pose.l;
  for (const InsertionStep& s : out.steps) {
    if (out.phases.empty() || out.phases.back().state != s.label)
      out.phases.push_back({s.label, s.pose.l, s.pose.l});
    else
      out.phases.back().to = s.pose.l;
  }
  return out;
}

}  // namespace dualpeg

