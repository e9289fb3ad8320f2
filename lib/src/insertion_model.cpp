// The insertion model (insertion_model.hpp): scales, springs, gaps, friction.
#include "insertion_model.hpp"

#include "dualpeg/row_diagram.hpp"

#include <algorithm>
#include <limits>

namespace dualpeg::insertion {

namespace {

RowInsertionProblem as_row(const InsertionProblem& p) {
  return {row_of(p.parts, p.holes, p.chamfer), p.friction, p.compliance, p.error, p.depth_max, p.steps};
}

// The force scale: the springs' force over the room the pegs have (the error,
// the chamfer, a clearance, at least 1e-3 of the extent) and the angular
// error's moment over r.
double force_scale_of(const RowInsertionProblem& p, double room, double r) {
  return p.compliance.kx * room + p.compliance.ktheta * std::max(std::abs(p.error.theta0), 1e-3) / r;
}

}  // namespace

Model::Model(const InsertionProblem& pr) : p(as_row(pr)), pair(&pr), chamfers(p.row) {
  n = kAllSites.size();
  for (std::size_t i = 0; i < n; ++i) sites[i] = row_site(kAllSites[i]);
  length_scale = pr.parts.sh + pr.holes.R1 + pr.holes.R2;
  moment_radius = pr.parts.r();
  const double room = std::max({std::abs(pr.error.eps0), pr.chamfer.width,
                                clearance_left(pr.parts, pr.holes), 1e-3 * length_scale});
  force_scale = force_scale_of(p, room, moment_radius);
  gap_floor = -2.5e-14 * length_scale;
  chamfer_height = pr.chamfer.height();
}

Model::Model(const RowInsertionProblem& pr) : p(pr), chamfers(p.row) {
  const Row& row = p.row;
  n = 4 * static_cast<std::size_t>(row.size());
  for (std::size_t i = 0; i < n; ++i) sites[i] = row_site_at(static_cast<int>(i));
  // (x_N + R_N) − (x_1 − R_1) summed in this order, not as holes_extent (row.hpp): the
  // recorded row runs (golden insert-parts-json, design-parts-json) keep their digits.
  length_scale = (row.holes.back().x + row.holes.back().R) - (row.holes.front().x - row.holes.front().R);
  moment_radius = dualpeg::moment_radius(row);
  double width = 0;
  for (const RowHole& h : row.holes) width = std::max(width, h.chamfer.width);
  const double room = std::max({std::abs(pr.error.eps0), width, row.holes.front().R - row.pegs.front().r,
                                1e-3 * length_scale});
  force_scale = force_scale_of(p, room, moment_radius);
  gap_floor = -2.5e-14 * length_scale;
}

Kinds Model::kinds_at(const Eigen::Vector3d& q) const {
  KindsMemo& e = kinds_memo;
  if (e.valid && e.q == q) return e.kinds;
  e.valid = true;
  e.q = q;
  e.kinds = Kinds{};
  const Rotation r = rotation(q[1]);
  if (pair) {
    const auto k = natural_kinds(pair->parts, pair->holes, pair->chamfer, chamfer_height, pose(q), r.c, r.s);
    std::copy(k.begin(), k.end(), e.kinds.begin());
  } else {
    const auto k = natural_kinds(p.row, chamfers, pose(q), r.c, r.s);
    std::copy_n(k.begin(), n, e.kinds.begin());
  }
  return e.kinds;
}

SiteState Model::site(const Eigen::Vector3d& q, std::size_t i, ChamferKind kind) const {
  return site_memo[i].get(SiteKey{kind, q}, [&] {
    const Rotation r = rotation(q[1]);
    return pair ? chamfered_site_state(pair->parts, pair->holes, pair->chamfer, chamfer_height, pose(q), kAllSites[i],
                                       kind, r.c, r.s)
                : chamfered_site_state(p.row, chamfers, pose(q), sites[i], kind, r.c, r.s);
  });
}

const StepContact& Model::line(const Eigen::Vector3d& q, std::size_t i, ChamferKind kind) const {
  std::optional<StepContact>& memo = line_memo[i][static_cast<std::size_t>(kind)];
  if (!memo) memo = step_contact(pose(q), site(q, i, kind), kind, p.compliance.lc, static_cast<int>(i));
  return *memo;
}

std::array<double, kMaxSites> Model::gaps(const Eigen::Vector3d& q, const Kinds& kinds) const {
  return gaps_memo.get(GapsKey{q, kinds}, [&] {
    std::array<double, kMaxSites> out;
    out.fill(std::numeric_limits<double>::infinity());
    const Rotation r = rotation(q[1]);
    if (pair) {
      std::array<ChamferKind, 8> k{};
      std::copy_n(kinds.begin(), k.size(), k.begin());
      const auto g = chamfered_gaps(pair->parts, pair->holes, pair->chamfer, chamfer_height, pose(q), k, r.c, r.s);
      std::copy(g.begin(), g.end(), out.begin());
    } else {
      std::array<ChamferKind, kMaxRowSites> k{};
      std::copy_n(kinds.begin(), n, k.begin());
      const auto g = chamfered_gaps(p.row, chamfers, pose(q), k, r.c, r.s);
      std::copy_n(g.begin(), n, out.begin());
    }
    return out;
  });
}

double Model::branch_margin(const Eigen::Vector3d& q, std::size_t i) const {
  const Rotation r = rotation(q[1]);
  return pair ? dualpeg::branch_margin(pair->parts, pair->holes, pair->chamfer, chamfer_height, pose(q), kAllSites[i],
                                       r.c, r.s)
              : dualpeg::branch_margin(p.row, chamfers, pose(q), sites[i], r.c, r.s);
}

Eigen::Vector3d Model::gap_gradient(const Eigen::Vector3d& q, std::size_t i, ChamferKind kind) const {
  const Rotation r = rotation(q[1]);
  const double c = r.c, s = r.s;
  const SiteState st = site(q, i, kind);
  const Eigen::Vector2d nh = normal(q, st);
  switch (kind) {
    case ChamferKind::Wall:
    case ChamferKind::ChamferFace: {
      // gap = n_H·(c_H − B) with n_H fixed (horizontal on the wall):
      // ∂c_H/∂θ = (−s·xs, −c·xs) for the corner (xs, 0).
      const double xs = st.p_OC.x();
      return {nh.x(), nh.dot(Eigen::Vector2d(-s * xs, -c * xs)), nh.y()};
    }
    case ChamferKind::MouthEdge: {
      // gap = σ·(e_x − xs), e = R(θ)ᵀ·(B − O); n_P = (−σ, 0).
      const double sigma = -st.n.x();
      const Eigen::Vector2d e = to_peg_frame(pose(q), st.p_H, c, s);  // (xs, e_y): the edge in P
      return {-sigma * c, -sigma * e.y(), sigma * s};
    }
    case ChamferKind::Open: break;
  }
  return Eigen::Vector3d::Zero();
}

double relative_balance(const Model& m, const Solution& sol) {
  const double r = m.moment_radius;
  const auto scaled = [r](const Eigen::Vector3d& w) { return Eigen::Vector3d(w[0], w[1], w[2] / r); };
  Eigen::Vector3d sum = scaled(m.support_wrench(sol.q, sol.deflection, sol.fz));
  double size = sum.norm();
  for (std::size_t i = 0; i < m.n; ++i) {
    if (!sol.active.contains(i)) continue;
    const SiteState st = m.site(sol.q, i, sol.kinds[i]);
    const Eigen::Vector2d n = m.normal(sol.q, st);
    const Eigen::Vector3d w =
        scaled(contact_wrench(sol.q, st.p_H, sol.normal[i] * (n + m.p.friction.mu * friction_direction(n))));
    sum += w;
    size += w.norm();
  }
  // Relative to the forces present, but not below 1e-9 of the model's force
  // scale: just past a contact's closing the forces are round-off-sized and
  // their balance, relative to themselves, is decided by how warm Newton was
  // (the cross-check's every-step runs saw the first sliding depth move).
  const double floor = 1e-9 * m.force_scale;
  return size > 0 ? sum.norm() / std::max(size, floor) : 0.0;
}

FrozenFrictionSet frozen_friction(const Model& m, const Solution& prev) {
  FrozenFrictionSet out;
  for (std::size_t i = 0; i < m.n; ++i) {
    if (!prev.active.contains(i) || prev.normal[i] <= 0) continue;
    const SiteState st = m.site(prev.q, i, prev.kinds[i]);
    const Eigen::Vector2d n = m.normal(prev.q, st);
    out.item[out.size++] = {st.p_OC, m.p.friction.mu * prev.normal[i] * friction_direction(n)};
  }
  return out;
}

}  // namespace dualpeg::insertion
