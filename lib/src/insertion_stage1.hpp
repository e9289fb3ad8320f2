// Stage 1 of insertion.hpp (internal to lib/src): the energy with the friction
// work frozen at the previous step, minimised over the pose subject to the
// gaps. Two solvers: Ipopt (insertion_ipopt.cpp) and the dense active-set SQP
// of insertion_step.hpp (insertion_active_set.cpp).
#pragma once

#include <memory>
#include <string_view>

#include "dualpeg/insertion_step.hpp"
#include "insertion_model.hpp"

namespace dualpeg::insertion {

// A stage-1 solver: from `start` (the previous step `prev` moved down with
// the support), the minimum on the branches `kinds`; its pose and
// multipliers (the normal forces) in q and normal. False when it fails.
class StageOne {
 public:
  virtual ~StageOne() = default;
  virtual bool solve(const Kinds& kinds, double z_s, const Eigen::Vector3d& start, const Solution& prev) = 0;
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
  std::array<double, kMaxSites> normal{};
  std::string_view failure;  // why the last solve failed, when the solver says
};

// Ipopt's application is built at its first solve (at most once a run); `stats` collects its counts
// and times. Throws SolverError when Ipopt cannot be initialised.
std::unique_ptr<StageOne> make_ipopt_stage(const Model& m, int max_iterations, InsertionStats& stats);
std::unique_ptr<StageOne> make_active_set_stage(const Model& m, InsertionStats& stats);

// The step problem of insertion_step.hpp in the model's terms at the pose
// `at`: every site not Open on its branch `kinds` as a contact, the friction
// of `prev` frozen; with `start`, prev's active set and normal forces as the
// warm start from `at`. `only`: the sites taken (default all).
StepProblem step_problem(const Model& m, const Kinds& kinds, double z_s, const Eigen::Vector3d& at,
                         const Solution& prev, StepStart* start, SiteBits only = SiteBits{~std::uint32_t{0}});

// The second-order condition at an accepted step `sol` (friction frozen at
// `prev`): insertion_step.hpp's reduced_hessian_min, relative to the springs;
// > 0 is a stable equilibrium.
double stability_margin(const Model& m, const Solution& sol, const Kinds& kinds, const Solution& prev);

}  // namespace dualpeg::insertion
