// The wedging test (wedging.hpp): an exact LP over the friction-cone edges and
// the two-contact closed form.
//
// The LP. Contact i has the cone edges e_i± = n_i ± μ_i·t_i; a force inside the
// cone is a_i·e_i+ + b_i·e_i− with a_i, b_i ≥ 0, normal a_i + b_i, tangential
// μ_i·(a_i − b_i). The edge's wrench column is (e_x, e_z, moment), the moment
// taken about the contacts' centroid c and divided by their spread L (a
// self-balanced set has the same moment about every point, and scaling a row
// does not change what is feasible; this keeps every entry of order 1). The
// contacts wedge exactly when
//     Σ_j w_j·W_j = 0,   Σ_{j of a contact with μ > 0} w_j = 1,   w ≥ 0
// is feasible: 4 equality rows, 2m columns. Phase 1 of the simplex method with
// Bland's rule (smallest index enters, smallest basic index leaves on ties;
// it cannot cycle on this very degenerate problem, three right-hand sides are 0)
// minimises the sum of four artificial variables; feasible ⇔ the minimum is 0.
//
// Closed forms (two contacts, hand derivation; Whitney 1982 for the single
// peg). Two forces balance only when F_b = −F_a and the moment (p_b − p_a)×F_a
// vanishes, i.e. F_a ∥ u = (p_b − p_a)/|p_b − p_a|: F_a = s·|F|·u with s = ±1
// inside a's cone and F_b = −s·|F|·u inside b's. With the small-angle contacts
// (n = ±x, t = ∓z) and Δ = p_b − p_a, "s·u inside the cone around +x" reads
// s·Δx > 0 and |Δz| ≤ μ·|Δx|, so a pair with opposite normals wedges iff
// |Δz| ≤ μ·|Δx| (the right orientation s exists) and a pair with equal normals
// never does. Then, for tilt "+" with d = 2r:
//   two-point outer:  a = left.outer.mouth (−Sp/2 − r, −l), n = +x,
//                     b = right.outer.tip  (+Sp/2 + r, 0),  n = −x:
//                     Δ = (Sp + d, l), s = +1 (squeeze):   l ≤ μ(Sp + d);
//   two-point inner:  a = left.inner.tip   (−Sp/2 + r, 0),  n = −x,
//                     b = right.inner.mouth (+Sp/2 − r, −l), n = +x:
//                     Δ = (Sp − d, −l), s = −1 (stretch):  l ≤ μ(Sp − d);
//   one peg's own two-point contact (Whitney): a = left.inner.tip, n = −x,
//                     b = left.outer.mouth (−Sp/2 − r, −l), n = +x:
//                     Δ = (−d, −l), s = +1:                l ≤ μ·d.
#include "dualpeg/wedging.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <array>
#include <cmath>
#include <fmt/format.h>

#include "dualpeg/errors.hpp"

namespace dualpeg {
namespace {

constexpr int kRows = 4;              // ΣFx, ΣFz, ΣM, normalisation
constexpr double kPivotTol = 1e-11;   // entries and reduced costs below this are zero
constexpr double kFeasibleTol = 1e-10;  // phase-1 minimum at most this: feasible

// The phase-1 tableau over a caller's buffer: rows 0..3 the constraints, row 4
// the reduced costs; columns 0..k−1 the edge weights, k..k+3 the artificials,
// the last column the right-hand side.
class Tableau {
 public:
  Tableau(std::span<double> buffer, int edges)
      : t_(buffer.data()), k_(edges), cols_(edges + kRows + 1) {}

  double& at(int row, int col) { return t_[row * cols_ + col]; }
  int edges() const { return k_; }
  int rhs() const { return cols_ - 1; }
  std::array<int, kRows>& basis() { return basis_; }

  // Fills the constraint rows from the contacts and sets up phase 1.
  void build(std::span<const FrictionContact> cs) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (const auto& ct : cs) c += ct.p;
    c /= static_cast<double>(cs.size());
    double spread = 0, size = 1;
    for (const auto& ct : cs) {
      spread = std::max(spread, (ct.p - c).norm());
      size = std::max(size, ct.p.norm());
    }
    if (!(spread > 1e-12 * size)) spread = 1;  // coincident contacts: moments vanish
    std::fill(t_, t_ + (kRows + 1) * cols_, 0.0);
    for (int i = 0; i < static_cast<int>(cs.size()); ++i) {
      const FrictionContact& ct = cs[static_cast<std::size_t>(i)];
      const Eigen::Vector2d r = (ct.p - c) / spread;
      const Eigen::Vector2d t = contact_tangent(ct.n);
      for (int s = 0; s < 2; ++s) {
        const Eigen::Vector2d e = ct.n + (s == 0 ? ct.mu : -ct.mu) * t;
        const int j = 2 * i + s;
        at(0, j) = e.x();
        at(1, j) = e.y();
        at(2, j) = r.y() * e.x() - r.x() * e.y();  // M = p_z·F_x − p_x·F_z
        at(3, j) = ct.mu > 0 ? 1.0 : 0.0;
      }
    }
    at(3, rhs()) = 1.0;
    for (int r = 0; r < kRows; ++r) {
      at(r, k_ + r) = 1.0;
      basis_[static_cast<std::size_t>(r)] = k_ + r;
    }
    // Reduced costs of "minimise Σ artificials": −(column sums) over the rows.
    for (int j = 0; j <= rhs(); ++j) {
      if (j >= k_ && j < k_ + kRows) continue;
      double sum = 0;
      for (int r = 0; r < kRows; ++r) sum += at(r, j);
      at(kRows, j) = -sum;
    }
  }

