// The compliance design of design.hpp: worst cases over scenario sets of
// insert() runs, searched by NLopt, Ipopt and a grid.
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpTNLP.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <exception>
#include <fmt/format.h>
#include <map>
#include <nlopt.hpp>
#include <numbers>
#include <optional>

#include "dualpeg/design.hpp"
#include "dualpeg/errors.hpp"
#include "dualpeg/parse.hpp"
#include "ipopt_lock.hpp"

namespace dualpeg {
namespace {

// Within the message of an error-box corner that does not enter, the run's
// lateral error is the corner's EPS.
constexpr FieldSpelling kCornerSpelling[] = {{"error.eps0", "EPS"}};

// n evenly spaced values from lo to hi, ends included (one value when lo = hi).
std::vector<double> points(const Range& r, int n) {
  if (r.degenerate() || n < 2) return {r.lo};
  std::vector<double> out;
  for (int i = 0; i < n; ++i) out.push_back(i + 1 == n ? r.hi : r.lo + (r.hi - r.lo) * i / (n - 1));
  return out;
}

std::vector<Scenario> scenarios_on(const DesignProblem& d, int per_axis) {
  std::vector<Scenario> out;
  for (double e : points(d.errors.eps0, per_axis))
    for (double t : points(d.errors.theta0, per_axis))
      for (double mu : points(d.mu, d.mu_points)) out.push_back({e, t, mu});
  return out;
}

// The scaled search coordinates: each free bound mapped to [0, 1], the
// stiffnesses on a log scale.
class ComplianceBox {
 public:
  explicit ComplianceBox(const ComplianceBounds& b) : axes_{{{b.kx, true}, {b.ktheta, true}, {b.lc, false}}} {
    for (std::size_t i = 0; i < 3; ++i)
      if (!axes_[i].range.degenerate()) free_.push_back(i);
  }
  std::size_t dims() const { return free_.size(); }
  Compliance at(const std::vector<double>& t) const {
    std::array<double, 3> v{};
    for (std::size_t i = 0; i < 3; ++i) v[i] = axes_[i].range.lo;
    for (std::size_t j = 0; j < free_.size(); ++j) {
      const Axis& a = axes_[free_[j]];
      const double s = std::clamp(t[j], 0.0, 1.0);
      v[free_[j]] = s == 1.0 ? a.range.hi
                    : a.log ? std::exp(std::log(a.range.lo) + s * (std::log(a.range.hi) - std::log(a.range.lo)))
                            : a.range.lo + s * (a.range.hi - a.range.lo);
    }
    return {v[0], v[1], v[2]};
  }

