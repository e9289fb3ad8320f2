// The insertion model of insertion.hpp, shared by its stages (internal to
// lib/src): the problem's scales, the support's springs, the sites' gaps on
// their branches (chamfer.hpp) and the friction. The stages: the exact
// equilibrium on an active set (insertion_equilibrium.hpp), the minimisers of
// stage 1 (insertion_stage1.hpp), the continuation (insertion_driver.cpp).
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "dualpeg/insertion.hpp"
#include "dualpeg/parts.hpp"

namespace dualpeg::insertion {

constexpr std::size_t kSites = kAllSites.size();
using Kinds = std::array<ChamferKind, kSites>;

// Stage 2's Newton (insertion_equilibrium.cpp): its unknowns and Jacobian,
// at most 4 + kSites (no heap), and the last factorised Jacobian with the
// active set and branches it belongs to, reused from step to step while its
// steps converge (the chord method: the steps of a continuation are close).
using NewtonVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4 + kSites, 1>;
using NewtonMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4 + kSites, 4 + kSites>;
struct NewtonMemo {
  bool valid = false;
  std::uint8_t active = 0;
  Kinds kinds{};
  Eigen::FullPivLU<NewtonMatrix> lu;
};

// The last state of each site (the pose and branch it was measured at) and
// the last pose's branches: a step asks for the same sites at the same pose
// many times over (the checks, the event functions, the record, the
// stability margin), and each costs a sincos or two.
struct SiteMemo {
  bool valid = false;
  ChamferKind kind = ChamferKind::Open;
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
  SiteState state;
};
struct KindsMemo {
  bool valid = false;
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
  Kinds kinds{};
};

// The problem's fixed numbers and the pieces of the model every stage shares.
// A pose is q = (x0, θ, l). One run's, used by one thread (the memos).
struct Model {
  const InsertionProblem& p;
  double length_scale;  // Sh + R1 + R2: the parts' extent
  double force_scale;   // typical support force: normalises the residual rows
  double gap_floor;     // −2.5e-14·length_scale (−1e-12 for parts 40 units across):
                        // the most negative gap a check accepts
  double chamfer_height;  // p.chamfer.height(), computed once (chamfer.hpp)
  mutable NewtonMemo newton_memo;  // stage 2's last Jacobian (a cache: no answer depends on more than round-off)
  // Caches of pure functions of (q, kind): the same values, computed once.
  mutable std::array<SiteMemo, kSites> site_memo{};
  mutable KindsMemo kinds_memo;

  explicit Model(const InsertionProblem& pr);

  Pose pose(const Eigen::Vector3d& q) const { return {q[0], q[2], q[1]}; }
  Kinds kinds_at(const Eigen::Vector3d& q) const;
  SiteState site(const Eigen::Vector3d& q, std::size_t i, ChamferKind kind) const;
  // The eight gaps on their branches at once (site(q, i, kinds[i]).gap).
  std::array<double, kSites> gaps(const Eigen::Vector3d& q, const Kinds& kinds) const {
    return chamfered_gaps(p.parts, p.holes, p.chamfer, chamfer_height, pose(q), kinds);
  }
  // Exact gradient of site i's gap in (x0, θ, l) on its branch (zero for Open).
  Eigen::Vector3d gap_gradient(const Eigen::Vector3d& q, std::size_t i, ChamferKind kind) const;

  // Support point S in H.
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
  Eigen::Vector3d support_wrench(const Eigen::Vector3d& q, const Eigen::Vector2d& dfl, double fz) const;
  // The rest pose for a support depth z_S (no contact).
  Eigen::Vector3d rest(double z_s) const {
    const double th = p.error.theta0, lc = p.compliance.lc;
    return {p.error.eps0 + lc * std::sin(th), th, z_s + lc * std::cos(th)};
  }
};

// Friction direction: ⊥ n, pointing up (−z in H): opposes insertion.
Eigen::Vector2d friction_direction(const Eigen::Vector2d& n_H);

// A contact's force f at p_H on the pegs and its moment about O = (x0, l).
Eigen::Vector3d contact_wrench(const Eigen::Vector3d& q, const Eigen::Vector2d& p_H, const Eigen::Vector2d& f);

// A candidate equilibrium.
struct Solution {
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
  Eigen::Vector2d deflection = Eigen::Vector2d::Zero();  // (δx, δθ): Model::deflection_of(q)
  std::array<double, kSites> normal{};  // 0 for inactive sites
  double fz = 0;
  SiteSet active;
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
  std::array<FrozenFriction, kSites> item{};
  std::size_t size = 0;
};
FrozenFrictionSet frozen_friction(const Model& m, const Solution& prev);

}  // namespace dualpeg::insertion
