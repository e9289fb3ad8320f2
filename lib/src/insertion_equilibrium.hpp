// Stage 2 of insertion.hpp (internal to lib/src): the exact frictional
// equilibrium on an active set, solved by Newton and checked, and the searches
// over active sets that start from a guess.
#pragma once

#include <algorithm>
#include <array>
#include <optional>

#include "dualpeg/insertion_step.hpp"
#include "insertion_model.hpp"

namespace dualpeg::insertion {

// Stage 2's equations: the exact equilibrium of an active set with its
// branches held. Unknowns u = (δx, δθ, l, N_1..N_k, F_z) (the active sites in
// the model's list order); rows: the balance of the support and contact wrenches
// (3: forces / F, the moment about O / (F·r)), the gaps (k, / L) and the axial
// constraint S_z = z_S (1, / L), with F = force_scale, L = length_scale.
// A site's line is constant on its branch (chamfer.hpp): it is taken once, as
// insertion_step.hpp's StepContact, from the pose `at`, so that a residual
// costs one sincos. An Open site among the active ones leaves no equations
// (solve() fails, as its infinite gap did), and so do more than
// kMaxNewtonSites active sites. residual() and jacobian() are
// exposed for tests/insertion/test_equations.cpp.
class ActiveSetEquations {
 public:
  ActiveSetEquations(const Model& m, SiteBits active, const Kinds& kinds, double z_s, const Eigen::Vector3d& at);
  int size() const { return 4 + static_cast<int>(count_); }
  std::size_t site(int j) const { return sites_[static_cast<std::size_t>(j)]; }
  NewtonVector residual(const NewtonVector& u) const;
  // The exact ∂residual/∂u (insertion_equilibrium.cpp derives it).
  NewtonMatrix jacobian(const NewtonVector& u) const;
  // Newton from u to the residual's round-off (insertion_equilibrium.cpp);
  // false when it does not get below 1e-10.
  bool solve(NewtonVector& u) const;

 private:
  // The residual and (when jac) the Jacobian into r and *jac, resized: in
  // NewtonVector and NewtonMatrix or in fixed-size ones.
  template <class Vector, class Matrix>
  void evaluate(const Vector& u, Vector& r, Matrix* jac) const;
  template <class Vector>
  bool solve_sized(Vector& u) const;
  const Model& m_;
  SiteBits active_;
  Kinds kinds_;
  double z_s_;
  bool open_ = false;  // an active site is Open, or more than kMaxNewtonSites are active
  std::array<std::size_t, kMaxNewtonSites> sites_{};
  std::array<StepContact, kMaxNewtonSites> line_{};
  std::size_t count_ = 0;
};

enum class Check { Ok, NotConverged, NegativeNormal, Pulling, Penetration, KindChanged };

// The checks of a solved set: no inactive site penetrates, no normal force is
// negative, the contacts push (F_z ≥ 0). `offender`: the most penetrating
// inactive site, or the most negative normal.
Check judge(const Model& m, const Solution& sol, std::size_t* offender);

// Newton on the equilibrium of `active` with the branches `kinds` held (no
// checks, no re-solve on a branch change): also the old branch followed past
// an event (insertion_driver.cpp). False when it does not converge to a
// balance within 1e-10.
bool solve_on_branch(const Model& m, SiteBits active, const Kinds& kinds, double z_s, const Solution& start,
                     Solution& out, int& newton_solves);

// Solves an active set from a start and checks the result (insertion.hpp).
Check solve_active_set(const Model& m, SiteBits active, Kinds kinds, double z_s, Solution start,
                       Solution& out, int& newton_solves, std::size_t* offender = nullptr);

// A primal active-set search: solve `set` from `guess`; on a penetration add
// the most penetrating site (and restart from the penetrating pose), on a
// negative normal force drop that site, until the set is consistent (Ok), its
// contacts would have to pull (Pulling), a set repeats (`visited`) or
// kSearchRounds rounds pass. Every answer passes solve_active_set's checks.
constexpr int kSearchRounds = 16;
// The sets a search solved, in fixed storage (a step searches from its
// previous set: no allocation a step).
struct VisitedSets {
  std::array<SiteBits, kSearchRounds> set{};
  int size = 0;
  bool contains(SiteBits s) const { return std::find(set.begin(), set.begin() + size, s) != set.begin() + size; }
  void insert(SiteBits s) { set[static_cast<std::size_t>(size++)] = s; }
};
struct ActiveSetSearch {
  Check last = Check::NotConverged;
  Solution sol;   // of the last set solved
  SiteBits set;    // the last set solved
  SiteBits added;  // the sites added for penetrating
};
ActiveSetSearch search_active_set(const Model& m, SiteBits set, Solution guess, double z_s,
                                  VisitedSets& visited, int& newton_solves);

// The subsets of `candidates` not yet `visited`, nearest to `reference` first
// (fewest sites added or dropped), each solved from `guess` until one is
// consistent (found). `pulling`: the first subset whose contacts would have to
// pull, with its pose (where the pegs stick), when one was met.
// At most 2^kMaxSubsetSites subsets: the candidates beyond are those
// farthest from touching, not in the reference.
constexpr int kMaxSubsetSites = 12;
struct SubsetSearch {
  std::optional<Solution> found;
  std::optional<Solution> pulling;
};
SubsetSearch search_subsets(const Model& m, SiteBits candidates, SiteBits reference, const Solution& guess,
                            double z_s, const VisitedSets& visited, int& newton_solves);

// The pose nearest q (least-norm Gauss–Newton steps) on which the touching
// sites' gaps and the axial constraint are zero: where a minimiser's approximate
// pose of a stuck step (gaps met to its tolerance only) puts the pegs exactly.
Eigen::Vector3d project_onto_contacts(const Model& m, SiteBits touching, const Kinds& kinds, double z_s,
                                      Eigen::Vector3d q);

}  // namespace dualpeg::insertion
