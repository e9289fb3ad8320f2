// Stage 1 by Ipopt (insertion_stage1.hpp): the frozen-friction problem as an
// Ipopt TNLP, one application and problem object reused from step to step.
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>

#include <chrono>

#include "dualpeg/errors.hpp"
#include "insertion_stage1.hpp"
#include "ipopt_lock.hpp"

namespace dualpeg::insertion {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Ipopt's variables u are the spring deflections scaled to unit energy,
//   u0 = √Kx·(S_x − ε0),  u1 = √Kθ·(θ − θ0),  u2 = l,
// so that the elastic energy is ½(u0² + u1²): well conditioned for any
// stiffnesses and Lc (in (x0, θ) a large Lc makes a long flat valley).
struct ScaledPose {
  const Model& m;
  Eigen::Vector3d q_of(const double* u) const {
    const RowInsertionProblem& p = m.p;
    const double th = p.error.theta0 + u[1] / std::sqrt(p.compliance.ktheta);
    return {p.error.eps0 + u[0] / std::sqrt(p.compliance.kx) + p.compliance.lc * std::sin(th), th, u[2]};
  }
  Eigen::Vector3d u_of(const Eigen::Vector3d& q) const {
    const RowInsertionProblem& p = m.p;
    return {std::sqrt(p.compliance.kx) * (m.support_point(q).x() - p.error.eps0),
            std::sqrt(p.compliance.ktheta) * (q[1] - p.error.theta0), q[2]};
  }
  // Jᵀ·g for J = ∂q/∂u: a gradient in q to one in u.
  Eigen::Vector3d to_u(const Eigen::Vector3d& q, const Eigen::Vector3d& g_q) const {
    const RowInsertionProblem& p = m.p;
    const double a = 1 / std::sqrt(p.compliance.kx), b = 1 / std::sqrt(p.compliance.ktheta);
    return {a * g_q[0], p.compliance.lc * std::cos(q[1]) * b * g_q[0] + b * g_q[1], g_q[2]};
  }
};

class StepNLP : public Ipopt::TNLP {
 public:
  // One object for the whole run, so that Ipopt keeps its algorithm and MUMPS
  // objects between steps (IpoptApplication::ReOptimizeTNLP needs the same
  // TNLP with the same structure): every site has a gap row; an Open site's
  // row is the constant 1 (no contact possible) with a zero Jacobian row.
  explicit StepNLP(const Model& m) : m_(m), scaled_{m} {}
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
  Eigen::Vector3d q;                    // the solution
  std::array<double, kMaxSites> normal{};  // −multiplier of each gap row
  bool finished = false;

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& mm, Ipopt::Index& nnz_jac,
                    Ipopt::Index& nnz_h, IndexStyleEnum& style) override {
    n = 3;
    mm = static_cast<Ipopt::Index>(m_.n) + 1;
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
    for (std::size_t i = 0; i < m_.n; ++i)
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
    for (std::size_t i = 0; i < m_.n; ++i) {
      const Eigen::Vector3d gr = to_u(qq, m_.gap_gradient(qq, i, kinds_[i]));  // zero for Open
      for (int c = 0; c < 3; ++c) v[3 * i + static_cast<std::size_t>(c)] = gr[c] / m_.length_scale;
    }
    // S_z = l − Lc·cos θ.
    const Eigen::Vector3d ga = to_u(qq, {0.0, m_.p.compliance.lc * std::sin(qq[1]), 1.0});
    const std::size_t a = 3 * m_.n;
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
    for (std::size_t i = 0; i < m_.n; ++i)
      normal[i] = kinds_[i] == ChamferKind::Open ? 0.0 : -lambda[i] * energy_scale() / m_.length_scale;
    finished = true;
  }

 private:
  double energy_scale() const { return m_.force_scale * m_.length_scale; }
  Eigen::Vector3d q_of(const double* u) const { return scaled_.q_of(u); }
  Eigen::Vector3d u_of(const Eigen::Vector3d& qq) const { return scaled_.u_of(qq); }
  Eigen::Vector3d to_u(const Eigen::Vector3d& qq, const Eigen::Vector3d& g) const { return scaled_.to_u(qq, g); }

  const Model& m_;
  ScaledPose scaled_;
  Kinds kinds_{};
  double z_s_ = 0;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();
  FrozenFrictionSet friction_;
};

class IpoptStage final : public StageOne {
 public:
  IpoptStage(const Model& m, int max_iterations, InsertionStats& stats)
      : nlp_(new StepNLP(m)), stats_(stats), max_iterations_(max_iterations) {}

  // Solves one step (StepNLP::set_step). The first solve builds Ipopt's
  // application and algorithm objects (a run whose steps all continue
  // without stage 1 never pays for them: most of `design`'s runs), the later
  // ones reuse them (ReOptimizeTNLP: same TNLP, same structure).
  bool solve(const Kinds& kinds, double z_s, const Eigen::Vector3d& start, const Solution& prev) override {
    if (stats_.ipopt_solves == 0) initialise();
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
  // Throws SolverError when Ipopt cannot be initialised.
  void initialise() {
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
    o->SetIntegerValue("max_iter", max_iterations_);
    if (app_->Initialize("") != Ipopt::Solve_Succeeded)
      throw SolverError("Ipopt could not be initialised");
    stats_.setup_seconds += seconds_since(t0);
  }

  LockedIpopt app_;  // ipopt_lock.hpp: one solve at a time
  Ipopt::SmartPtr<StepNLP> nlp_;
  InsertionStats& stats_;
  int max_iterations_;
};

}  // namespace

std::unique_ptr<StageOne> make_ipopt_stage(const Model& m, int max_iterations, InsertionStats& stats) {
  return std::make_unique<IpoptStage>(m, max_iterations, stats);
}

}  // namespace dualpeg::insertion
