// The insertion model of insertion.hpp, shared by its stages (internal to
// lib/src): the problem's scales, the support's springs, the sites' gaps on
// their branches and the friction. The sites are a list (4 a peg): a row's in
// index order with row_chamfer.hpp's kinematics, or the pair's eight in
// kAllSites order with chamfer.hpp's (so that the dual-peg runs are those of
// before, to the bit); the stages see only the list. The stages: the exact
// equilibrium on an active set (insertion_equilibrium.hpp), the minimisers of
// stage 1 (insertion_stage1.hpp), the continuation (insertion_driver.cpp).
#pragma once

#include <Eigen/Core>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "dualpeg/insertion.hpp"
#include "dualpeg/insertion_step.hpp"
#include "dualpeg/parts.hpp"
#include "dualpeg/row_chamfer.hpp"
#include "small_lu.hpp"

namespace dualpeg::insertion {

constexpr std::size_t kMaxSites = 4 * kMaxInsertionPegs;
static_assert(kMaxSites <= static_cast<std::size_t>(kMaxStepSites));
// The sites' branches, by place in the model's list (entries from Model::n
// on are ChamferKind{} and not read).
using Kinds = std::array<ChamferKind, kMaxSites>;

// A set of the model's sites by their place in its list (bit i: site i).
struct SiteBits {
  std::uint32_t bits = 0;
  bool contains(std::size_t i) const { return (bits >> i) & 1u; }
  void insert(std::size_t i) { bits |= std::uint32_t{1} << i; }
  void erase(std::size_t i) { bits &= ~(std::uint32_t{1} << i); }
  int size() const { return std::popcount(bits); }
  bool empty() const { return bits == 0; }
  friend bool operator==(const SiteBits&, const SiteBits&) = default;
};
static_assert(kMaxSites <= 32, "a SiteBits is one 32-bit word");

// Stage 2's Newton (insertion_equilibrium.cpp): its unknowns and Jacobian,
// at most 4 + kMaxNewtonSites (no heap; more touching sites than eight are
// kinematically dependent, a singular Jacobian: such a set does not solve), and the last factorised Jacobian with the
// active set and branches it belongs to, reused from step to step while its
// steps converge (the chord method: the steps of a continuation are close).
constexpr std::size_t kMaxNewtonSites = 8;
using NewtonVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4 + kMaxNewtonSites, 1>;
using NewtonMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4 + kMaxNewtonSites, 4 + kMaxNewtonSites>;
struct NewtonMemo {
  bool valid = false;
  std::uint32_t active = 0;
  Kinds kinds{};
  SmallLU<4 + kMaxNewtonSites> lu;  // Eigen's FullPivLU factorisation, in fixed storage (small_lu.hpp)
};

// The values of a pure function at the last two keys asked for: a lookup
// that finds neither computes the value and replaces the older entry.
template <class Key, class Value>
struct LastTwo {
  struct Entry {
    bool valid = false;
    Key key{};
    Value value{};
  };
  std::array<Entry, 2> entry{};
  int older = 0;  // the entry to replace next
  template <class Compute>
  const Value& get(const Key& key, const Compute& compute) {
    for (int k = 0; k < 2; ++k) {
      const Entry& e = entry[static_cast<std::size_t>(k)];
      if (e.valid && e.key == key) {
        older = 1 - k;
        return e.value;
      }
    }
    Entry& e = entry[static_cast<std::size_t>(older)];
    e.value = compute();
    e.key = key;
    e.valid = true;
    older = 1 - older;
    return e.value;
  }
};

// Each site's states at its last two poses and branches (a step's and the
// step's before it, which the record's slips and the frozen friction ask for
// in turn) and the last pose's branches: a step asks for the same sites at
// the same pose many times over (the checks, the event functions, the
// record, the stability margin), and each costs a sincos or two.
struct SiteKey {
  ChamferKind kind = ChamferKind::Open;
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
  bool operator==(const SiteKey& o) const { return kind == o.kind && q == o.q; }
};
using SiteMemo = LastTwo<SiteKey, SiteState>;
struct KindsMemo {
  bool valid = false;
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
  Kinds kinds{};
};
// The n gaps of a pose on given branches (Model::gaps) at the last two
// (pose, branches) asked for: a step's checks, its event values and its record
// ask for the same ones.
struct GapsKey {
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
  Kinds kinds{};
  bool operator==(const GapsKey& o) const { return q == o.q && kinds == o.kinds; }
};
using GapsMemo = LastTwo<GapsKey, std::array<double, kMaxSites>>;
// cos θ and sin θ of the last two tilts asked for (a step's and its
// start's): one sincos serves every site of a pose.
struct Rotation {
  double c = 1, s = 0;
};
using RotationMemo = LastTwo<double, Rotation>;

// The problem's fixed numbers and the pieces of the model every stage shares.
// A pose is q = (x0, θ, l). One run's, used by one thread (the memos).
struct Model {
  RowInsertionProblem p;  // the run (the pair's as its row, row_of: the same numbers)
  const InsertionProblem* pair = nullptr;  // the pair's own kinematics (chamfer.hpp), when one
  RowChamfers chamfers;   // each hole's h_c and face (row_chamfer.hpp), once
  std::size_t n = 0;      // the sites: 4 a peg
  std::array<RowSite, kMaxSites> sites{};  // the list: a row's in index order, the pair's in kAllSites order
  double length_scale;    // the holes' extent, (x_N + R_N) − (x_1 − R_1) (Sh + R1 + R2)
  double force_scale;     // typical support force: normalises the residual rows
  double gap_floor;       // −2.5e-14·length_scale (−1e-12 for parts 40 units across):
                          // the most negative gap a check accepts
  double moment_radius;   // r that scales moments: the pegs' mean radius (row_diagram.hpp; Geometry::r())
  double chamfer_height = 0;  // the pair's h_c, computed once (chamfer.hpp)
  mutable NewtonMemo newton_memo;  // stage 2's last Jacobian (a cache: no answer depends on more than round-off)
  // Caches of pure functions of (q, kind): the same values, computed once.
  mutable std::array<SiteMemo, kMaxSites> site_memo{};
  mutable KindsMemo kinds_memo;
  mutable GapsMemo gaps_memo;
  mutable std::array<std::array<std::optional<StepContact>, 3>, kMaxSites> line_memo{};  // by site, then kind
  mutable RotationMemo rotation_memo;
  mutable StepProblem margin_problem;  // stability_margin's scratch (insertion_active_set.cpp), no state

