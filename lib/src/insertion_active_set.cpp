// Stage 1 by the dense active-set SQP of insertion_step.hpp
// (insertion_stage1.hpp): the model's sites as step contacts.
#include "dualpeg/insertion_step.hpp"
#include "insertion_stage1.hpp"

namespace dualpeg::insertion {
namespace {

// The same minimum by the active-set SQP of insertion_step.hpp (l eliminated:
// the axial constraint is linear in l), warm-started from the previous step's
// active set and normal forces.
class ActiveSetStage final : public StageOne {
 public:
  ActiveSetStage(const Model& m, InsertionStats& stats) : m_(m), stats_(stats) {}
  bool solve(const Kinds& kinds, double z_s, const Eigen::Vector3d& start, const Solution& prev) override {
    const RowInsertionProblem& p = m_.p;
    const double lc = p.compliance.lc;
    StepStart s0;
    StepProblem sp = step_problem(m_, kinds, z_s, start, prev, &s0);
    StepAnswer a = solve_step_problem(sp, s0);
    // Locked (no pose at this depth near the start, insertion_step.hpp): the
    // vertex stands, as Ipopt's answer within its tolerance does, and stage
    // 2 finds no sliding equilibrium there (the step is stuck).
    const bool locked = !a.ok && a.locked;
    // A start deep in the holes can leave the SQP at a local minimum of the
    // violation (a peg caught diagonally, where Ipopt's restoration snaps the
    // pegs upright): then from the springs at rest, then the depth followed
    // from the previous step's pose in sub-steps, each warm-started.
    if (!a.ok && !locked) a = solve_step_problem(sp, StepStart{});
    const double z_prev = m_.support_point(prev.q).y();
    for (int subs = 8; !a.ok && !locked && subs <= 64 && z_prev != z_s; subs *= 8) {
      StepStart s = s0;
      for (int k = 1; k <= subs; ++k) {
        sp.z_s = z_prev + (z_s - z_prev) * k / subs;
        a = solve_step_problem(sp, s);
        if (!a.ok) break;
        s.deflection = a.deflection;
        s.active = a.active;
        s.normal = a.normal;
      }
    }
    ++stats_.stage1_solves;
    stats_.sqp_iterations += a.iterations;
    failure = a.failure;
    if (!a.ok && !a.locked) return false;
    const double th = p.error.theta0 + a.deflection.y();
    q = m_.pose_of(a.deflection, z_s + lc * std::cos(th));
    normal.fill(0);
    for (int k = 0; k < sp.contacts; ++k)
      normal[static_cast<std::size_t>(sp.contact[static_cast<std::size_t>(k)].site)] = a.normal[static_cast<std::size_t>(k)];
    return true;
  }

 private:
  const Model& m_;
  InsertionStats& stats_;
};

}  // namespace

namespace {
// The problem's springs, support and contacts into sp (step_problem without
// the frozen friction); sp's entries beyond its counts are left as they were.
void contacts_problem(const Model& m, const Kinds& kinds, double z_s, const Eigen::Vector3d& at,
                      const Solution& prev, StepStart* start, SiteBits only, StepProblem& sp) {
  const RowInsertionProblem& p = m.p;
  const double lc = p.compliance.lc;
  sp.contacts = sp.frozen = 0;
  sp.kx = p.compliance.kx;
  sp.ktheta = p.compliance.ktheta;
  sp.eps0 = p.error.eps0;
  sp.theta0 = p.error.theta0;
  sp.z_s = z_s;
  sp.length_scale = m.length_scale + lc;
  sp.force_scale = m.force_scale;
  if (start) start->deflection = m.deflection_of(at);
  for (std::size_t i = 0; i < m.n; ++i) {
    if (kinds[i] == ChamferKind::Open || !only.contains(i)) continue;
    const auto k = static_cast<std::size_t>(sp.contacts++);
    sp.contact[k] = m.line(at, i, kinds[i]);
    if (start && prev.active.contains(i)) {
      start->active |= 1u << k;
      start->normal[k] = prev.normal[i];
    }
  }
}

void freeze_friction(const Model& m, const Solution& prev, StepProblem& sp) {
  const FrozenFrictionSet fr = frozen_friction(m, prev);
  for (std::size_t j = 0; j < fr.size; ++j)
    sp.friction[static_cast<std::size_t>(sp.frozen++)] = {fr.item[j].p_P + Eigen::Vector2d(0, m.p.compliance.lc),
                                                          fr.item[j].force};
}
}  // namespace

StepProblem step_problem(const Model& m, const Kinds& kinds, double z_s, const Eigen::Vector3d& at,
                         const Solution& prev, StepStart* start, SiteBits only) {
  StepProblem sp;
  contacts_problem(m, kinds, z_s, at, prev, start, only, sp);
  freeze_friction(m, prev, sp);
  return sp;
}

double stability_margin(const Model& m, const Solution& sol, const Kinds& kinds, const Solution& prev) {
  // Only the loaded contacts enter the reduced Hessian (insertion_step.hpp): the active sites'.
  StepProblem& sp = m.margin_problem;  // not a fresh one: its 64 zeroed entries were a third of this
  contacts_problem(m, kinds, m.support_point(sol.q).y(), sol.q, prev, nullptr, sol.active, sp);
  std::array<double, kMaxStepSites> normal;  // [0, sp.contacts) read (not zeroed)
  for (int k = 0; k < sp.contacts; ++k)
    normal[static_cast<std::size_t>(k)] = sol.normal[static_cast<std::size_t>(sp.contact[static_cast<std::size_t>(k)].site)];
  freeze_friction(m, prev, sp);
  return reduced_hessian_min(sp, m.deflection_of(sol.q), normal);
}

std::unique_ptr<StageOne> make_active_set_stage(const Model& m, InsertionStats& stats) {
  return std::make_unique<ActiveSetStage>(m, stats);
}

}  // namespace dualpeg::insertion
