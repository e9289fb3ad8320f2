// dualpeg verify — the numeric cross-check of the closed forms.
//
// Every closed-form line (steps with closed_form = true: eq. 3, 7, 11, 15, 19,
// 23) and every α, β, γ, ζ (definitions with meaning value / intercept /
// x-crossing) is evaluated on random valid geometries and force ratios and
// compared with lib's numeric model (mode_line): the print, the checker's own
// derived form, and lib/paper.hpp's transcription of the print. The other
// tilt's line quantities (definitions with tilt = "-", e.g. §2.2's c = −λ) are
// compared with the numeric "−" line and paper.hpp's printed_other_tilt.
//
// The samples are drawn in fixed blocks of 2^16, each from its own generator
// seeded with (seed, block), and shared by the sections with the same kind of
// pegs; sampling, the model lines and the comparisons run on `threads`
// contiguous chunks (std::thread). The result does not depend on `threads`.
//
// Typical use:
//   report.numeric = cross_check(files, report, 10000);
//   report.numeric = cross_check(files, report, 1000000, kCrossCheckSeed, 2);  // 2 threads
#pragma once

#include <cstdint>

#include "dualpeg/verify/checker.hpp"

namespace dualpeg::verify {

inline constexpr std::uint64_t kCrossCheckSeed = 20240601;

// Valid geometries: μ ∈ [0.05, 1], l ∈ [0.1, 40], r ∈ [0.5, 10] (equal pegs,
// or r1, r2 independent for §2.6), Sp = r1 + r2 + [0, 50], k, q = 10^[−2, 2].
std::vector<NumericResult> cross_check(const std::vector<SectionFile>& files,
                                       const CheckReport& report, long samples = 10000,
                                       std::uint64_t seed = kCrossCheckSeed, int threads = 1);

}  // namespace dualpeg::verify
