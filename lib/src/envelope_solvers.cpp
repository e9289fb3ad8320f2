// The envelope by optimisation: Ipopt (exact gradient and Hessian of the
// LineModel) and NLopt (SLSQP, CCSAQ or L-BFGS locally, DIRECT-L or MLSL-LDS globally),
// warm-started along X (envelope.hpp).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>
#include <fmt/format.h>
#include <limits>
#include <memory>
#include <nlopt.hpp>

#include "dualpeg/cancel.hpp"
#include "dualpeg/envelope.hpp"
#include "dualpeg/errors.hpp"
#include "ipopt_lock.hpp"

namespace dualpeg {
namespace {

using Vec3 = LineModel::Vec3;

// One objective: minimise sign·Y(X; p) over the free coordinates of p.
struct Objective {
  const LineModel* model = nullptr;
  double X = 0;
  double sign = 1;            // +1: min Y, −1: max Y
  Vec3 base{};                // fixed coordinates (and the layout of p)
  std::array<int, 3> free{};  // indices of the free coordinates
  int n = 0;
  std::array<double, 3> lo{}, hi{};  // bounds of the free coordinates
  long evaluations = 0;

  Vec3 full(const double* x) const {
    Vec3 p = base;
    for (int i = 0; i < n; ++i) p[free[i]] = x[i];
    return p;
  }
  double f(const double* x) {
    ++evaluations;
    return sign * model->value(X, full(x));
  }
  double f(const double* x, double* g) {
    ++evaluations;
    Vec3 grad;
    std::array<Vec3, 3> hess;
    const double y = model->value(X, full(x), grad, hess);
    for (int i = 0; i < n; ++i) g[i] = sign * grad[free[i]];
    return sign * y;
  }
  // f, gradient and the Hessian's lower triangle (row-major: (0,0), (1,0), (1,1), …).
  double f(const double* x, double* g, double* h) {
    ++evaluations;
    Vec3 grad;
    std::array<Vec3, 3> hess;
    const double y = model->value(X, full(x), grad, hess);
    int k = 0;
    for (int i = 0; i < n; ++i) {
      g[i] = sign * grad[free[i]];
      for (int j = 0; j <= i; ++j) h[k++] = sign * hess[free[i]][free[j]];
    }
    return sign * y;
  }
};

struct Point {
  std::array<double, 3> x{};
  double f = std::numeric_limits<double>::infinity();
};

// Snaps coordinates within 1e-7 of a bound onto it when that does not make the
// objective worse (interior-point answers sit a hair inside the bounds).
void snap(Objective& o, Point& pt) {
  for (int i = 0; i < o.n; ++i) {
    const double tol = 1e-7 * std::max(1.0, o.hi[i] - o.lo[i]);
    for (double bound : {o.lo[i], o.hi[i]}) {
      if (pt.x[i] == bound || std::abs(pt.x[i] - bound) > tol) continue;
      Point trial = pt;
      trial.x[i] = bound;
      trial.f = o.f(trial.x.data());
      if (trial.f <= pt.f + 1e-15 * (1 + std::abs(pt.f))) pt = trial;
    }
  }
}

// The first-order optimality check of EnvelopeOptions::kkt_tolerance.
double projected_gradient(Objective& o, const Point& pt, double* gnorm) {
  double g[3];
  o.f(pt.x.data(), g);
  double pg = 0, all = 0;
  for (int i = 0; i < o.n; ++i) {
    all = std::max(all, std::abs(g[i]));
    const bool at_lo = pt.x[i] <= o.lo[i], at_hi = pt.x[i] >= o.hi[i];
    if ((at_lo && g[i] >= 0) || (at_hi && g[i] <= 0)) continue;
    pg = std::max(pg, std::abs(g[i]));
  }
  *gnorm = all;
  return pg;
}

void check_kkt(Objective& o, const Point& pt, const EnvelopeOptions& opt, std::string_view who) {
  double gnorm = 0;
  const double pg = projected_gradient(o, pt, &gnorm);
  if (!(pg <= opt.kkt_tolerance * (1 + gnorm)) || !std::isfinite(pt.f))
    throw SolverError(fmt::format(
        "{} did not converge at X = {}: projected gradient {:.3g} > {:.3g} (objective {})", who,
        o.X, pg, opt.kkt_tolerance * (1 + gnorm), pt.f));
}

// ---------------------------------------------------------------------------
// Ipopt
//
// One Ipopt solve per chunk of X samples: the objective Σ_i sign·Y(X_i; p_i)
// is separable, so its Hessian is block diagonal and the joint optimum is the
// optimum of every sample. Batching pays Ipopt's set-up cost (algorithm
// objects, MUMPS) once per chunk instead of once per X.

class ChunkTNLP : public Ipopt::TNLP {
 public:
  explicit ChunkTNLP(Objective* o) : o_(o) {}
  std::vector<double> xs;      // the chunk's X samples
  std::vector<double> start;   // xs.size() × n
  std::vector<double> result;
  double objective = 0;

