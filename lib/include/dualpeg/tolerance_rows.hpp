// dualpeg — tolerance studies of a row of pegs (issue 23): any number of pegs
// whose axes and radii, holes' axes and radii, friction and depth are drawn
// from laws (tolerance_laws.hpp), each sample's parts judged by the exact
// kinematics of row.hpp. Geometry only: no robot error, no insertion.
//
// What one sample means (docs/tolerance.md "Rows of pegs"):
//   • Its parts are drawn and checked as a row (row.hpp: validate): parts that
//     cannot be assembled — a peg not thinner than its hole, overlapping pegs
//     or holes, pegs that do not fit untilted — are `does-not-enter` (reason
//     "parts"), as the two-peg study's parts that cannot be made or do not fit.
//   • Otherwise, at the sample's depth l and for each tilt sign, the state
//     reached at the largest tilt (row.hpp: largest_tilt, state_reached) and
//     whether its touching sites can wedge (state_wedging, no witness) — what
//     `dualpeg states --parts` and `wedge --parts` say of those parts at l.
//   • Outcomes: `wedges` (the state of a tilt sign can wedge: some tilt the
//     robot may reach wedges the parts at l), `two-point` (a tilt sign ends in
//     a contact that closes the fit, and neither state can wedge),
//     `no-two-point` (at both signs the tilt is bounded only by a tip corner
//     leaving its hole or the 1.4 rad search limit), `does-not-enter`. The
//     failure is does-not-enter or wedges.
//
// Inputs, in stream order (their Philox positions, tolerance.hpp's rule): for
// N pegs, peg1.x, peg1.r, …, pegN.x, pegN.r, hole1.x, hole1.R, …, holeN.x,
// holeN.R, mu, depth. Sample i is a pure function of (seed, i): threads and
// any split of the indices give the same tally (integer counts only).
//
// Typical use:
//   RowStudy st = ...;                  // io::parse_any_study_toml reads one
//   RowTally t = run(st, 1, 0, 100000, 2);
//   RowSummary s = summarise(st, t);
//   s.outcomes[index(RowOutcome::Wedges)].wilson95
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "dualpeg/row.hpp"
#include "dualpeg/tolerance.hpp"

namespace dualpeg {

inline constexpr int kMaxRowInputs = 4 * kMaxPegs + 2;

struct RowStudy {
  std::string name;
  int pegs = 0;
  // 4·pegs + 2 laws in stream order (row_input_name). Radii, not diameters.
  std::vector<Distribution> inputs;
  std::uint64_t samples = 100000;  // defaults for the CLI
  std::uint64_t seed = 1;

