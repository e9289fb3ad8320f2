// dualpeg — tolerance analysis at scale: how often a batch of real parts fails
// to enter, or reaches a two-point contact that can wedge (or jam under the
// robot's wrench), when every dimension, the friction and the robot's error
// are drawn from distributions.
//
// What it is for: a designer of a dual-pin fixture, a connector or a doweled
// joint knows tolerances, not exact parts. A Study gives each input as a fixed
// value or a distribution; run() draws samples, evaluates each one with the
// exact kinematics of states.hpp, and returns a Tally of counts from which the
// outcome probabilities (Wilson 95 % intervals), the depth distribution and the
// sensitivity ranking follow (summarise()).
//
// Typical use:
//   Study st;                                       // or the CLI's TOML reader
//   st.input(Input::Sp) = Distribution::normal(30.0, 0.01 / 3);
//   ...
//   Tally t = run(st, /*seed=*/1, /*first=*/0, /*end=*/100000, /*threads=*/2);
//   Summary s = summarise(st, t);
//   s.outcomes[index(Outcome::Wedges)].wilson95   // {lo, hi}
//   // With a compliance (each sample also runs the insertion):
//   st.compliance = StudyCompliance{...};         // kx, ktheta, lc, chamfer, force_max, ...
//   t = run(st, 1, 0, 1000, 1, {}, {}, insertion_model());  // tolerance_insertion.hpp
//   summarise(st, t).verdicts[index(InsertionVerdict::Jammed)].wilson95
//
// Reproducibility (the design, not an accident): sample i draws its inputs from
// Philox4x32-10 (Salmon et al., "Parallel random numbers: as easy as 1, 2, 3",
// SC'11) keyed by the seed with the counter (i, input block), so sample i is the
// same whichever run, shard or thread evaluates it, and a Tally holds only
// integer counts and exact minima/maxima: merging tallies of any split of the
// indices gives the result of one run bit for bit. Each input has its own
// stream position, so two studies that differ in one input's spread draw the
// same numbers for every other input (common random numbers: "what does halving
// the pitch tolerance buy" is a paired comparison).
//
// Definitions used for every sample (docs/tolerance.md):
//   • Kinematics: the robot holds the tilt θ0 (angularly stiff); laterally the
//     walls guide the pegs (one-point contact slides them across), so at tilt
//     θ0 the pegs stop where the fit interval of states.hpp closes: the
//     "first two-point contact" is forming_depth(g, h, θ0) — its depth and its
//     touching sites. It does not depend on ε0.
//   • ε0 decides entry: at the entry depth l_e, where both pegs' tip corners are
//     just below the mouth plane (l_e = sin|θ0|·(Sp/2 + r of the rising peg)),
//     the offset ε0 must lie in the fit interval at (l_e, θ0), widened on both
//     sides by the study's `capture` (the lateral error a lead-in and the
//     robot's lateral compliance absorb; 0 = sharp mouths).
//   • Outcomes: does-not-enter (parts that do not fit even untilted, ε0 outside
//     the entry window, or a tilt that gets stuck before both pegs are in);
//     inserted (the target depth is reached before any two-point contact, θ0 = 0
//     included); wedges (two-point contact before the target depth whose
//     touching sites can hold a self-balanced set of forces inside their
//     friction cones); jams (only with a wrench: the contact cannot wedge but
//     the applied wrench (X, Y) is on the jam side of the state's sliding line
//     or beyond |X| = 1/μ, paper's small-angle model, states.hpp: state_line);
//     two-point (the contact forms, cannot wedge, and slides under the wrench
//     or no wrench is given).
//   • Wedging-free depth of an entering sample: the two-point depth when it
//     wedges, the target depth otherwise — how deep the parts go without a
//     state that no applied wrench can cure.
//   • With a compliance (Study::compliance, the study file's [compliance]):
//     each sample also runs the quasi-static insertion of insertion.hpp — the
//     study's chamfer and support, the sample's parts, μ, ε0 and θ0, to the
//     sample's target depth — and gets an insertion outcome (InsertionVerdict:
//     does-not-enter, inserted, jammed, wedged, or solver-failed, counted,
//     never dropped) and its peak insertion force. The model (dualpeg::model)
//     does not link the solvers: run() takes the insertion as an
//     InsertionModel, which tolerance_insertion.hpp (dualpeg::solvers)
//     supplies.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "dualpeg/parts.hpp"
#include "dualpeg/states.hpp"
#include "dualpeg/tolerance_laws.hpp"

