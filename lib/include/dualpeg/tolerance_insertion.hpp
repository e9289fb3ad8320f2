// dualpeg — the insertion of a tolerance study's sample: the bridge from
// tolerance.hpp (dualpeg::model) to the quasi-static insertion of
// insertion.hpp (dualpeg::solvers), kept apart so that the model layer links
// no solver.
//
// What it is for: a study with a [compliance] asks, per drawn sample, whether
// the robot's push through that compliance gets the parts to the target depth,
// and with what force. tolerance.hpp's run() takes the answer as an
// InsertionModel; this header supplies it.
//
// Typical use:
//   Study st = ...;                       // st.compliance set
//   Tally t = run(st, seed, 0, n, threads, {}, {}, insertion_model());
//
// The problem of sample `in` (insertion.hpp: InsertionProblem):
//   g      = (μ, r1, r2, Sp, Sh) of the sample; holes (R1, R2) of the sample
//   chamfer, compliance (Kx, Kθ, Lc), steps: the study's StudyCompliance
//   error  = (ε0, θ0) of the sample; depth_max = the sample's target depth.
// Verdicts: the problem's own validation (parts.hpp, chamfer.hpp, the lateral
// error beyond chamfer + clearance, a sharp mouth the tilted tips are not yet
// below at the target depth) refusing it → does-not-enter (the study-wide
// fields were checked by validate(Study) first, so what is left is the
// sample's parts and placement); insert() → inserted / jammed / wedged with
// its peak F_z and final depth; any exception from insert() itself (a
// SolverError, or an inconsistent intermediate the solver reports) →
// solver-failed, counted and reported.
//
// Threads: the insertions of a study's samples run on all of run()'s threads
// at once. Ipopt's linear solver as packaged (sequential MUMPS 5.5) is not
// thread-safe, so its solves inside insert() take turns (one lock,
// lib/src/ipopt_lock.hpp); each sample's answer depends on that sample alone,
// so a study's report is the same for any thread count and shard split.
#pragma once

#include "dualpeg/insertion.hpp"
#include "dualpeg/tolerance.hpp"

namespace dualpeg {

// The insertion problem of one sample (see the file comment); st.compliance
// must be set.
InsertionProblem sample_insertion_problem(const Study& st, const SampleInputs& in);

// The verdict and peak force of one sample (never throws for the sample).
SampleInsertion insert_sample(const Study& st, const SampleInputs& in);

// insert_sample as the InsertionModel run() takes.
InsertionModel insertion_model();

}  // namespace dualpeg
