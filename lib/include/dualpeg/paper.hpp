// dualpeg — the paper's closed forms, EXACTLY AS PRINTED.
//
// These are what the checker judges; they are never used to compute the
// model's answers. Transcribed from "Jamming Diagram of Dual Pegs" with its
// typos kept (see derivations/ for every step and verify/ for the verdicts).
// All are for tilt "+"; the paper gets the other tilt by negating the
// intercept (§2.2: "c changes to −λ, the rest stays the same").
// Sections 2.2–2.5 assume equal pegs: they use r = (r1 + r2)/2 and d = 2r.
#pragma once

#include "dualpeg/equilibrium.hpp"

namespace dualpeg::paper {

// A printed line Y = m·X + c, or the vertical X = x of eq. (3).
struct PrintedLine {
  bool vertical = false;
  double slope = 0, intercept = 0, x = 0;
};

PrintedLine eq3(const Geometry& g);                     // Fx/Fz = −1/μ
PrintedLine eq7(const Geometry& g);                     // two-point inner
PrintedLine eq11(const Geometry& g);                    // two-point outer
PrintedLine eq15(const Geometry& g, double k);          // three-point outer
PrintedLine eq19(const Geometry& g, double k);          // three-point inner
PrintedLine eq23(const Geometry& g, double k, double q);  // four-point
// The printed line of a mode, by its equation (dispatches to the above).
PrintedLine printed_line(Mode m, const Geometry& g, ForceRatios kq);
// The paper's rule for the other tilt (§2.1: "opposite sign"; §2.2: "c becomes
// −λ, the rest stays"): the vertical X = x becomes X = −x, the intercept flips.
PrintedLine printed_other_tilt(const PrintedLine& line);

// The α, β, γ, ζ printed under the diagrams of sections 2.4, 2.5 and 2.6.
struct Greek {
  double alpha, beta, gamma, zeta;
};
Greek greek_2_4(const Geometry& g, double k);
Greek greek_2_5(const Geometry& g, double k);
Greek greek_2_6(const Geometry& g, double k, double q);
// Throws InputError for a mode without printed α … ζ (one- and two-point).
Greek printed_greek(Mode m, const Geometry& g, ForceRatios kq);

}  // namespace dualpeg::paper
