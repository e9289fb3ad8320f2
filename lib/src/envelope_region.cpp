// References without an optimiser, the guaranteed region, the worst case and
// the fan (envelope.hpp).
#include <algorithm>
#include <cmath>
#include <Eigen/Dense>
#include <fmt/format.h>
#include <limits>
#include <nlopt.hpp>
#include <tuple>

#include "dualpeg/envelope.hpp"
#include "dualpeg/errors.hpp"

namespace dualpeg {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using Vec3 = LineModel::Vec3;

// The lib's line of a tilt at a configuration given in share coordinates.
SlidingLine line_at(const EnvelopeProblem& p, Tilt t, const Vec3& share) {
  const Parameters par = p.parameters(share);
  return mode_line(p.mode(), t, p.geometry_at(par.mu), {par.k, p.uses_q() ? par.q : 1.0});
}

// Running extrema of the three objectives at every X.
struct Accumulator {
  const EnvelopeProblem& p;
  std::vector<double> xs;
  Envelope e;
  double lower_sign;  // +1: the guard of the "−" line is its min, −1 its max

  Accumulator(const EnvelopeProblem& problem, int samples)
      : p(problem), xs(problem.x_samples(samples)) {
    e.x_limit = p.x_limit();
    lower_sign = p.jam_side(Tilt::Minus) > 0 ? 1.0 : -1.0;
    e.samples.resize(xs.size());
    for (std::size_t i = 0; i < xs.size(); ++i) {
      auto& s = e.samples[i];
      s.x = xs[i];
      s.upper_min.value = kInf;
      s.upper_max.value = -kInf;
      s.lower_guard.value = lower_sign * kInf;
    }
  }
  void offer_plus(std::size_t i, double y, const Vec3& share) {
    auto& s = e.samples[i];
    if (y < s.upper_min.value) s.upper_min = {y, p.parameters(share)};
    if (y > s.upper_max.value) s.upper_max = {y, p.parameters(share)};
  }
  void offer_minus(std::size_t i, double y, const Vec3& share) {
    auto& s = e.samples[i];
    if (lower_sign * y < lower_sign * s.lower_guard.value) s.lower_guard = {y, p.parameters(share)};
  }
};

Envelope grid_reference(const EnvelopeProblem& p, int samples, int grid_points) {
  Accumulator acc(p, samples);
  const auto box = p.share_box();
  int free = 0;
  for (const auto& r : box) free += r.degenerate() ? 0 : 1;
  if (grid_points == 0)
    grid_points = free == 0 ? 1 : std::max(2, static_cast<int>(std::pow(20000.0, 1.0 / free)));
  if (free > 0 && grid_points < 2)
    throw InputError(fmt::format("the grid needs at least 2 points per coordinate, got {}",
                                 grid_points));
  std::array<std::vector<double>, 3> axis;
  for (int i = 0; i < 3; ++i) {
    if (box[i].degenerate()) {
      axis[i] = {box[i].lo};
      continue;
    }
    for (int j = 0; j < grid_points; ++j)
      axis[i].push_back(box[i].lo + (box[i].hi - box[i].lo) * j / (grid_points - 1));
    axis[i].back() = box[i].hi;  // the corners are on the grid exactly
  }
  for (double a : axis[0])
    for (double b : axis[1])
      for (double c : axis[2]) {
        const Vec3 share{a, b, c};
        const SlidingLine plus = line_at(p, Tilt::Plus, share);
        const SlidingLine minus = line_at(p, Tilt::Minus, share);
        for (std::size_t i = 0; i < acc.xs.size(); ++i) {
          acc.offer_plus(i, plus.at(acc.xs[i]), share);
          acc.offer_minus(i, minus.at(acc.xs[i]), share);
        }
      }
  return acc.e;
}

// Y(μ) = a·μ + b/μ + c for one of slope and intercept, fitted on three μ.
struct MuForm {
  double a, b, c;
  double at(double mu) const { return a * mu + b / mu + c; }
};
MuForm fit(const double mu[3], const double v[3]) {
  Eigen::Matrix3d m;
  Eigen::Vector3d rhs;
  for (int j = 0; j < 3; ++j) {
    m.row(j) << mu[j], 1 / mu[j], 1;
    rhs(j) = v[j];
  }
  const Eigen::Vector3d s = m.fullPivLu().solve(rhs);
  return {s(0), s(1), s(2)};
}

Envelope structure_reference(const EnvelopeProblem& p, int samples) {
  Accumulator acc(p, samples);
  const auto box = p.share_box();
  const bool mu_free = !box[2].degenerate();
  const int tk = box[0].degenerate() ? 1 : 2, tq = box[1].degenerate() ? 1 : 2;
  for (int a = 0; a < tk; ++a)
    for (int b = 0; b < tq; ++b)
      for (Tilt t : {Tilt::Plus, Tilt::Minus}) {
        Vec3 share{a ? box[0].hi : box[0].lo, b ? box[1].hi : box[1].lo, box[2].lo};
        const auto offer = [&](std::size_t i, double y, const Vec3& s) {
          t == Tilt::Plus ? acc.offer_plus(i, y, s) : acc.offer_minus(i, y, s);
        };
        // The μ ends.
        for (double mu : {box[2].lo, box[2].hi}) {
          share[2] = mu;
          const SlidingLine line = line_at(p, t, share);
          for (std::size_t i = 0; i < acc.xs.size(); ++i) offer(i, line.at(acc.xs[i]), share);
        }
        if (!mu_free) continue;
        // Slope and intercept as a·μ + b/μ + c (λ = l/(2rμ)), checked on a 4th μ.
        const double lo = box[2].lo, hi = box[2].hi;
        const double mu[3] = {lo, 0.5 * (lo + hi), hi};
        double m[3], c[3];
        for (int j = 0; j < 3; ++j) {
          share[2] = mu[j];
          const SlidingLine line = line_at(p, t, share);
          m[j] = line.slope, c[j] = line.intercept;
        }
        const MuForm fm = fit(mu, m), fc = fit(mu, c);
        share[2] = lo + 0.3 * (hi - lo);
        const SlidingLine check = line_at(p, t, share);
        const double scale = 1 + std::abs(check.slope) + std::abs(check.intercept);
        if (std::abs(fm.at(share[2]) - check.slope) > 1e-9 * scale ||
            std::abs(fc.at(share[2]) - check.intercept) > 1e-9 * scale)
          throw SolverError(
              "structure reference: the line is not of the form a*mu + b/mu + c in mu");
        // Stationary point of Y = A·μ + B/μ + C at each X: μ* = √(B/A).
        for (std::size_t i = 0; i < acc.xs.size(); ++i) {
          const double X = acc.xs[i];
          const double A = fm.a * X + fc.a, B = fm.b * X + fc.b;
          if (A == 0 || B / A <= 0) continue;
          const double star = std::sqrt(B / A);
          if (!(star > lo && star < hi)) continue;
          share[2] = star;
          offer(i, line_at(p, t, share).at(X), share);
        }
      }
  return acc.e;
}

}  // namespace