 private:
  struct Axis {
    Range range;
    bool log;
  };
  std::array<Axis, 3> axes_;
  std::vector<std::size_t> free_;
};

// a is worse than b: the smaller margin, then the larger peak. Margins to
// round-off and peaks within the located peak's accuracy (1e-6 relative,
// docs/insertion.md) tie, and of a tie the scenario met first stays: mirror
// images of a symmetric pair traded places with the solver's round-off.
bool better_worst(const ScenarioResult& a, const ScenarioResult& b) {
  constexpr double kMarginTie = 1e-12, kPeakTie = 1e-6;
  const auto apart = [](double x, double y, double rel) {
    return std::abs(x - y) > rel * std::max({1.0, std::abs(x), std::abs(y)});
  };
  if (apart(a.margin, b.margin, kMarginTie)) return a.margin < b.margin;
  return a.peak_fz - b.peak_fz > kPeakTie * std::max(std::abs(a.peak_fz), std::abs(b.peak_fz));
}

// F and G on the corner set, memoised per scaled point, with the best points
// seen: the least F among the feasible ones and the largest G.
class Evaluator {
 public:
  explicit Evaluator(const DesignProblem& d) : d_(d), box_(d.bounds), corners_(corner_scenarios(d)) {}
  const ComplianceBox& box() const { return box_; }
  const DesignEvaluation& operator()(const std::vector<double>& t) {
    std::vector<double> key(t);
    for (double& x : key) x = std::clamp(x, 0.0, 1.0);
    auto it = cache_.find(key);
    if (it != cache_.end()) return it->second;
    const DesignEvaluation e = evaluate_design(d_, box_.at(key), corners_);
    if (e.feasible() && (!best_feasible_ || e.peak_fz < cache_.at(*best_feasible_).peak_fz)) best_feasible_ = key;
    if (!best_margin_ || e.margin > cache_.at(*best_margin_).margin) best_margin_ = key;
    return cache_.emplace(key, e).first->second;
  }
  int evaluations() const { return static_cast<int>(cache_.size()); }
  // The penalised objective of the global stage: feasible points F/F_scale,
  // infeasible ones above every feasible one, ranked by G.
  double penalised(const std::vector<double>& t) {
    const DesignEvaluation& e = (*this)(t);
    return e.feasible() ? e.peak_fz / f_scale() : 1e3 * (1 - std::max(e.margin, -1.0));
  }
  double f_scale() {
    if (f_scale_ == 0) {
      const DesignEvaluation& c = (*this)(std::vector<double>(box_.dims(), 0.5));
      f_scale_ = c.peak_fz > 0 ? c.peak_fz : 1.0;
    }
    return f_scale_;
  }
  // The answer: the best feasible point, else the largest margin.
  DesignResult result(std::string method, std::string status, double seconds) const {
    DesignResult r;
    r.method = std::move(method);
    r.status = std::move(status);
    r.evaluations = evaluations();
    const auto& key = best_feasible_ ? *best_feasible_ : *best_margin_;
    r.corners = cache_.at(key);
    r.compliance = r.corners.compliance;
    r.best_margin = cache_.at(*best_margin_).margin;
    r.check = evaluate_design(d_, r.compliance, grid_scenarios(d_));
    r.feasible = r.check.feasible();
    r.seconds = seconds;
    return r;
  }