  explicit Model(const InsertionProblem& pr);
  explicit Model(const RowInsertionProblem& pr);

  Pose pose(const Eigen::Vector3d& q) const { return {q[0], q[2], q[1]}; }
  Rotation rotation(double theta) const {
    return rotation_memo.get(theta, [theta] { return Rotation{std::cos(theta), std::sin(theta)}; });
  }
  Kinds kinds_at(const Eigen::Vector3d& q) const;
  SiteState site(const Eigen::Vector3d& q, std::size_t i, ChamferKind kind) const;
  // Site i's line on a branch (insertion_step.hpp's StepContact; not for
  // Open), constant on the branch (chamfer.hpp): taken once a run, from the
  // first pose it is asked at, so that every step's equations hold the same
  // numbers (and a step saves a site state and its transforms a site).
  const StepContact& line(const Eigen::Vector3d& q, std::size_t i, ChamferKind kind) const;
  // The n gaps on their branches at once (site(q, i, kinds[i]).gap); +∞ from n on.
  std::array<double, kMaxSites> gaps(const Eigen::Vector3d& q, const Kinds& kinds) const;
  // Site i's distance to its branch's end (chamfer.hpp, row_chamfer.hpp: branch_margin).
  double branch_margin(const Eigen::Vector3d& q, std::size_t i) const;
  // A point of P in H at the pose q (parts.hpp's to_hole_frame, the rotation kept).
  Eigen::Vector2d to_hole_frame(const Eigen::Vector3d& q, const Eigen::Vector2d& p_P) const {
    const Rotation r = rotation(q[1]);
    return dualpeg::to_hole_frame(pose(q), p_P, r.c, r.s);
  }
  // A site state's normal in H at the pose q (chamfer.hpp's normal_in_hole_frame).
  Eigen::Vector2d normal(const Eigen::Vector3d& q, const SiteState& st) const {
    const Rotation r = rotation(q[1]);
    return normal_in_hole_frame(st, r.c, r.s);
  }
  // Exact gradient of site i's gap in (x0, θ, l) on its branch (zero for Open).
  Eigen::Vector3d gap_gradient(const Eigen::Vector3d& q, std::size_t i, ChamferKind kind) const;

  // Support point S in H.
  Eigen::Vector2d support_point(const Eigen::Vector3d& q) const {
    const Rotation r = rotation(q[1]);
    return {q[0] - p.compliance.lc * r.s, q[2] - p.compliance.lc * r.c};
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
    return {p.error.eps0 + dfl[0] + p.compliance.lc * rotation(th).s, th, l};
  }
  // The support wrench at O in H axes, (Fx, Fz, M): the lateral spring force and
  // the axial reaction fz applied at S, plus the angular spring's moment.
  Eigen::Vector3d support_wrench(const Eigen::Vector3d& q, const Eigen::Vector2d& dfl, double fz) const {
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
inline Eigen::Vector2d friction_direction(const Eigen::Vector2d& n_H) {
  const Eigen::Vector2d t(-n_H.y(), n_H.x());
  return t.y() < 0 ? t : Eigen::Vector2d(-t);
}

// A contact's force f at p_H on the pegs and its moment about O = (x0, l).
inline Eigen::Vector3d contact_wrench(const Eigen::Vector3d& q, const Eigen::Vector2d& p_H, const Eigen::Vector2d& f) {
  const Eigen::Vector2d d = p_H - Eigen::Vector2d(q[0], q[2]);
  return {f.x(), f.y(), d.y() * f.x() - d.x() * f.y()};
}

// A candidate equilibrium.
struct Solution {
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
  Eigen::Vector2d deflection = Eigen::Vector2d::Zero();  // (δx, δθ): Model::deflection_of(q)
  std::array<double, kMaxSites> normal{};  // 0 for inactive sites
  double fz = 0;
  SiteBits active;
  Kinds kinds{};
};

// |Σ wrenches| / Σ |wrench| over the support and the contact forces, moments
// divided by r: the balance check of insertion.hpp.
double relative_balance(const Model& m, const Solution& sol);

// The friction of the previous step, frozen for stage 1: each loaded contact's
// material point and its force μ·N̂·t̂.
struct FrozenFriction {
  Eigen::Vector2d p_P;    // the material point of the pegs at the contact (P)
  Eigen::Vector2d force;  // μ·N̂·t̂ in H
};
struct FrozenFrictionSet {  // fixed capacity: no allocation a step
  std::array<FrozenFriction, kMaxSites> item;  // [0, size) in use (not zeroed: 1 KB a call)
  std::size_t size = 0;
};
FrozenFrictionSet frozen_friction(const Model& m, const Solution& prev);

}  // namespace dualpeg::insertion
