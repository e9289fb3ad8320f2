// The envelope's model: ranges, the share parametrisation and the tilt line
// Y(X; t_k, t_q, μ) with exact derivatives (envelope_model.hpp).
#include <Eigen/Geometry>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <limits>
#include <string>

#include "dualpeg/envelope_model.hpp"
#include "dualpeg/parse.hpp"
#include "dualpeg/errors.hpp"

namespace dualpeg {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// One row per kind of range: what its values are, for messages, and its domain.
struct RangeDomain {
  const char* quantity;  // "a force ratio must be ..."
  const char* form;      // the LO:HI shape, for a malformed text
  bool lo_may_be_zero, hi_may_be_inf;
};

const RangeDomain& domain_of(RangeKind kind) {
  static constexpr RangeDomain kForceRatio{"a force ratio", "LO:HI (numbers >= 0, HI may be 'inf')", true, true};
  static constexpr RangeDomain kFriction{"the friction coefficient", "LO:HI (numbers > 0)", false, false};
  static constexpr RangeDomain kStiffness{"a stiffness", "LO:HI (numbers > 0)", false, false};
  static constexpr RangeDomain kHeight{"the height of the compliance centre", "LO:HI (numbers >= 0)", true, false};
  switch (kind) {
    case RangeKind::ForceRatio: return kForceRatio;
    case RangeKind::Friction: return kFriction;
    case RangeKind::Stiffness: return kStiffness;
    case RangeKind::Height: return kHeight;
  }
  return kForceRatio;
}

}  // namespace

void validate(const Range& r, std::string_view what, RangeKind kind) {
  if (std::isnan(r.lo) || std::isnan(r.hi))
    throw InputError(Field{std::string(what)}, fmt::format(": the range ends must be numbers, got {}:{}", r.lo, r.hi));
  if (r.lo > r.hi)
    throw InputError(Field{std::string(what)},
                     fmt::format(": the lower end {} is greater than the upper end {} (give LO:HI with LO <= HI)",
                                 r.lo, r.hi));
  const RangeDomain& d = domain_of(kind);
  const bool lo_ok = d.lo_may_be_zero ? r.lo >= 0 : r.lo > 0;
  const bool hi_ok = d.hi_may_be_inf || std::isfinite(r.hi);
  if (!lo_ok || !hi_ok)
    throw InputError(Field{std::string(what)}, fmt::format(": {} must be {}{}{}, got {}:{}", d.quantity,
                                 d.hi_may_be_inf ? "" : "finite and ", d.lo_may_be_zero ? ">= 0" : "> 0",
                                 d.hi_may_be_inf ? " (inf allowed)" : "", r.lo, r.hi));
}

Range parse_range(std::string_view text, std::string_view what, RangeKind kind) {
  const auto colon = text.find(':');
  const char* form = domain_of(kind).form;
  if (colon == std::string_view::npos || text.find(':', colon + 1) != std::string_view::npos)
    throw InputError(fmt::format("{} must be {}, got '{}'", what, form, echo(text)));
  const Number lo = read_number(text.substr(0, colon)), hi = read_number(text.substr(colon + 1));
  for (const Number& end : {lo, hi}) {
    if (end.status == NumberStatus::Malformed)
      throw InputError(fmt::format("{} must be {}, got '{}'", what, form, echo(text)));
    if (end.status != NumberStatus::Ok)
      throw InputError(fmt::format("{}: a range end {} (got '{}')", what, number_problem(end.status), echo(text)));
  }
  const Range r{lo.value, hi.value};
  validate(r, what, kind);
  return r;
}

double ratio_to_share(double k) { return std::isinf(k) ? 1.0 : k / (1.0 + k); }
double share_to_ratio(double t) { return t >= 1.0 ? kInf : t / (1.0 - t); }

// ---------------------------------------------------------------------------
// LineModel

LineModel::LineModel(Mode m, Tilt t, const Geometry& g, double mu_a, double mu_b)
    : mu_a_(mu_a), mu_b_(mu_b), r_(g.r()) {
  validate(g);
  if (!(mu_a > 0) || !(mu_b > 0) || mu_a == mu_b || !std::isfinite(mu_a) || !std::isfinite(mu_b))
    throw InputError(fmt::format("LineModel: interpolation nodes must be two distinct positive "
                                 "friction values, got {} and {}",
                                 mu_a, mu_b));
  const auto placed = place(mode_contacts(m, t), g);
  const double ratio[2] = {0.0, kInf};  // t = 0 and t = 1
  const double mu[2] = {mu_a, mu_b};
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int c = 0; c < 2; ++c) {
        const EquilibriumSystem sys(placed, mu[c], {ratio[a], ratio[b]});
        if (sys.groups() != 2)
          throw InputError(fmt::format("{} contact has {} force group(s); the envelope needs a "
                                       "mode whose line depends on a force ratio",
                                       mode_name(m), sys.groups()));
        for (int grp = 0; grp < 2; ++grp) corner_[grp][a][b][c] = sys.group_matrix().col(grp);
      }
}