  int n() const { return static_cast<int>(xs.size()) * o_->n; }
  bool get_nlp_info(Ipopt::Index& n_, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n_ = n();
    m = 0;
    nnz_jac_g = 0;
    nnz_h_lag = static_cast<int>(xs.size()) * o_->n * (o_->n + 1) / 2;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index,
                       Ipopt::Number*, Ipopt::Number*) override {
    for (std::size_t s = 0; s < xs.size(); ++s)
      for (int i = 0; i < o_->n; ++i) x_l[s * o_->n + i] = o_->lo[i], x_u[s * o_->n + i] = o_->hi[i];
    return true;
  }
  bool get_starting_point(Ipopt::Index n_, bool, Ipopt::Number* x, bool, Ipopt::Number*,
                          Ipopt::Number*, Ipopt::Index, bool, Ipopt::Number*) override {
    std::copy(start.begin(), start.begin() + n_, x);
    return true;
  }
  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    f = 0;
    for (std::size_t s = 0; s < xs.size(); ++s) o_->X = xs[s], f += o_->f(x + s * o_->n);
    return std::isfinite(f);
  }
  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    double f = 0;
    for (std::size_t s = 0; s < xs.size(); ++s)
      o_->X = xs[s], f += o_->f(x + s * o_->n, g + s * o_->n);
    return std::isfinite(f);
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Number*) override {
    return true;
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index,
                  Ipopt::Index*, Ipopt::Index*, Ipopt::Number*) override {
    return true;
  }
  bool eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number obj_factor,
              Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index* iRow,
              Ipopt::Index* jCol, Ipopt::Number* values) override {
    const int nf = o_->n, block = nf * (nf + 1) / 2;
    for (std::size_t s = 0; s < xs.size(); ++s) {
      const int off = static_cast<int>(s) * nf;
      if (values == nullptr) {
        int k = static_cast<int>(s) * block;
        for (int i = 0; i < nf; ++i)
          for (int j = 0; j <= i; ++j) iRow[k] = off + i, jCol[k] = off + j, ++k;
        continue;
      }
      double g[3], h[6];
      o_->X = xs[s];
      o_->f(x + off, g, h);
      for (int k = 0; k < block; ++k) values[s * block + k] = obj_factor * h[k];
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n_, const Ipopt::Number* x,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number obj,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    result.assign(x, x + n_);
    objective = obj;
  }

 private:
  Objective* o_;
};

class IpoptChunks {
 public:
  IpoptChunks(Objective* o, const EnvelopeOptions& opt) : o_(o), opt_(opt) {
    app_ = IpoptApplicationFactory();
    auto options = app_->Options();
    options->SetStringValue("sb", "yes");  // no banner on stdout (keeps --json - clean)
    options->SetIntegerValue("print_level", 0);
    options->SetNumericValue("tol", 1e-12);
    options->SetNumericValue("acceptable_tol", 1e-10);
    // Answers exactly inside the original bounds, started close to the warm start.
    options->SetNumericValue("bound_relax_factor", 0);
    options->SetStringValue("honor_original_bounds", "yes");
    options->SetNumericValue("bound_push", 1e-8);
    options->SetNumericValue("bound_frac", 1e-8);
    options->SetStringValue("mu_strategy", "adaptive");
    options->SetIntegerValue("max_iter", opt.max_iterations);
    // No ipopt.opt from the working directory: the options are ours.
    if (app_->Initialize("") != Ipopt::Solve_Succeeded)
      throw SolverError("Ipopt could not be initialised");
  }
  long iterations = 0;
  int solves = 0;