Envelope reference_envelope(const EnvelopeProblem& p, int samples, Reference kind,
                            int grid_points) {
  if (grid_points < 0)
    throw InputError(fmt::format("grid_points must be >= 0, got {}", grid_points));
  return kind == Reference::Grid ? grid_reference(p, samples, grid_points)
                                 : structure_reference(p, samples);
}

double max_deviation(const Envelope& a, const Envelope& b) {
  if (a.samples.size() != b.samples.size())
    throw InputError("max_deviation: the envelopes have different sample counts");
  double d = 0;
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    const auto &s = a.samples[i], &t = b.samples[i];
    d = std::max({d, std::abs(s.upper_min.value - t.upper_min.value),
                  std::abs(s.upper_max.value - t.upper_max.value),
                  std::abs(s.lower_guard.value - t.lower_guard.value)});
  }
  return d;
}

// ---------------------------------------------------------------------------
// Guaranteed region

namespace {

// Chords through consecutive samples (x_i, y_i) as lines with jam side s,
// collinear neighbours merged.
void add_chords(std::vector<SlidingLine>& out, const std::vector<double>& x,
                const std::vector<double>& y, int jam_side) {
  std::optional<SlidingLine> last;
  for (std::size_t i = 0; i + 1 < x.size(); ++i) {
    SlidingLine l;
    l.slope = (y[i + 1] - y[i]) / (x[i + 1] - x[i]);
    l.intercept = y[i] - l.slope * x[i];
    l.jam_side = jam_side;
    if (last && std::abs(l.slope - last->slope) <= 1e-12 * (1 + std::abs(l.slope)) &&
        std::abs(l.intercept - last->intercept) <= 1e-12 * (1 + std::abs(l.intercept)))
      continue;
    out.push_back(l);
    last = l;
  }
}

}  // namespace