 private:
  const DesignProblem& d_;
  ComplianceBox box_;
  std::vector<Scenario> corners_;
  std::map<std::vector<double>, DesignEvaluation> cache_;
  std::optional<std::vector<double>> best_feasible_, best_margin_;
  double f_scale_ = 0;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string nlopt_status(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval reached";
    case nlopt::FTOL_REACHED: return "ftol reached";
    case nlopt::XTOL_REACHED: return "xtol reached";
    case nlopt::MAXEVAL_REACHED: return "maxeval reached";
    case nlopt::MAXTIME_REACHED: return "maxtime reached";
    default: return fmt::format("nlopt result {}", static_cast<int>(r));
  }
}

// NLopt's C++ vfunc form: plain functions with the evaluator as data. An
// exception inside one would reach the caller as NLopt's bare "nlopt
// failure": it is kept, NLopt is stopped, and it is rethrown as it was.
struct NloptContext {
  Evaluator* ev;
  std::exception_ptr error;
  template <class F>
  double guarded(F f) {
    try {
      return f(*ev);
    } catch (...) {
      error = std::current_exception();
      throw nlopt::forced_stop();
    }
  }
};

// NLopt: DIRECT-L on the penalised objective, then COBYLA with G ≥ 0.
DesignResult design_nlopt(const DesignProblem& d, const DesignOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  Evaluator ev(d);
  const unsigned n = static_cast<unsigned>(ev.box().dims());
  if (n == 0) {
    ev({});
    return ev.result("nlopt", "no free coordinate", seconds_since(t0));
  }
  ev.f_scale();
  NloptContext ctx{&ev, nullptr};
  const auto run = [&ctx](nlopt::opt& opt, std::vector<double>& x, double& f) {
    try {
      return nlopt_status(opt.optimize(x, f));
    } catch (const nlopt::roundoff_limited&) {
      return std::string("roundoff limited");
    } catch (const nlopt::forced_stop&) {
      if (ctx.error) std::rethrow_exception(ctx.error);
      throw;
    }
  };
  nlopt::opt global(nlopt::GN_DIRECT_L, n);
  global.set_lower_bounds(std::vector<double>(n, 0.0));
  global.set_upper_bounds(std::vector<double>(n, 1.0));
  global.set_maxeval(o.global_evaluations);
  global.set_min_objective(
      [](const std::vector<double>& x, std::vector<double>&, void* data) {
        return static_cast<NloptContext*>(data)->guarded([&](Evaluator& e) { return e.penalised(x); });
      },
      &ctx);
  std::vector<double> x(n, 0.5);
  double f = 0;
  std::string status = "DIRECT-L: " + run(global, x, f);
  nlopt::opt local(nlopt::LN_COBYLA, n);
  local.set_lower_bounds(std::vector<double>(n, 0.0));
  local.set_upper_bounds(std::vector<double>(n, 1.0));
  local.set_maxeval(o.local_evaluations);
  local.set_initial_step(0.05);
  local.set_xtol_abs(1e-4);
  local.set_min_objective(
      [](const std::vector<double>& t, std::vector<double>&, void* data) {
        return static_cast<NloptContext*>(data)->guarded([&](Evaluator& e) { return e(t).peak_fz / e.f_scale(); });
      },
      &ctx);
  local.add_inequality_constraint(
      [](const std::vector<double>& t, std::vector<double>&, void* data) {
        return static_cast<NloptContext*>(data)->guarded([&](Evaluator& e) { return -e(t).margin; });  // ≤ 0 ⇔ G ≥ 0
      },
      &ctx, 0.0);
  status += "; COBYLA: " + run(local, x, f);
  return ev.result("nlopt", status, seconds_since(t0));
}

// Ipopt on F with G ≥ 0, central finite differences (one-sided at a bound).
class DesignNLP : public Ipopt::TNLP {
 public:
  explicit DesignNLP(Evaluator& ev) : ev_(ev), n_(static_cast<Ipopt::Index>(ev.box().dims())) {}
  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = n_, m = 1, nnz_jac = n_, nnz_h = 0, style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index,
                       Ipopt::Number* gl, Ipopt::Number* gu) override {
    for (Ipopt::Index i = 0; i < n; ++i) xl[i] = 0, xu[i] = 1;
    gl[0] = 0, gu[0] = 1e19;
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool, Ipopt::Number* x, bool, Ipopt::Number*, Ipopt::Number*,
                          Ipopt::Index, bool, Ipopt::Number*) override {
    for (Ipopt::Index i = 0; i < n; ++i) x[i] = 0.5;
    return true;
  }
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    return guarded([&] { f = objective(std::vector<double>(x, x + n)); });
  }
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    return guarded([&] { difference(x, n, g, [this](const std::vector<double>& t) { return objective(t); }); });
  }
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Number* g) override {
    return guarded([&] { g[0] = ev_(std::vector<double>(x, x + n)).margin; });
  }
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index,
                  Ipopt::Index* row, Ipopt::Index* col, Ipopt::Number* v) override {
    if (!v) {
      for (Ipopt::Index i = 0; i < n; ++i) row[i] = 0, col[i] = i;
      return true;
    }
    return guarded([&] { difference(x, n, v, [this](const std::vector<double>& t) { return ev_(t).margin; }); });
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*,
                         Ipopt::Number, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {}
  // An exception inside an evaluation: kept (Ipopt would turn it into a
  // status), the evaluation reported failed, rethrown after the solve.
  std::exception_ptr error;

 private:
  template <class F>
  bool guarded(F f) {
    try {
      f();
      return true;
    } catch (...) {
      error = std::current_exception();
      return false;
    }
  }
  double objective(const std::vector<double>& t) { return ev_(t).peak_fz / ev_.f_scale(); }
  template <class F>
  void difference(const Ipopt::Number* x, Ipopt::Index n, Ipopt::Number* out, F f) {
    constexpr double h = 1e-3;
    for (Ipopt::Index i = 0; i < n; ++i) {
      std::vector<double> up(x, x + n), down(x, x + n);
      up[static_cast<std::size_t>(i)] = std::min(1.0, x[i] + h);
      down[static_cast<std::size_t>(i)] = std::max(0.0, x[i] - h);
      out[i] = (f(up) - f(down)) / (up[static_cast<std::size_t>(i)] - down[static_cast<std::size_t>(i)]);
    }
  }
  Evaluator& ev_;
  Ipopt::Index n_;
};