  // Stream positions of each input.
  std::size_t peg_x(int i) const { return static_cast<std::size_t>(2 * i); }
  std::size_t peg_r(int i) const { return static_cast<std::size_t>(2 * i + 1); }
  std::size_t hole_x(int i) const { return static_cast<std::size_t>(2 * pegs + 2 * i); }
  std::size_t hole_R(int i) const { return static_cast<std::size_t>(2 * pegs + 2 * i + 1); }
  std::size_t mu() const { return static_cast<std::size_t>(4 * pegs); }
  std::size_t depth() const { return static_cast<std::size_t>(4 * pegs + 1); }
};
// A study of `pegs` pegs with every input fixed at 0 (to be filled).
RowStudy row_study(int pegs);
// "peg2.r", "hole3.x", "mu", "depth": the name of stream position k.
std::string row_input_name(int k, int pegs);

// Throws InputError whose field is the input's name ("peg2.r", "mu"; "peg"
// for the count): pegs outside [1, kMaxPegs], samples outside [1, 2^53],
// an invalid law, a radius, μ or the depth that its law can draw ≤ 0, and —
// when no axis or radius has spread — parts that cannot be assembled
// (validate(Row)'s refusal, its field kept).
void validate(const RowStudy& st);

// One sample's drawn inputs (value, and the decile floor(10·u) for the sensitivity).
struct RowSample {
  std::array<double, kMaxRowInputs> value{};
  std::array<std::uint8_t, kMaxRowInputs> bin{};
};
RowSample draw(const RowStudy& st, std::uint64_t seed, std::uint64_t sample);
// The sample's parts into `row` (its vectors reused: no allocation once sized).
void sample_row(const RowStudy& st, const RowSample& in, Row& row);

enum class RowOutcome { DoesNotEnter, NoTwoPoint, TwoPoint, Wedges };
inline constexpr int kRowOutcomes = 4;
inline constexpr std::array<RowOutcome, kRowOutcomes> kAllRowOutcomes = {
    RowOutcome::DoesNotEnter, RowOutcome::NoTwoPoint, RowOutcome::TwoPoint, RowOutcome::Wedges};
// "does-not-enter", "no-two-point", "two-point", "wedges".
std::string_view outcome_name(RowOutcome o);
inline int index(RowOutcome o) { return static_cast<int>(o); }

// The state reached at one tilt sign.
struct RowTiltOutcome {
  TiltLimit limit = TiltLimit::Contact;
  RowSiteSet active;
  bool can_wedge = false;
};
struct RowSampleResult {
  RowOutcome outcome = RowOutcome::DoesNotEnter;
  std::array<RowTiltOutcome, 2> tilts;  // [0] tilt "+", [1] tilt "−" (when the parts enter)
};
// The outcome of one sample's parts (see the file comment). Never throws for
// the parts (they are an outcome). The row is validated once, here; the two
// largest tilts take it as valid (row.hpp: largest_tilt_of_valid).
RowSampleResult evaluate(const Row& row, Friction f, double depth);

// Counts only, so that merging is exact (any split of the samples gives the same tally).
struct RowTally {
  std::uint64_t samples = 0;
  std::array<std::uint64_t, kRowOutcomes> outcomes{};
  // Per tilt sign ([0] "+"): how the largest tilt ended (index(TiltLimit)),
  // how many states can wedge, and the states reached by their site sets
  // (RowSiteSet::bits → {count, of which can wedge}).
  struct Tilt {
    std::array<std::uint64_t, 3> limits{};
    std::uint64_t wedges = 0;
    std::map<std::uint64_t, std::array<std::uint64_t, 2>> states;
    friend bool operator==(const Tilt&, const Tilt&) = default;
  };
  std::array<Tilt, 2> tilts;
  // by_bin[input][decile][outcome], for the inputs with spread (zero for the others).
  std::vector<std::array<std::array<std::uint64_t, kRowOutcomes>, kBins>> by_bin;

  static RowTally of(const RowStudy& st);
  void add(const RowSampleResult& r, const RowSample& in, const RowStudy& st);
  void merge(const RowTally& other);  // throws InputError for another input count
  friend bool operator==(const RowTally&, const RowTally&) = default;
};

// Samples [first, end) on `threads` threads, as tolerance.hpp's run (the
// same checks; progress from the calling thread when given).
RowTally run(const RowStudy& st, std::uint64_t seed, std::uint64_t first, std::uint64_t end,
             int threads = 1, const Progress& progress = {});

struct RowOutcomeRate {
  RowOutcome outcome;
  std::uint64_t count = 0;
  double probability = 0;
  Interval wilson95;
};
// The sensitivity of one input with spread, as tolerance.hpp's InputSensitivity
// (first_order_index over its decile counts).
struct RowInputSensitivity {
  int input = 0;               // stream position
  double failure = 0;          // Y = does-not-enter or wedges
  std::array<double, kRowOutcomes> by_outcome{};
  struct Bin {
    double lo = 0, hi = 0;
    std::uint64_t samples = 0;
    std::array<std::uint64_t, kRowOutcomes> outcomes{};
  };
  std::array<Bin, kBins> bins;
};
struct RowSummary {
  std::uint64_t samples = 0;
  std::array<RowOutcomeRate, kRowOutcomes> outcomes;
  RowOutcomeRate failure;                      // does-not-enter + wedges
  std::array<RowOutcomeRate, 2> tilt_wedges;   // per tilt sign: its state can wedge
  std::vector<RowInputSensitivity> sensitivity;  // by failure, largest first
};
RowSummary summarise(const RowStudy& st, const RowTally& t);
// does-not-enter + wedges.
std::uint64_t row_failures(const std::array<std::uint64_t, kRowOutcomes>& counts);

}  // namespace dualpeg