namespace dualpeg {

// ---------------------------------------------------------------- the study

// The inputs, in stream order (each has its own Philox words, see above).
enum class Input { Sp, Sh, R1Peg, R2Peg, R1Hole, R2Hole, Mu, Eps0, Theta0, Depth, WrenchX, WrenchY };
inline constexpr int kInputs = 12;
// The study-file keys: "sp", "sh", "r1", "r2", "R1", "R2", "mu", "eps0",
// "theta0", "depth", "X", "Y".
std::string_view input_key(Input i);
// A readable name with units: "peg pitch Sp", ..., "angular error theta0 (rad)".
std::string_view input_title(Input i);
inline int index(Input i) { return static_cast<int>(i); }

// The [compliance] of a study: the insertion each sample runs (insertion.hpp).
// Fixed values, not laws: they are the design under study. The peak-force
// histogram's bins are fixed here, before any sampling, so that tallies of
// any split of the samples add up exactly: `force_bins` equal bins over
// [0, force_max], and a count of the peaks above force_max (never clamped
// into the last bin).
struct StudyCompliance {
  double kx = 0, ktheta = 0, lc = 0;  // insertion.hpp: Compliance (> 0, > 0, >= 0)
  double chamfer_width = 0;           // chamfer.hpp: Chamfer::width (>= 0)
  double chamfer_angle = 0.7853981633974483;  // rad from the hole axis (0 < α < π/2), default 45°
  int steps = 100;                    // depth steps of each insertion, 1 .. 100000
  double force_max = 0;               // upper end of the peak-force histogram, > 0
  int force_bins = 50;                // 1 .. 10000
  friend bool operator==(const StudyCompliance&, const StudyCompliance&) = default;
};

struct Study {
  std::string name;
  std::array<Distribution, kInputs> inputs;  // by index(Input)
  double capture = 0;          // lateral error absorbed at entry (lead-in + compliance), ≥ 0
  bool has_wrench = false;     // X, Y given: jams is an outcome
  int depth_bins = 100;        // histogram of the two-point depth over [0, max target depth]
  std::uint64_t samples = 100000;  // defaults for the CLI
  std::uint64_t seed = 1;
  std::optional<StudyCompliance> compliance;  // each sample also runs the insertion