  // Solves one chunk from the given starts (xs.size() × n); returns the answers.
  std::vector<Point> solve(const std::vector<double>& xs, const std::vector<Point>& starts) {
    Ipopt::SmartPtr<ChunkTNLP> nlp = new ChunkTNLP(o_);
    nlp->xs = xs;
    for (const auto& s : starts) nlp->start.insert(nlp->start.end(), s.x.begin(), s.x.begin() + o_->n);
    const auto status = app_->OptimizeTNLP(nlp);
    ++solves;
    if (auto stats = app_->Statistics(); IsValid(stats)) iterations += stats->IterationCount();
    if (status != Ipopt::Solve_Succeeded && status != Ipopt::Solved_To_Acceptable_Level)
      throw SolverError(fmt::format("Ipopt did not converge on X in [{}, {}] (status {})",
                                    xs.front(), xs.back(), static_cast<int>(status)));
    std::vector<Point> out(xs.size());
    for (std::size_t s = 0; s < xs.size(); ++s) {
      o_->X = xs[s];
      std::copy(nlp->result.begin() + s * o_->n, nlp->result.begin() + (s + 1) * o_->n,
                out[s].x.begin());
      out[s].f = o_->f(out[s].x.data());
      snap(*o_, out[s]);
      check_kkt(*o_, out[s], opt_, "Ipopt");
    }
    return out;
  }

 private:
  Objective* o_;
  EnvelopeOptions opt_;
  LockedIpopt app_;  // ipopt_lock.hpp: one solve at a time
};

// ---------------------------------------------------------------------------
// NLopt

double nlopt_objective(unsigned n, const double* x, double* grad, void* data) {
  auto* o = static_cast<Objective*>(data);
  (void)n;
  return grad ? o->f(x, grad) : o->f(x);
}

nlopt::algorithm local_algorithm(NloptLocalSolver s) {
  switch (s) {
    case NloptLocalSolver::Ccsaq: return nlopt::LD_CCSAQ;
    case NloptLocalSolver::Lbfgs: return nlopt::LD_LBFGS;
    case NloptLocalSolver::Slsqp: break;
  }
  return nlopt::LD_SLSQP;
}

class NloptLocal {
 public:
  NloptLocal(Objective* o, const EnvelopeOptions& opt)
      : o_(o), opt_(opt), slsqp_(local_algorithm(opt.nlopt_local), static_cast<unsigned>(o->n)) {
    configure_local(slsqp_);
  }
  long iterations = 0;
  int solves = 0;

  Point solve(const Point& start) {
    const long before = o_->evaluations;
    Point p = run(slsqp_, start, "NLopt SLSQP");
    iterations += o_->evaluations - before;
    return p;
  }

  // Global stage over the whole box, then SLSQP from its best point.
  Point global(NloptGlobal kind) {
    const unsigned n = static_cast<unsigned>(o_->n);
    const long before = o_->evaluations;
    Point best;
    if (kind == NloptGlobal::DirectL) {
      nlopt::opt g(nlopt::GN_DIRECT_L, n);
      bounds(g);
      g.set_min_objective(nlopt_objective, o_);
      g.set_maxeval(400 * o_->n);
      best = run_global(g);
    } else {
      nlopt::opt g(nlopt::G_MLSL_LDS, n);
      bounds(g);
      g.set_min_objective(nlopt_objective, o_);
      nlopt::opt local(local_algorithm(opt_.nlopt_local), n);
      configure_local(local);
      g.set_local_optimizer(local);
      g.set_maxeval(300 * o_->n);
      best = run_global(g);
    }
    iterations += o_->evaluations - before;
    return solve(best);
  }