double LineModel::value(double X, const Vec3& p) const {
  const double s = (p[2] - mu_a_) / (mu_b_ - mu_a_);
  const double wk[2] = {1 - p[0], p[0]}, wq[2] = {1 - p[1], p[1]}, wm[2] = {1 - s, s};
  Eigen::Vector3d col[2];
  for (int grp = 0; grp < 2; ++grp) {
    col[grp].setZero();
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        for (int c = 0; c < 2; ++c) col[grp] += (wk[a] * wq[b] * wm[c]) * corner_[grp][a][b][c];
  }
  const Eigen::Vector3d v = col[0].cross(col[1]);
  return -(v(0) * X + v(1)) / (r_ * v(2));
}

double LineModel::value(double X, const Vec3& p, Vec3& grad, std::array<Vec3, 3>& hess) const {
  const double ds = 1.0 / (mu_b_ - mu_a_);
  const double s = (p[2] - mu_a_) * ds;
  // Weights of the corners per coordinate and their derivatives.
  const double w[3][2] = {{1 - p[0], p[0]}, {1 - p[1], p[1]}, {1 - s, s}};
  const double dw[3][2] = {{-1, 1}, {-1, 1}, {-ds, ds}};
  Eigen::Vector3d c[2], dc[2][3], d2c[2][3][3];
  for (int grp = 0; grp < 2; ++grp) {
    c[grp].setZero();
    for (int i = 0; i < 3; ++i) {
      dc[grp][i].setZero();
      for (int j = 0; j < 3; ++j) d2c[grp][i][j].setZero();
    }
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        for (int e = 0; e < 2; ++e) {
          const Eigen::Vector3d& v = corner_[grp][a][b][e];
          const int idx[3] = {a, b, e};
          c[grp] += (w[0][a] * w[1][b] * w[2][e]) * v;
          for (int i = 0; i < 3; ++i) {
            double gi = dw[i][idx[i]];
            for (int o = 0; o < 3; ++o)
              if (o != i) gi *= w[o][idx[o]];
            dc[grp][i] += gi * v;
            // Multi-affine: only mixed second derivatives are non-zero.
            for (int j = i + 1; j < 3; ++j) {
              const int o = 3 - i - j;
              const double gij = dw[i][idx[i]] * dw[j][idx[j]] * w[o][idx[o]];
              d2c[grp][i][j] += gij * v;
            }
          }
        }
    for (int i = 0; i < 3; ++i)
      for (int j = i + 1; j < 3; ++j) d2c[grp][j][i] = d2c[grp][i][j];
  }
  // v = c0 × c1 and its derivatives (product rule).
  const Eigen::Vector3d v = c[0].cross(c[1]);
  Eigen::Vector3d dv[3], d2v[3][3];
  for (int i = 0; i < 3; ++i) dv[i] = dc[0][i].cross(c[1]) + c[0].cross(dc[1][i]);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      d2v[i][j] = d2c[0][i][j].cross(c[1]) + dc[0][i].cross(dc[1][j]) +
                  dc[0][j].cross(dc[1][i]) + c[0].cross(d2c[1][i][j]);
  // Y = −F/r with F = N/D, N = v_x·X + v_z, D = v_M (quotient rule).
  const auto N = [X](const Eigen::Vector3d& u) { return u(0) * X + u(1); };
  const double D = v(2);
  const double F = N(v) / D;
  double dF[3];
  for (int i = 0; i < 3; ++i) dF[i] = (N(dv[i]) - F * dv[i](2)) / D;
  for (int i = 0; i < 3; ++i) {
    grad[i] = -dF[i] / r_;
    for (int j = 0; j < 3; ++j)
      hess[i][j] =
          -((N(d2v[i][j]) - dF[i] * dv[j](2) - dF[j] * dv[i](2) - F * d2v[i][j](2)) / D) / r_;
  }
  for (int i = 0; i < 3; ++i)  // symmetric to the last bit
    for (int j = i + 1; j < 3; ++j) hess[i][j] = hess[j][i] = 0.5 * (hess[i][j] + hess[j][i]);
  return -F / r_;
}

// ---------------------------------------------------------------------------
// EnvelopeProblem