std::string ipopt_status(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "solve succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "solved to acceptable level";
    case Ipopt::Infeasible_Problem_Detected: return "infeasible problem detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "search direction too small";
    case Ipopt::Maximum_Iterations_Exceeded: return "maximum iterations exceeded";
    case Ipopt::Restoration_Failed: return "restoration failed";
    case Ipopt::Error_In_Step_Computation: return "error in step computation";
    default: return fmt::format("Ipopt status {}", static_cast<int>(s));
  }
}

DesignResult design_ipopt(const DesignProblem& d, const DesignOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  Evaluator ev(d);
  if (ev.box().dims() == 0) {
    ev({});
    return ev.result("ipopt", "no free coordinate", seconds_since(t0));
  }
  ev.f_scale();
  LockedIpopt app = IpoptApplicationFactory();  // ipopt_lock.hpp: one solve at a time
  auto opt = app->Options();
  opt->SetStringValue("sb", "yes");
  opt->SetIntegerValue("print_level", 0);
  opt->SetStringValue("hessian_approximation", "limited-memory");
  opt->SetIntegerValue("max_iter", o.ipopt_iterations);
  opt->SetNumericValue("tol", 1e-4);
  opt->SetNumericValue("bound_relax_factor", 0.0);
  opt->SetStringValue("honor_original_bounds", "yes");
  if (app->Initialize("") != Ipopt::Solve_Succeeded) throw SolverError("Ipopt could not be initialised");
  Ipopt::SmartPtr<DesignNLP> nlp = new DesignNLP(ev);
  const auto status = app->OptimizeTNLP(nlp);
  if (nlp->error) std::rethrow_exception(nlp->error);
  return ev.result("ipopt", ipopt_status(status), seconds_since(t0));
}

// The angle between a contact normal and the line to another contact.
double angle_to(const Eigen::Vector2d& n, const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  const Eigen::Vector2d d = (to - from).normalized();
  return std::acos(std::clamp(n.dot(d), -1.0, 1.0));
}

}  // namespace

std::string_view objective_name(DesignObjective o) { return name_of(kDesignObjectives, o); }

DesignObjective parse_objective(std::string_view text) { return parse_word(kDesignObjectives, text, "objective"); }

std::string_view design_solver_name(DesignSolver s) { return name_of(kDesignSolvers, s); }

std::vector<DesignSolver> solvers_of(DesignSolvers choice) {
  switch (choice) {
    case DesignSolvers::NLopt: return {DesignSolver::NLopt};
    case DesignSolvers::Ipopt: return {DesignSolver::Ipopt};
    case DesignSolvers::Both: break;
  }
  return {DesignSolver::NLopt, DesignSolver::Ipopt};
}

DesignSolvers parse_design_solvers(std::string_view text, std::string_view field) {
  return parse_word(kDesignSolverChoices, text, field);
}

std::vector<Scenario> corner_scenarios(const DesignProblem& d) { return scenarios_on(d, 2); }
std::vector<Scenario> grid_scenarios(const DesignProblem& d) { return scenarios_on(d, d.box_points); }

InsertionProblem insertion_problem(const DesignProblem& d, const Compliance& c, const Scenario& s) {
  InsertionProblem p;
  p.parts = d.parts;
  p.friction = {s.mu};
  p.holes = d.holes;
  p.chamfer = d.chamfer;
  p.compliance = c;
  p.error = {s.eps0, s.theta0};
  p.depth_max = d.depth_max;
  p.steps = d.steps;
  return p;
}