 private:
  void bounds(nlopt::opt& a) {
    a.set_lower_bounds(std::vector<double>(o_->lo.begin(), o_->lo.begin() + o_->n));
    a.set_upper_bounds(std::vector<double>(o_->hi.begin(), o_->hi.begin() + o_->n));
  }
  void configure_local(nlopt::opt& a) {
    bounds(a);
    a.set_min_objective(nlopt_objective, o_);
    a.set_ftol_abs(1e-15);
    a.set_xtol_rel(1e-13);
    a.set_maxeval(std::max(1, opt_.max_iterations));  // 0 would mean no limit
  }
  Point run_global(nlopt::opt& g) {
    std::vector<double> x(o_->n);
    for (int i = 0; i < o_->n; ++i) x[i] = 0.5 * (o_->lo[i] + o_->hi[i]);
    double f = 0;
    try {
      g.optimize(x, f);
    } catch (const std::exception& e) {
      throw SolverError(fmt::format("NLopt global stage failed at X = {}: {}", o_->X, e.what()));
    }
    ++solves;
    Point p;
    std::copy(x.begin(), x.end(), p.x.begin());
    p.f = o_->f(p.x.data());
    return p;
  }
  Point run(nlopt::opt& a, const Point& start, std::string_view who) {
    x_.assign(start.x.begin(), start.x.begin() + o_->n);
    for (int i = 0; i < o_->n; ++i) x_[i] = std::clamp(x_[i], o_->lo[i], o_->hi[i]);
    double f = 0;
    ++solves;
    try {
      const nlopt::result r = a.optimize(x_, f);
      if (r == nlopt::MAXEVAL_REACHED || r == nlopt::MAXTIME_REACHED)
        throw SolverError(fmt::format("{} did not converge at X = {}: iteration limit {} reached",
                                      who, o_->X, opt_.max_iterations));
    } catch (const nlopt::roundoff_limited&) {
      // Judged by the optimality check below.
    } catch (const SolverError&) {
      throw;
    } catch (const std::exception& e) {
      throw SolverError(fmt::format("{} failed at X = {}: {}", who, o_->X, e.what()));
    }
    Point p;
    std::copy(x_.begin(), x_.end(), p.x.begin());
    p.f = o_->f(p.x.data());
    snap(*o_, p);
    check_kkt(*o_, p, opt_, who);
    return p;
  }

  Objective* o_;
  EnvelopeOptions opt_;
  nlopt::opt slsqp_;
  std::vector<double> x_;
};

// ---------------------------------------------------------------------------
// The sweep along X for one objective.

Objective make_objective(const EnvelopeProblem& p, Tilt tilt, double sign) {
  Objective o;
  o.model = &p.line(tilt);
  o.sign = sign;
  const auto box = p.share_box();
  for (int i = 0; i < 3; ++i) {
    o.base[i] = box[i].lo;
    if (!box[i].degenerate()) {
      o.free[o.n] = i;
      o.lo[o.n] = box[i].lo;
      o.hi[o.n] = box[i].hi;
      ++o.n;
    }
  }
  return o;
}

std::vector<Point> vertices(const Objective& o) {
  std::vector<Point> v(1u << o.n);
  for (int c = 0; c < (1 << o.n); ++c)
    for (int i = 0; i < o.n; ++i) v[c].x[i] = (c >> i) & 1 ? o.hi[i] : o.lo[i];
  return v;
}

// The box vertex with the least objective at o.X (vertex screening).
Point best_vertex(Objective& o) {
  Point best;
  for (Point v : vertices(o)) {
    v.f = o.f(v.x.data());
    if (v.f < best.f) best = v;
  }
  return best;
}

double distance(const Point& a, const Point& b) {
  double d = 0;
  for (int i = 0; i < 3; ++i) d = std::max(d, std::abs(a.x[i] - b.x[i]));
  return d;
}

struct SweepResult {
  std::vector<Point> points;
  SolverStats stats;
};

// NLopt: the global stage on the first X; then SLSQP from the previous X's
// answer (warm start) and from the best vertex when it differs.
SweepResult nlopt_sweep(Objective& o, const std::vector<double>& xs, const EnvelopeOptions& opt) {
  SweepResult r;
  NloptLocal local(&o, opt);
  std::optional<Point> warm;
  for (double X : xs) {
    poll_cancel();
    o.X = X;
    const Point vertex = best_vertex(o);
    std::vector<Point> candidates;
    if (!warm) {
      candidates.push_back(local.global(opt.nlopt_global));
      candidates.push_back(local.solve(vertex));
    } else {
      candidates.push_back(local.solve(*warm));
      if (distance(*warm, vertex) > 1e-12) candidates.push_back(local.solve(vertex));
    }
    Point best;
    for (const auto& c : candidates)
      if (c.f < best.f) best = c;
    r.points.push_back(best);
    warm = best;
  }
  r.stats.local_solves = local.solves;
  r.stats.iterations = local.iterations;
  return r;
}