GuaranteedRegion guaranteed_region(const EnvelopeProblem& p, const Envelope& e) {
  if (e.samples.size() < 2) throw InputError("guaranteed_region: the envelope has < 2 samples");
  const int s_plus = p.jam_side(Tilt::Plus), s_minus = p.jam_side(Tilt::Minus);
  std::vector<double> x, y_plus, y_minus;
  std::vector<SlidingLine> chords, tangents;
  const auto box = p.share_box();
  const auto share_of = [&](const Parameters& par) {
    return Vec3{ratio_to_share(par.k), p.uses_q() ? ratio_to_share(par.q) : box[1].lo, par.mu};
  };
  std::vector<std::pair<Vec3, Tilt>> extremal;
  for (const auto& s : e.samples) {
    x.push_back(s.x);
    // The tilt-"+" edge: its min when above jams, else its max (slide side).
    const Extremum& plus = s_plus > 0 ? s.upper_min : s.upper_max;
    y_plus.push_back(plus.value);
    y_minus.push_back(s.lower_guard.value);
    extremal.push_back({share_of(plus.at), Tilt::Plus});
    extremal.push_back({share_of(s.lower_guard.at), Tilt::Minus});
  }
  add_chords(chords, x, y_plus, s_plus);
  add_chords(chords, x, y_minus, s_minus);
  GuaranteedRegion out;
  out.region = region_of_lines(chords, p.x_limit());
  // Outer bound: the lib's lines at the distinct extremal configurations.
  std::sort(extremal.begin(), extremal.end(), [](const auto& a, const auto& b) {
    return std::tie(a.second, a.first) < std::tie(b.second, b.first);
  });
  extremal.erase(std::unique(extremal.begin(), extremal.end()), extremal.end());
  for (const auto& [share, t] : extremal) tangents.push_back(line_at(p, t, share));
  out.outer_area = region_of_lines(tangents, p.x_limit()).area;
  return out;
}

GuaranteedRegion guaranteed_region(Mode m, const Geometry& g, const ParameterBox& box,
                                   int samples, const EnvelopeOptions& o) {
  const EnvelopeProblem p(m, g, box);
  return guaranteed_region(p, compute_envelope(p, samples, o));
}

// ---------------------------------------------------------------------------
// Worst case

namespace {

struct AreaObjective {
  const EnvelopeProblem* p;
  std::array<int, 3> free{};
  int n = 0;
  Vec3 base{};
  long evaluations = 0;
  Vec3 best_share{};
  double best = kInf;

  double area(const double* x) {
    Vec3 share = base;
    for (int i = 0; i < n; ++i) share[free[i]] = x[i];
    const Parameters par = p->parameters(share);
    const double a = jamming_region(p->mode(), p->geometry_at(par.mu), {par.k, p->uses_q() ? par.q : 1.0}).area;
    ++evaluations;
    if (a < best) best = a, best_share = share;
    return a;
  }
};

double area_objective(unsigned, const double* x, double*, void* data) {
  return static_cast<AreaObjective*>(data)->area(x);
}

}  // namespace