RowInsertionProblem row_insertion_problem(const DesignProblem& d, const Compliance& c, const Scenario& s) {
  return {*d.row, {s.mu}, c, {s.eps0, s.theta0}, d.depth_max, d.steps};
}

void validate(const DesignProblem& d) {
  if (d.row) {
    validate(*d.row);
  } else {
    validate(d.parts, d.holes);
    validate(d.parts, d.holes, d.chamfer);
  }
  // The fields are the library's names (design.hpp's kDesignFields); each front end spells them.
  const auto range = [](const Range& r, const char* field) {
    if (std::isnan(r.lo) || std::isnan(r.hi) || !std::isfinite(r.lo) || !std::isfinite(r.hi))
      throw InputError(Field{field}, fmt::format(": the ends must be finite numbers (got {}:{})", r.lo, r.hi));
    if (r.lo > r.hi) throw InputError(Field{field}, fmt::format(": the range is inverted ({} > {})", r.lo, r.hi));
  };
  range(d.errors.eps0, "error_box.eps");
  range(d.errors.theta0, "error_box.theta");
  range(d.mu, "mu_range");
  if (!(d.mu.lo > 0)) throw InputError(Field{"mu_range"}, fmt::format(": mu must be > 0 (got {})", d.mu.lo));
  // The compliance box by the rule parse_range applies (envelope.hpp's RangeKind).
  for (const auto& [axis, name] : kComplianceAxes)
    validate(d.bounds[axis], fmt::format("bounds.{}", name), range_kind(axis));
  if (d.box_points < 2 || d.box_points > 50)
    throw InputError(Field{"box_points"}, fmt::format(" must be between 2 and 50 (got {})", d.box_points));
  if (d.mu_points < 1 || d.mu_points > 20)
    throw InputError(Field{"mu_points"}, fmt::format(" must be between 1 and 20 (got {})", d.mu_points));
  // The landing offset ε0 + Lc·sin θ0 is extreme at the corners of (ε0, θ0, Lc).
  for (const Scenario& s : corner_scenarios(d))
    for (double lc : {d.bounds.lc.lo, d.bounds.lc.hi}) {
      try {
        const Compliance c{d.bounds.kx.lo, d.bounds.ktheta.lo, lc};
        if (d.row)
          validate(row_insertion_problem(d, c, s));
        else
          validate(insertion_problem(d, c, s));
      } catch (const InputError& e) {
        // The corner's EPS is the run's lateral error (the inner message's error.eps0).
        throw InputError(Field{"error_box"}, fmt::format(" corner EPS = {}, THETA = {} with LC = {}: {}", s.eps0,
                                                         s.theta0, lc, spelled(e, kCornerSpelling)));
      }
    }
}

namespace {

template <class Problem, class Result>
double margin_of(const Problem& p, const Result& r) {
  if (r.outcome != InsertionOutcome::Inserted)
    return -std::max(1 - r.depth / p.depth_max, 1.0 / p.steps);
  const double cone = std::atan(p.friction.mu);
  double margin = std::numbers::pi / 2 - cone;
  for (const auto& s : r.steps) {
    if (!s.sliding) continue;
    for (std::size_t i = 0; i < s.forces.size(); ++i)
      for (std::size_t j = i + 1; j < s.forces.size(); ++j) {
        const auto &a = s.forces[i], &b = s.forces[j];
        if (!(a.n_H.x() * b.n_H.x() < 0)) continue;  // not pushed from opposite sides
        const double reserve = std::max(angle_to(a.n_H, a.p_H, b.p_H), angle_to(b.n_H, b.p_H, a.p_H)) - cone;
        margin = std::min(margin, reserve);
      }
  }
  return margin;
}

// One scenario's run: its outcome, depth, peak force and margin.
template <class Problem>
void run_scenario(const Problem& p, ScenarioResult& sr) {
  const auto r = insert(p);
  sr.outcome = r.outcome;
  sr.depth = r.depth;
  sr.peak_fz = r.peak_fz;
  sr.margin = margin_of(p, r);
}

}  // namespace