// Ipopt: the first X from every vertex and the centre (global stage); then
// chunks of X, each sample started from the better of the previous chunk's
// last answer (warm start) and its best vertex.
SweepResult ipopt_sweep(Objective& o, const std::vector<double>& xs, const EnvelopeOptions& opt) {
  constexpr std::size_t kChunk = 128;
  SweepResult r;
  IpoptChunks ipopt(&o, opt);
  std::vector<Point> starts = vertices(o);
  Point centre;
  for (int i = 0; i < o.n; ++i) centre.x[i] = 0.5 * (o.lo[i] + o.hi[i]);
  starts.push_back(centre);
  const auto first = ipopt.solve(std::vector<double>(starts.size(), xs.front()), starts);
  Point warm = *std::min_element(first.begin(), first.end(),
                                 [](const Point& a, const Point& b) { return a.f < b.f; });
  r.points.push_back(warm);
  for (std::size_t begin = 1; begin < xs.size(); begin += kChunk) {
    const std::size_t end = std::min(xs.size(), begin + kChunk);
    std::vector<double> chunk(xs.begin() + begin, xs.begin() + end);
    std::vector<Point> chunk_starts;
    for (double X : chunk) {
      poll_cancel();
      o.X = X;
      const Point vertex = best_vertex(o);
      Point w = warm;
      w.f = o.f(w.x.data());
      chunk_starts.push_back(vertex.f < w.f ? vertex : w);
    }
    const auto answers = ipopt.solve(chunk, chunk_starts);
    r.points.insert(r.points.end(), answers.begin(), answers.end());
    warm = answers.back();
  }
  r.stats.local_solves = ipopt.solves;
  r.stats.iterations = ipopt.iterations;
  return r;
}

SweepResult run_sweep(const EnvelopeProblem& p, Tilt tilt, double sign,
                      const std::vector<double>& xs, const EnvelopeOptions& opt) {
  Objective o = make_objective(p, tilt, sign);
  SweepResult r;
  if (o.n == 0) {
    for (double X : xs) {
      o.X = X;
      Point pt;
      pt.f = o.f(pt.x.data());
      r.points.push_back(pt);
    }
  } else {
    r = opt.solver == Solver::Ipopt ? ipopt_sweep(o, xs, opt) : nlopt_sweep(o, xs, opt);
  }
  // Values in the caller's sign, arguments in the full layout.
  for (auto& pt : r.points) {
    pt.f *= sign;
    const Vec3 full = o.full(pt.x.data());
    std::copy(full.begin(), full.end(), pt.x.begin());
  }
  r.stats.evaluations = o.evaluations;
  return r;
}

Envelope sweep(const EnvelopeProblem& p, int samples, const EnvelopeOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  Envelope e;
  e.x_limit = p.x_limit();
  const auto xs = p.x_samples(samples);
  const SweepResult results[] = {
      run_sweep(p, Tilt::Plus, +1, xs, opt), run_sweep(p, Tilt::Plus, -1, xs, opt),
      // The "−" line's guard: min when wrenches above it jam, max when below.
      run_sweep(p, Tilt::Minus, p.jam_side(Tilt::Minus) > 0 ? +1 : -1, xs, opt)};
  const auto extremum = [&](const Point& pt) {
    return Extremum{pt.f, p.parameters({pt.x[0], pt.x[1], pt.x[2]})};
  };
  for (std::size_t i = 0; i < xs.size(); ++i)
    e.samples.push_back({xs[i], extremum(results[0].points[i]), extremum(results[1].points[i]),
                         extremum(results[2].points[i])});
  for (const auto& r : results) {
    e.stats.local_solves += r.stats.local_solves;
    e.stats.iterations += r.stats.iterations;
    e.stats.evaluations += r.stats.evaluations;
  }
  e.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return e;
}

}  // namespace

Envelope compute_envelope(const EnvelopeProblem& p, int samples, const EnvelopeOptions& o) {
  if (o.max_iterations < 0)
    throw InputError(fmt::format("max_iterations must be >= 0, got {}", o.max_iterations));
  if (!(o.kkt_tolerance > 0))
    throw InputError(fmt::format("kkt_tolerance must be > 0, got {}", o.kkt_tolerance));
  return sweep(p, samples, o);
}

}  // namespace dualpeg