WorstCase worst_case(const EnvelopeProblem& p) {
  AreaObjective o{&p};
  const auto box = p.share_box();
  std::vector<double> lo, hi;
  for (int i = 0; i < 3; ++i) {
    o.base[i] = box[i].lo;
    if (!box[i].degenerate()) o.free[o.n++] = i, lo.push_back(box[i].lo), hi.push_back(box[i].hi);
  }
  if (o.n == 0) {
    o.area(nullptr);
  } else {
    const unsigned n = static_cast<unsigned>(o.n);
    const auto run = [&](nlopt::opt& a, std::vector<double> x) {
      a.set_lower_bounds(lo);
      a.set_upper_bounds(hi);
      a.set_min_objective(area_objective, &o);
      double f = 0;
      try {
        a.optimize(x, f);
      } catch (const nlopt::roundoff_limited&) {
        // The best evaluated point is kept either way.
      } catch (const std::exception& e) {
        throw SolverError(fmt::format("NLopt failed minimising the region area: {}", e.what()));
      }
    };
    nlopt::opt global(nlopt::GN_DIRECT_L, n);
    global.set_maxeval(150 * o.n);
    std::vector<double> centre(o.n);
    for (int i = 0; i < o.n; ++i) centre[i] = 0.5 * (lo[i] + hi[i]);
    run(global, centre);
    // Local polish (derivative-free: the area is only piecewise smooth) from
    // the global stage's best point and from every vertex.
    std::vector<std::vector<double>> starts;
    {
      std::vector<double> b(o.n);
      for (int i = 0; i < o.n; ++i) b[i] = o.best_share[o.free[i]];
      starts.push_back(b);
    }
    for (int c = 0; c < (1 << o.n); ++c) {
      std::vector<double> v(o.n);
      for (int i = 0; i < o.n; ++i) v[i] = (c >> i) & 1 ? hi[i] : lo[i];
      starts.push_back(v);
    }
    for (const auto& s : starts) {
      nlopt::opt local(o.n >= 2 ? nlopt::LN_BOBYQA : nlopt::LN_NELDERMEAD, n);
      local.set_xtol_abs(1e-12);
      local.set_ftol_abs(1e-14);
      local.set_maxeval(500);
      run(local, s);
    }
  }
  WorstCase w;
  w.at = p.parameters(o.best_share);
  w.area = o.best;
  w.evaluations = o.evaluations;
  return w;
}

// ---------------------------------------------------------------------------
// Fan

Fan fan(Mode m, const Geometry& g, const std::vector<ForceRatios>& ratios, Tilt t) {
  if (ratios.empty()) throw InputError("fan: give at least one force ratio");
  Fan f;
  f.tilt = t;
  for (const auto& kq : ratios) f.lines.push_back({kq, mode_line(m, t, g, kq)});
  // Least squares point of Y = m_i·X + c_i: [m_i, −1]·(X, Y) = −c_i.
  Eigen::MatrixXd a(f.lines.size(), 2);
  Eigen::VectorXd b(f.lines.size());
  for (std::size_t i = 0; i < f.lines.size(); ++i) {
    const auto& l = f.lines[i].line;
    const double w = 1 / std::sqrt(1 + l.slope * l.slope);  // distance, not vertical offset
    a.row(i) << w * l.slope, -w;
    b(i) = -w * l.intercept;
  }
  if (f.lines.size() < 2) return f;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  if (svd.singularValues()(1) <= 1e-12 * svd.singularValues()(0)) return f;  // all parallel
  const Eigen::Vector2d apex = svd.solve(b);
  for (std::size_t i = 0; i < f.lines.size(); ++i)
    if (std::abs(a.row(i).dot(apex) - b(i)) > 1e-9 * (1 + apex.norm())) return f;
  f.apex = apex;
  return f;
}

}  // namespace dualpeg