  // Runs phase 1 with Bland's rule; returns the minimum of Σ artificials.
  double minimise() {
    const int limit = 50 * (cols_ + kRows);
    for (int iter = 0; iter < limit; ++iter) {
      int enter = -1;
      for (int j = 0; j < k_ + kRows; ++j)
        if (at(kRows, j) < -kPivotTol) {
          enter = j;
          break;
        }
      if (enter < 0) return -at(kRows, rhs());
      int leave = -1;
      double best = 0;
      for (int r = 0; r < kRows; ++r) {
        const double a = at(r, enter);
        if (a <= kPivotTol) continue;
        const double ratio = at(r, rhs()) / a;
        if (leave < 0 || ratio < best - 1e-15 ||
            (ratio <= best + 1e-15 && basis_[static_cast<std::size_t>(r)] <
                                          basis_[static_cast<std::size_t>(leave)])) {
          leave = r;
          best = ratio;
        }
      }
      // Unbounded is impossible (the objective is bounded below by 0).
      if (leave < 0) throw SolverError("wedging LP: no pivot row (internal error)");
      pivot(leave, enter);
    }
    throw SolverError("wedging LP: the simplex method did not terminate (internal error)");
  }

 private:
  void pivot(int row, int col) {
    const double p = at(row, col);
    for (int j = 0; j <= rhs(); ++j) at(row, j) /= p;
    for (int r = 0; r <= kRows; ++r) {
      if (r == row) continue;
      const double f = at(r, col);
      if (f == 0) continue;
      for (int j = 0; j <= rhs(); ++j) at(r, j) -= f * at(row, j);
      at(r, col) = 0;
    }
    basis_[static_cast<std::size_t>(row)] = col;
  }

  double* t_;
  int k_, cols_;
  std::array<int, kRows> basis_{};
};

constexpr std::size_t tableau_size(std::size_t contacts) {
  return static_cast<std::size_t>(kRows + 1) * (2 * contacts + kRows + 1);
}

bool any_friction(std::span<const FrictionContact> cs) {
  return std::any_of(cs.begin(), cs.end(), [](const auto& c) { return c.mu > 0; });
}

void validate(std::span<const FrictionContact> cs) {
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const auto& c = cs[i];
    const std::string who = c.name.empty() ? fmt::format("contact {}", i + 1)
                                           : fmt::format("contact '{}'", c.name);
    if (!c.p.allFinite())
      throw InputError(fmt::format("{}: position must be finite (got {}, {})", who, c.p.x(),
                                   c.p.y()));
    if (!c.n.allFinite() || std::abs(c.n.norm() - 1) > 1e-9)
      throw InputError(fmt::format("{}: normal must be a unit vector (got {}, {})", who, c.n.x(),
                                   c.n.y()));
    if (!std::isfinite(c.mu) || c.mu < 0)
      throw InputError(fmt::format("{}: mu must be a finite number >= 0 (got {})", who, c.mu));
  }
}

// The witness: the edge weights re-solved on the final basis with the original
// (scaled) columns, which removes the pivots' round-off, then the forces per
// contact, normalised to Σ normal = 1.
std::vector<ContactForce> witness(Tableau& tab, std::span<const FrictionContact> cs) {
  std::vector<double> w(static_cast<std::size_t>(tab.edges()), 0.0);
  std::vector<int> cols;
  for (int r = 0; r < kRows; ++r) {
    const int j = tab.basis()[static_cast<std::size_t>(r)];
    if (j < tab.edges()) {
      w[static_cast<std::size_t>(j)] = std::max(0.0, tab.at(r, tab.rhs()));
      cols.push_back(j);
    }
  }
  // Rebuild the original columns of the basic edges and re-solve A_B·w_B = b.
  std::vector<double> fresh(tableau_size(cs.size()));
  Tableau orig(fresh, tab.edges());
  orig.build(cs);
  Eigen::MatrixXd A(kRows, static_cast<Eigen::Index>(cols.size()));
  Eigen::Vector4d b(0, 0, 0, 1);
  for (std::size_t c = 0; c < cols.size(); ++c)
    for (int r = 0; r < kRows; ++r) A(r, static_cast<Eigen::Index>(c)) = orig.at(r, cols[c]);
  if (!cols.empty()) {
    const Eigen::VectorXd polished = A.colPivHouseholderQr().solve(b);
    if (polished.minCoeff() >= 0 && (A * polished - b).norm() <= 1e-12) {
      for (std::size_t c = 0; c < cols.size(); ++c)
        w[static_cast<std::size_t>(cols[c])] = polished(static_cast<Eigen::Index>(c));
    }
  }
  std::vector<ContactForce> out;
  double total = 0;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const double a = w[2 * i], bm = w[2 * i + 1];
    out.push_back({cs[i].name, a + bm, cs[i].mu * (a - bm)});
    total += a + bm;
  }
  if (total > 0)
    for (auto& f : out) {
      f.normal /= total;
      f.tangential /= total;
    }
  return out;
}

