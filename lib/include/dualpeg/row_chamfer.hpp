// dualpeg — chamfered hole mouths for a row of pegs (issue 23): chamfer.hpp's
// gaps, branches and margins for the 4N sites of a row (row.hpp), each hole
// with its own chamfer.
//
// What it is for: the insertion solver needs, for every site, a smooth signed
// gap on its branch with its contact point and normal, the branch margins as
// event functions and the gap's exact gradient for its Newton. chamfer.hpp
// supplies them for the pair's eight sites with one chamfer on both holes;
// this header for any row, hole i cut by its own chamfer (W_i, α_i).
//
// Geometry: chamfer.hpp's, hole by hole. A site of peg i meets hole i's wall
// x_w = wall_x(row, s) (σ = flank_sign: −1 left, +1 right); its chamfer face
// runs from the lower edge B = (x_w, h_c,i) to the upper edge A = (x_w + σ·W_i,
// 0), h_c,i = W_i / tan α_i. The kinds (Wall, ChamferFace, MouthEdge, Open),
// their signs, the margins and the limits are chamfer.hpp's, word for word,
// with that hole's W_i and h_c,i. A hole of width 0 is sharp: its sites are
// row.hpp's (Wall and MouthEdge with B at z = 0; no ChamferFace branch, its
// normal would be 0/0). For two pegs and one chamfer on both holes every
// function here gives chamfer.hpp's with the sites mapped (row_site /
// pair_site; tests/states/test_row_chamfer.cpp).
//
// Heights: h_c,i costs a tan and the face's normal a hypot; RowChamfers
// computes both once for a row (the insertion evaluates every site many times
// a step: tan α at every site evaluation was a sixth of a pair's insertion,
// chamfer.hpp; here the 32 gaps of N = 8 take 58 ns with them precomputed, 702
// ns without). A fixed array of kMaxPegs, as row.hpp's arrays: no allocation,
// and built from the row itself, so that it cannot be another row's or of
// another length (a span of heights could). The forms without it compute the
// one hole's they need.
//
// Cost: one sincos per call, for one site or all 4N (chamfered_gaps,
// natural_kinds), no allocation: the 4N gaps 25, 36, 58 ns at N = 2, 4, 8
// (benchmarks/results/rows.md).
//
// Typical use:
//   const RowChamfers ch(row);                       // each hole's h_c and face, once
//   std::array<ChamferKind, kMaxRowSites> k = natural_kinds(row, ch, pose);
//   std::array<double, kMaxRowSites> g = chamfered_gaps(row, ch, pose, k);
//   SiteState s = chamfered_site_state(row, ch, pose, site, k[index(site)]);
//   Eigen::Vector3d dg = gap_gradient(row, ch, pose, site, k[index(site)]);  // (x0, θ, l)
#pragma once

#include <Eigen/Core>
#include <array>

#include "dualpeg/chamfer.hpp"
#include "dualpeg/row.hpp"

namespace dualpeg {

// Each hole's chamfer as the sites use it, computed once for a row (of at
// most kMaxPegs holes, as validate(row) requires).
struct RowChamfers {
  struct Cut {
    double width = 0;           // W_i
    double height = 0;          // h_c,i = W_i / tan α_i (Chamfer::height)
    double across = 0, up = 0;  // the face's normal's parts, h_c,i and W_i over |(W_i, h_c,i)|
  };
  std::array<Cut, kMaxPegs> cut{};
  explicit RowChamfers(const Row& row);
  static Cut cut_of(const Chamfer& ch);
};

// The branch a site is on at a pose (chamfer.hpp's natural_kind): a tip site
// is on its hole's face while its corner is above B (z_H < h_c,i), a mouth site
// is Open while B is below the pegs' tip plane (in P, z_P(B) ≥ 0).
ChamferKind natural_kind(const Row& row, const Pose& pose, RowSite s);
ChamferKind natural_kind(const Row& row, const RowChamfers& ch, const Pose& pose, RowSite s);
// The signed distance that decides it, continuous in the pose (an event
// function): a tip site's z_H − h_c,i (+∞ for a sharp hole), a mouth site's
// −z_P(B).
double branch_margin(const Row& row, const Pose& pose, RowSite s);
double branch_margin(const Row& row, const RowChamfers& ch, const Pose& pose, RowSite s);
// The site's state on the given branch (Open: gap = +∞, the rest zero), as
// chamfer.hpp's: gap_per_x0 = ∂gap/∂x0, n in P, p_H in H. A branch is one of
// its level's: Wall or ChamferFace (with a chamfer) for a tip, MouthEdge or
// Open for a mouth. Does not validate.
SiteState chamfered_site_state(const Row& row, const Pose& pose, RowSite s, ChamferKind kind);
SiteState chamfered_site_state(const Row& row, const RowChamfers& ch, const Pose& pose, RowSite s,
                               ChamferKind kind);

// The same two with c = cos θ and sn = sin θ given: one sincos serves every
// site of a pose (the insertion's model).
double branch_margin(const Row& row, const RowChamfers& ch, const Pose& pose, RowSite s, double c, double sn);
SiteState chamfered_site_state(const Row& row, const RowChamfers& ch, const Pose& pose, RowSite s,
                               ChamferKind kind, double c, double sn);

// All 4N sites in index() order, one sincos: the gaps on the given branches
// (chamfered_site_state(…).gap) and the natural kinds. Entries from 4N on are
// +∞ and Open (kinds[i] from 4N on is not read).
std::array<double, kMaxRowSites> chamfered_gaps(const Row& row, const RowChamfers& ch, const Pose& pose,
                                                const std::array<ChamferKind, kMaxRowSites>& kinds);
std::array<ChamferKind, kMaxRowSites> natural_kinds(const Row& row, const RowChamfers& ch, const Pose& pose);
// The same two with c = cos θ and sn = sin θ given (the insertion's model).
std::array<double, kMaxRowSites> chamfered_gaps(const Row& row, const RowChamfers& ch, const Pose& pose,
                                                const std::array<ChamferKind, kMaxRowSites>& kinds, double c,
                                                double sn);
std::array<ChamferKind, kMaxRowSites> natural_kinds(const Row& row, const RowChamfers& ch, const Pose& pose, double c,
                                                    double sn);

// Exact gradient of the site's gap in (x0, θ, l) on the given branch (zero for
// Open), what the insertion's Newton takes (insertion_model.cpp's
// Model::gap_gradient for the pair): with the corner (x_s, 0) of P at
// (x0 + c·x_s, l − s·x_s) in H and the edge B seen in P, e = R(θ)ᵀ·(B − (x0, l)),
//   Wall         gap = σ·(x_w − x0 − c·x_s)        ∇ = (−σ, σ·s·x_s, 0)
//   ChamferFace  gap = n_H·(corner − B)            ∇ = (n_x, −x_s·(s·n_x + c·n_z), n_z)
//   MouthEdge    gap = σ·(e_x − x_s)               ∇ = (−σ·c, −σ·e_z, σ·s)
Eigen::Vector3d gap_gradient(const Row& row, const Pose& pose, RowSite s, ChamferKind kind);
Eigen::Vector3d gap_gradient(const Row& row, const RowChamfers& ch, const Pose& pose, RowSite s,
                             ChamferKind kind);

}  // namespace dualpeg