double scenario_margin(const InsertionProblem& p, const InsertionResult& r) { return margin_of(p, r); }
double scenario_margin(const RowInsertionProblem& p, const RowInsertionResult& r) { return margin_of(p, r); }

DesignEvaluation evaluate_design(const DesignProblem& d, const Compliance& c,
                                 const std::vector<Scenario>& scenarios) {
  DesignEvaluation e;
  e.compliance = c;
  bool first = true;
  for (const Scenario& s : scenarios) {
    ScenarioResult sr;
    sr.scenario = s;
    try {
      if (d.row)
        run_scenario(row_insertion_problem(d, c, s), sr);
      else
        run_scenario(insertion_problem(d, c, s), sr);
    } catch (const SolverError& err) {
      sr.failed = true;
      sr.failure = err.what();
      sr.margin = -1;
      ++e.failures;
    }
    e.peak_fz = first ? sr.peak_fz : std::max(e.peak_fz, sr.peak_fz);
    if (first || better_worst(sr, e.worst)) e.worst = sr;
    first = false;
  }
  e.margin = e.worst.margin;
  return e;
}

void validate(const DesignOptions& o) {
  for (const auto& [field, n] : {std::pair{"global_evaluations", o.global_evaluations},
                                 {"local_evaluations", o.local_evaluations},
                                 {"ipopt_iterations", o.ipopt_iterations}})
    if (n < 1 || n > 100000) throw InputError(Field{field}, fmt::format(" must be between 1 and 100000 (got {})", n));
}

DesignResult design(const DesignProblem& d, DesignSolver s, const DesignOptions& o) {
  validate(d);
  validate(o);
  return s == DesignSolver::NLopt ? design_nlopt(d, o) : design_ipopt(d, o);
}

void validate_reference_points(int grid_points) {
  if (grid_points < 2 || grid_points > 20)
    throw InputError(Field{"reference_points"}, fmt::format(" must be between 2 and 20 (got {})", grid_points));
}

DesignResult design_reference(const DesignProblem& d, int grid_points) {
  validate(d);
  validate_reference_points(grid_points);
  const auto t0 = std::chrono::steady_clock::now();
  Evaluator ev(d);
  const std::size_t n = ev.box().dims();
  std::vector<double> t(n, 0.0);
  std::size_t total = 1;
  for (std::size_t i = 0; i < n; ++i) total *= static_cast<std::size_t>(grid_points);
  for (std::size_t k = 0; k < total; ++k) {
    std::size_t rest = k;
    for (std::size_t i = 0; i < n; ++i) {
      t[i] = static_cast<double>(rest % static_cast<std::size_t>(grid_points)) / (grid_points - 1);
      rest /= static_cast<std::size_t>(grid_points);
    }
    ev(t);
  }
  return ev.result("grid", fmt::format("{} points", total), seconds_since(t0));
}

DesignStudy design_study(const DesignProblem& d, DesignSolvers solvers, const DesignOptions& o,
                         int reference_points, const std::function<void(const char*)>& on_stage) {
  const auto stage = [&](const char* what) {
    if (on_stage) on_stage(what);
  };
  validate(d);  // every input before the first run
  validate(o);
  validate_reference_points(reference_points);
  DesignStudy st;
  for (DesignSolver s : solvers_of(solvers)) {
    stage(s == DesignSolver::NLopt ? "NLopt" : "Ipopt");
    st.runs.push_back(design(d, s, o));
  }
  stage("grid reference");
  st.runs.push_back(design_reference(d, reference_points));
  for (std::size_t i = 0; i < st.runs.size(); ++i) {
    const DesignResult &r = st.runs[i], &best = st.best();
    const bool better = r.feasible ? (!best.feasible || r.check.peak_fz < best.check.peak_fz)
                                   : (!best.feasible && r.check.margin > best.check.margin);
    if (better) st.chosen = i;
  }
  return st;
}

}  // namespace dualpeg