std::string contact_label(const FrictionContact& c, std::size_t i) {
  return c.name.empty() ? fmt::format("contact {}", i + 1) : c.name;
}

std::string wedge_reason(std::span<const FrictionContact> cs,
                         const std::vector<ContactForce>& forces) {
  std::vector<std::string> pairs;
  for (std::size_t i = 0; i < cs.size(); ++i)
    for (std::size_t j = i + 1; j < cs.size(); ++j)
      if (two_contact_wedging(cs[i], cs[j]))
        pairs.push_back(fmt::format("{} and {}", contact_label(cs[i], i), contact_label(cs[j], j)));
  if (!pairs.empty())
    return fmt::format("{} wedge: the line between them lies inside both friction cones{}",
                       pairs.front(),
                       pairs.size() > 1 ? fmt::format(" ({} wedging pairs)", pairs.size()) : "");
  std::string loaded;
  for (std::size_t i = 0; i < cs.size(); ++i)
    if (forces[i].normal > 1e-12)
      loaded += (loaded.empty() ? "" : ", ") + contact_label(cs[i], i);
  return fmt::format("{} balance each other inside their friction cones; no pair wedges alone",
                     loaded);
}

template <class F>
auto with_tableau(std::span<const FrictionContact> cs, F&& f) {
  const std::size_t size = tableau_size(cs.size());
  if (cs.size() <= kWedgingStackContacts) {
    std::array<double, tableau_size(kWedgingStackContacts)> buffer;
    Tableau tab(std::span<double>(buffer.data(), size), static_cast<int>(2 * cs.size()));
    return f(tab);
  }
  std::vector<double> buffer(size);
  Tableau tab(buffer, static_cast<int>(2 * cs.size()));
  return f(tab);
}

}  // namespace

Eigen::Vector2d contact_tangent(const Eigen::Vector2d& n) { return {n.y(), -n.x()}; }

bool inside_cone(const Eigen::Vector2d& v, const FrictionContact& c) {
  const double vn = v.dot(c.n), vt = v.dot(contact_tangent(c.n));
  return vn >= 0 && std::abs(vt) <= c.mu * vn;
}

bool wedging_possible(std::span<const FrictionContact> cs) {
  if (cs.size() < 2 || !any_friction(cs)) return false;
  return with_tableau(cs, [&](Tableau& tab) {
    tab.build(cs);
    return tab.minimise() <= kFeasibleTol;
  });
}

WedgingResult wedging_test(std::span<const FrictionContact> cs) {
  validate(cs);
  WedgingResult res;
  if (cs.size() < 2) {
    res.reason = "a single contact cannot balance itself";
    return res;
  }
  if (!any_friction(cs)) {
    res.reason =
        "frictionless contacts (mu = 0): a self-balanced squeeze without friction resists no "
        "motion, so nothing wedges";
    return res;
  }
  with_tableau(cs, [&](Tableau& tab) {
    tab.build(cs);
    res.possible = tab.minimise() <= kFeasibleTol;
    if (res.possible) res.witness = witness(tab, cs);
    return 0;
  });
  res.reason = res.possible
                   ? wedge_reason(cs, res.witness)
                   : "no self-balanced set of contact forces lies inside the friction cones";
  return res;
}

bool two_contact_wedging(const FrictionContact& a, const FrictionContact& b) {
  if (!(a.mu > 0 || b.mu > 0)) return false;  // a frictionless squeeze is no wedge
  const Eigen::Vector2d d = b.p - a.p;
  const double scale = std::max({1.0, a.p.norm(), b.p.norm()});
  if (d.norm() <= 1e-12 * scale) {
    // Coincident: some direction v in a's cone with −v in b's cone, i.e. the
    // cones around n_a and −n_b (half-angles atan μ) overlap.
    const Eigen::Vector2d m = -b.n;
    const double angle = std::atan2(std::abs(a.n.x() * m.y() - a.n.y() * m.x()), a.n.dot(m));
    return angle <= std::atan(a.mu) + std::atan(b.mu);
  }
  const Eigen::Vector2d u = d.normalized();
  for (double s : {1.0, -1.0})
    if (inside_cone(s * u, a) && inside_cone(-s * u, b)) return true;
  return false;
}

std::vector<FrictionContact> mode_friction_contacts(Mode m, Tilt t, const Geometry& g) {
  std::vector<FrictionContact> out;
  for (const Contact& c : mode_contacts(m, t)) {
    const PlacedContact pc = place(c, g);
    out.push_back({site_name(c), pc.p_OC, Eigen::Vector2d(pc.n_x, 0.0), g.friction.mu});
  }
  return out;
}

}  // namespace dualpeg