namespace {

double mu_node_a(const Geometry& g, const ParameterBox& b) { return b.mu ? b.mu->lo : g.friction.mu; }
double mu_node_b(const Geometry& g, const ParameterBox& b) {
  return b.mu && !b.mu->degenerate() ? b.mu->hi : 2 * mu_node_a(g, b);
}

ParameterBox checked(Mode m, const Geometry& g, ParameterBox box) {
  validate(g);
  if (!mode_uses_k(m))
    throw InputError(fmt::format(
        "{} contact has no force ratio: the envelope is for three-point outer, three-point "
        "inner and four-point contact",
        mode_name(m)));
  validate(box.k, "k range", RangeKind::ForceRatio);
  if (box.q && !mode_uses_q(m))
    throw InputError(fmt::format("{} contact has no force ratio q (only four-point contact has)",
                                 mode_name(m)));
  if (mode_uses_q(m) && !box.q) box.q = Range{1, 1};
  if (box.q) validate(*box.q, "q range", RangeKind::ForceRatio);
  if (box.mu) {
    validate(*box.mu, "mu range", RangeKind::Friction);
    // Each end must be a friction the geometry can be computed with.
    for (double mu : {box.mu->lo, box.mu->hi}) {
      try {
        validate(Geometry{g, {mu}, g.l});
      } catch (const InputError& e) {
        throw InputError(fmt::format("mu range end {}: {}", mu, e.what()));
      }
    }
  }
  return box;
}

}  // namespace

EnvelopeProblem::EnvelopeProblem(Mode m, const Geometry& g, ParameterBox box)
    : mode_(m),
      g_(g),
      box_(checked(m, g, std::move(box))),
      plus_(m, Tilt::Plus, g, mu_node_a(g, box_), mu_node_b(g, box_)),
      minus_(m, Tilt::Minus, g, mu_node_a(g, box_), mu_node_b(g, box_)) {
  // The jam side of each tilt at every corner of the box (lib: jam_side).
  const auto sb = share_box();
  for (Tilt t : {Tilt::Plus, Tilt::Minus}) {
    std::optional<int> side;
    for (int corner = 0; corner < 8; ++corner) {
      LineModel::Vec3 p;
      for (int i = 0; i < 3; ++i) p[i] = (corner >> i) & 1 ? sb[i].hi : sb[i].lo;
      const Parameters par = parameters(p);
      const int s = mode_line(m, t, geometry_at(par.mu), {par.k, uses_q() ? par.q : 1.0}).jam_side;
      if (side && *side != s)
        throw SolverError(fmt::format(
            "the jam side of the tilt-{} line changes over the ranges (k = {}, q = {}, mu = {}): "
            "the guaranteed region is not an intersection of half-planes of one side",
            tilt_sign(t), par.k, par.q, par.mu));
      side = s;
    }
    (t == Tilt::Plus ? jam_plus_ : jam_minus_) = *side;
  }
}

bool EnvelopeProblem::uses_q() const { return mode_uses_q(mode_); }
double EnvelopeProblem::mu_lo() const { return box_.mu ? box_.mu->lo : g_.friction.mu; }
double EnvelopeProblem::mu_hi() const { return box_.mu ? box_.mu->hi : g_.friction.mu; }

std::array<Range, 3> EnvelopeProblem::share_box() const {
  std::array<Range, 3> b;
  b[0] = {ratio_to_share(box_.k.lo), ratio_to_share(box_.k.hi)};
  b[1] = box_.q ? Range{ratio_to_share(box_.q->lo), ratio_to_share(box_.q->hi)} : Range{0.5, 0.5};
  b[2] = {mu_lo(), mu_hi()};
  // A share range narrower than 1e-12 is one value: the line is affine in t
  // (envelope structure), so it moves by < 1e-12·|dY/dt| across it, and the
  // optimisers cannot tell its ends apart (issue 9: k in 1e-300:1e-299).
  for (int i = 0; i < 2; ++i)
    if (b[i].hi - b[i].lo < 1e-12) b[i].hi = b[i].lo;
  return b;
}

Parameters EnvelopeProblem::parameters(const LineModel::Vec3& p) const {
  // Ends map back exactly to the given range ends (k = inf stays inf).
  const auto sb = share_box();
  const auto back = [](double t, const Range& share, const Range& ratio) {
    if (t == share.lo) return ratio.lo;
    if (t == share.hi) return ratio.hi;
    return share_to_ratio(t);
  };
  Parameters out;
  out.k = back(p[0], sb[0], box_.k);
  out.q = box_.q ? back(p[1], sb[1], *box_.q) : std::numeric_limits<double>::quiet_NaN();
  out.mu = p[2];
  return out;
}

std::vector<double> EnvelopeProblem::x_samples(int n) const {
  if (n < 2) throw InputError(fmt::format("the envelope needs at least 2 samples, got {}", n));
  std::vector<double> x(n);
  const double a = x_limit();
  for (int i = 0; i < n; ++i) x[i] = -a + 2 * a * i / (n - 1);
  x.back() = a;
  return x;
}

}  // namespace dualpeg