  Distribution& input(Input i) { return inputs[static_cast<std::size_t>(index(i))]; }
  const Distribution& input(Input i) const { return inputs[static_cast<std::size_t>(index(i))]; }
  // The histogram's upper end: the largest target depth the study can draw.
  double depth_range() const { return input(Input::Depth).high(); }
};

// Throws InputError naming the field (its study key) for samples outside
// [1, kMaxSamples] (parse.hpp: the one range of sample counts), an invalid law, a
// depth that can be ≤ 0, μ that can be ≤ 0, radii that can be ≤ 0, capture < 0,
// depth_bins outside [1, 10000], and — when every geometry input is fixed —
// parts that cannot be inserted at all (parts.hpp: validate(g, h)). With a
// compliance, "compliance.<field>: ..." for kx, ktheta ≤ 0, lc < 0, a chamfer
// width < 0 or one that leaves no wall between the holes for some drawable
// parts (2W ≥ Sh − R1 − R2 at the laws' ends), an angle outside (0°, 90°),
// steps, force_max ≤ 0, force_bins; and "theta0: ..." when the tilt can reach
// the insertion model's limit |θ0| < 0.2 rad.
void validate(const Study& st);

// ---------------------------------------------------------------- random stream

// Philox4x32-10: the 128-bit block for counter ctr and key key (Random123's
// reference algorithm; known-answer vectors in tests/tolerance).
std::array<std::uint32_t, 4> philox4x32_10(std::array<std::uint32_t, 4> ctr,
                                           std::array<std::uint32_t, 2> key);
// The uniform in (0, 1) that sample number `sample` uses for input i: the top
// 52 bits k of words 2(i mod 2), 2(i mod 2)+1 of the Philox block (sample, i / 2)
// under key seed, as (k + 0.5)·2⁻⁵² — exact, never 0 or 1, in [2⁻⁵³, 1 − 2⁻⁵³]
// (kUniformMin, kUniformMax).
double sample_uniform(std::uint64_t seed, std::uint64_t sample, Input i);

// ---------------------------------------------------------------- one sample

enum class Outcome { DoesNotEnter, Inserted, TwoPoint, Jams, Wedges };
inline constexpr int kOutcomes = 5;
inline constexpr std::array<Outcome, kOutcomes> kAllOutcomes = {
    Outcome::DoesNotEnter, Outcome::Inserted, Outcome::TwoPoint, Outcome::Jams, Outcome::Wedges};
// "does-not-enter", "inserted", "two-point", "jams", "wedges".
std::string_view outcome_name(Outcome o);
inline int index(Outcome o) { return static_cast<int>(o); }

// Why a sample does not enter.
enum class NoEntry { None, Parts, Offset, Tilt };
inline constexpr int kNoEntryReasons = 3;  // Parts, Offset, Tilt
// "parts" (do not fit even untilted, or cannot be made: R ≤ r, Sp < r1 + r2,
// overlapping holes), "offset" (ε0 outside the entry window), "tilt" (stuck
// before both pegs are in their holes).
std::string_view no_entry_name(NoEntry r);

// The drawn inputs of one sample (radii, not diameters).
struct SampleInputs {
  std::array<double, kInputs> value{};
  std::array<std::uint8_t, kInputs> bin{};  // decile of the draw (floor(10·u)), 0 for fixed inputs
  double operator[](Input i) const { return value[static_cast<std::size_t>(index(i))]; }
};
SampleInputs draw(const Study& st, std::uint64_t seed, std::uint64_t sample);
// A sample's parts: its geometry (μ its friction, l its target depth) and holes.
Geometry sample_geometry(const SampleInputs& in);
Holes sample_holes(const SampleInputs& in);
// draw() for any number of laws: value[k] = laws[k].quantile(u_k) and bin[k] =
// floor(10·u_k) with u_k the stream's uniform at position k (sample_uniform's
// rule, k for index(i)); a fixed law gives its value and bin 0. An odd count's
// last law takes the first half of its block. value and bin hold laws.size()
// entries.
void draw_laws(std::span<const Distribution> laws, std::uint64_t seed, std::uint64_t sample,
               std::span<double> value, std::span<std::uint8_t> bin);

// The insertion outcome of a sample (with a compliance; see the file comment).
enum class InsertionVerdict { DoesNotEnter, Inserted, Jammed, Wedged, SolverFailed };
inline constexpr int kInsertionVerdicts = 5;
inline constexpr std::array<InsertionVerdict, kInsertionVerdicts> kAllInsertionVerdicts = {
    InsertionVerdict::DoesNotEnter, InsertionVerdict::Inserted, InsertionVerdict::Jammed,
    InsertionVerdict::Wedged, InsertionVerdict::SolverFailed};
// "does-not-enter", "inserted", "jammed", "wedged", "solver-failed".
std::string_view verdict_name(InsertionVerdict v);
inline int index(InsertionVerdict v) { return static_cast<int>(v); }

struct SampleInsertion {
  InsertionVerdict verdict = InsertionVerdict::DoesNotEnter;
  double peak_force = 0;  // the largest insertion force F_z of the run (inserted, jammed, wedged)
  double depth = 0;       // where the run ended (idem)
  bool has_force() const {
    return verdict == InsertionVerdict::Inserted || verdict == InsertionVerdict::Jammed ||
           verdict == InsertionVerdict::Wedged;
  }
};
// The insertion of one sample's inputs under the study's compliance
// (tolerance_insertion.hpp: insertion_model()). Must not throw for a sample's
// parts or a solver failure: those are verdicts.
using InsertionModel = std::function<SampleInsertion(const Study&, const SampleInputs&)>;

struct SampleResult {
  Outcome outcome = Outcome::DoesNotEnter;
  NoEntry no_entry = NoEntry::None;
  bool two_point = false;     // a two-point contact forms before the target depth
  double depth = 0;           // its depth (when two_point)
  SiteSet active;             // its touching sites (when two_point)
  bool can_wedge = false;     // (when two_point)
  double wedging_free_depth = 0;  // entering samples (see the file comment)
  std::optional<SampleInsertion> insertion;  // with a compliance
};
// Evaluates one sample by the definitions of the file comment. Never throws
// for a sample's parts (they are an outcome); throws SolverError only when the
// kinematics contradict themselves (a bug).
SampleResult evaluate(const Study& st, const SampleInputs& in);

// Whether the touching sites at the pose can wedge, on their exact contacts
// (site_state: points and normals of the tilted parts): wedging.hpp's
// two-contact closed form for two sites (the hot path, no LP), its exact LP
// (wedging_possible) for three or more. Friction μ = g.mu at every contact.
// The same decision as state_wedging(g, h, pose, active, false).result.possible
// (state_wedging.hpp; tested equal) without its named contacts' allocations.
bool sites_can_wedge(const Parts& g, const Holes& h, Friction f, const Pose& pose, SiteSet active);

// ---------------------------------------------------------------- counts

inline constexpr int kBins = 10;  // decile bins of each input, for the sensitivity

// Everything a run keeps: integer counts and exact extremes, so that merging is
// exact and associative (any split of the samples gives the same Tally).
struct Tally {
  std::uint64_t samples = 0;
  std::array<std::uint64_t, kOutcomes> outcomes{};
  std::array<std::uint64_t, kNoEntryReasons> no_entry{};
  // Histograms over [0, Study::depth_range()] in Study::depth_bins bins (the
  // last bin closed): the two-point depth of the samples that wedge, of those
  // that do not, and the target depth of the entering samples that do not wedge
  // (the wedging-free depth is wedges + not_wedging_target).
  std::vector<std::uint64_t> depth_wedges, depth_no_wedge, depth_target;
  std::uint64_t two_points = 0;                 // samples with a two-point contact
  double two_point_min = 0, two_point_max = 0;  // exact, over those samples (when any)
  // by_bin[input][decile][outcome]
  std::array<std::array<std::array<std::uint64_t, kOutcomes>, kBins>, kInputs> by_bin{};
  // With a compliance (all zero / empty without): the insertion verdicts, the
  // peak force in StudyCompliance::force_bins bins over [0, force_max] (the
  // last bin closed) with the peaks above force_max counted apart, its exact
  // extremes over the samples that have one, and the verdicts by input decile.
  std::array<std::uint64_t, kInsertionVerdicts> verdicts{};
  std::vector<std::uint64_t> peak_force;
  std::uint64_t peak_force_over = 0, forces = 0;
  double peak_force_min = 0, peak_force_max = 0;
  std::array<std::array<std::array<std::uint64_t, kInsertionVerdicts>, kBins>, kInputs> verdict_by_bin{};

