#include "dualpeg/tolerance_insertion.hpp"

#include <exception>

#include "dualpeg/errors.hpp"

namespace dualpeg {

InsertionProblem sample_insertion_problem(const Study& st, const SampleInputs& in) {
  const StudyCompliance& c = st.compliance.value();
  InsertionProblem p;
  p.parts.sp = in[Input::Sp];
  p.parts.sh = in[Input::Sh];
  p.parts.r1 = in[Input::R1Peg];
  p.parts.r2 = in[Input::R2Peg];
  p.friction = {in[Input::Mu]};
  p.holes = {in[Input::R1Hole], in[Input::R2Hole]};
  p.chamfer = {c.chamfer_width, c.chamfer_angle};
  p.compliance = {c.kx, c.ktheta, c.lc};
  p.error = {in[Input::Eps0], in[Input::Theta0]};
  p.depth_max = in[Input::Depth];
  p.steps = c.steps;
  return p;
}

SampleInsertion insert_sample(const Study& st, const SampleInputs& in) {
  const InsertionProblem p = sample_insertion_problem(st, in);
  SampleInsertion out;
  try {
    validate(p);
  } catch (const InputError&) {
    out.verdict = InsertionVerdict::DoesNotEnter;
    return out;
  }
  try {
    // Samples run on every thread at once: only the Ipopt solves inside take
    // turns (ipopt_lock.hpp), so the answer is the same for any thread count.
    // The sample's outcome, depth and peak force only: no step records.
    InsertionOptions opt;
    opt.record_steps = false;
    const InsertionResult r = insert(p, opt);
    out.verdict = r.outcome == InsertionOutcome::Inserted ? InsertionVerdict::Inserted
                  : r.outcome == InsertionOutcome::Jammed ? InsertionVerdict::Jammed
                                                          : InsertionVerdict::Wedged;
    out.peak_force = r.peak_fz;
    out.depth = r.depth;
  } catch (const std::exception&) {
    out.verdict = InsertionVerdict::SolverFailed;
  }
  return out;
}

InsertionModel insertion_model() { return &insert_sample; }

}  // namespace dualpeg