  explicit Tally(int depth_bins = 0, int force_bins = 0);
  // The empty tally of a study (its histogram sizes).
  static Tally of(const Study& st);
  void add(const SampleResult& r, const SampleInputs& in, const Study& st);
  // Adds another tally of the same study (throws InputError for a different
  // histogram size).
  void merge(const Tally& other);
  // Throws InputError "tally.KEY: ..." unless the counts are what add() can
  // produce from `samples` samples of the study (a tally read from a file):
  // every count at most samples; the outcomes add up to samples; the no-entry
  // reasons to does-not-enter; the two-point counts, the depth histograms and
  // each spread input's decile counts to their outcomes (a fixed input's are
  // 0); jams only with a wrench; the extremes finite, min <= max, inside the
  // histogram's range and in its lowest and highest non-empty bins (0 when no
  // sample has one); with a compliance the same of the verdicts, forces and
  // peak-force histogram (peaks above force_max counted apart).
  void check(const Study& st) const;
  friend bool operator==(const Tally&, const Tally&) = default;
};

// Evaluates samples [first, end) (at most kMaxSamples of them, parse.hpp) with
// `threads` threads (≥ 1) and returns their
// tally. progress(done, total) is called from the calling thread now and then
// when given. each(index, inputs, result) is called for every sample in index
// order when given (the CLI's per-sample CSV); it makes the run keep the
// results in memory. A study with a compliance needs `insertion` (InputError
// "compliance: ..." without it); it is called once per sample, from the
// worker threads (it must be thread-safe).
using Progress = std::function<void(std::uint64_t done, std::uint64_t total)>;
using EachSample =
    std::function<void(std::uint64_t index, const SampleInputs&, const SampleResult&)>;
Tally run(const Study& st, std::uint64_t seed, std::uint64_t first, std::uint64_t end,
          int threads = 1, const Progress& progress = {}, const EachSample& each = {},
          const InsertionModel& insertion = {});

// The indices of shard i of n over `samples`: [⌊i·samples/n⌋, ⌊(i+1)·samples/n⌋).
struct IndexRange {
  std::uint64_t first = 0, end = 0;
};
IndexRange shard_range(std::uint64_t samples, std::uint64_t i, std::uint64_t n);

// ---------------------------------------------------------------- statistics

// The Wilson score interval for k successes in n trials at z (Wilson 1927;
// z = 1.959963984540054 for 95 %): centre (p̂ + z²/2n)/(1 + z²/n), half-width
// z/(1 + z²/n)·√(p̂(1 − p̂)/n + z²/4n²), computed without cancellation (k = 0
// gives lo = 0 and k = n gives hi = 1 exactly). n = 0 gives [0, 1].
struct Interval {
  double lo = 0, hi = 1;
};
Interval wilson(std::uint64_t k, std::uint64_t n, double z = 1.959963984540054);

// The failures among outcome counts (does-not-enter + jams + wedges) and
// among insertion verdict counts (does-not-enter + jammed + wedged).
std::uint64_t outcome_failures(const std::array<std::uint64_t, kOutcomes>& counts);
std::uint64_t insertion_failures(const std::array<std::uint64_t, kInsertionVerdicts>& counts);

struct OutcomeRate {
  Outcome outcome;
  std::uint64_t count = 0;
  double probability = 0;
  Interval wilson95;
};
struct VerdictRate {
  InsertionVerdict verdict;
  std::uint64_t count = 0;
  double probability = 0;
  Interval wilson95;
};

// The sensitivity of one input: the first-order (main-effect) index of an
// outcome indicator Y on the input, Var(E[Y | decile of X]) / Var(Y),
// estimated from the decile counts (the correlation ratio η², Pearson 1903),
// minus its expectation (B − 1)/(N − 1) when Y does not depend on X and
// rescaled, like an adjusted R²; 0 when Y does not vary. Why binned rates and
// not a logistic fit: the outcomes are discontinuous and often non-monotone in
// an input (the pitch mismatch Sp − Sh matters by its magnitude, so the jam
// rate is U-shaped in Sp) where a logistic fit on the standardised input sees
// no slope; the decile counts are exact integers, so partial results merge.
struct InputSensitivity {
  Input input;
  double failure = 0;   // Y = does-not-enter or jams or wedges
  std::array<double, kOutcomes> by_outcome{};  // Y = that outcome
  // With a compliance: Y = the insertion does not reach the target depth
  // (does-not-enter, jammed or wedged), and Y = each insertion verdict.
  double insertion_failure = 0;
  std::array<double, kInsertionVerdicts> by_verdict{};
  // Per decile: the input's range [lo, hi) and the samples/outcome counts there.
  struct Bin {
    double lo = 0, hi = 0;
    std::uint64_t samples = 0;
    std::array<std::uint64_t, kOutcomes> outcomes{};
    std::array<std::uint64_t, kInsertionVerdicts> verdicts{};
  };
  std::array<Bin, kBins> bins;
};

struct Summary {
  std::uint64_t samples = 0;
  std::array<OutcomeRate, kOutcomes> outcomes;
  std::array<std::uint64_t, kNoEntryReasons> no_entry{};
  OutcomeRate failure;   // does-not-enter + jams + wedges
  // Quantiles of the wedging-free depth over the entering samples, from its
  // histogram (linear inside a bin: good to one bin width, `resolution`).
  std::vector<std::pair<double, double>> wedging_free_quantiles;  // (p, depth)
  double resolution = 0;
  // With a compliance: the insertion verdicts' rates, and the insertion
  // failure (does-not-enter + jammed + wedged; solver-failed samples are
  // counted in `samples` and reported, not called a failure of the parts).
  std::array<VerdictRate, kInsertionVerdicts> verdicts;
  VerdictRate insertion_failure;
  // Sorted by `failure` (with a compliance: by `insertion_failure`), largest
  // first; only inputs with spread.
  std::vector<InputSensitivity> sensitivity;
};
Summary summarise(const Study& st, const Tally& t);

// The sensitivity's estimate (InputSensitivity): the adjusted first-order
// index of an indicator from its decile counts, n_b samples in decile b of
// which k_b have Y = 1; 0 when Y does not vary. Also for rows (tolerance_rows.hpp).
double first_order_index(const std::array<std::uint64_t, kBins>& n_b,
                         const std::array<std::uint64_t, kBins>& k_b);
// Decile b's range [lo, hi) of a law: its quantiles at b/10 and (b + 1)/10,
// the law's ends for the first and the last.
Interval decile_range(const Distribution& d, std::size_t b);

}  // namespace dualpeg
