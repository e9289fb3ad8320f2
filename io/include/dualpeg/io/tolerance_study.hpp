// dualpeg io — the tolerance study file (TOML) and the JSON of studies, tallies
// and reports of `dualpeg tolerance` (lib: tolerance.hpp).
//
// Study file (lengths in one unit, angles in rad; docs/tolerance.md):
//   name = "10 mm pins 10 h6 in 10 H7 holes"
//   samples = 100000          # defaults for --samples and --seed
//   seed = 1
//   capture = 0.0             # lateral error absorbed at entry (lead-in, compliance), >= 0
//   depth_bins = 100          # histogram of the two-point depth
//   sp = { dist = "band", nominal = 30.0, tol = 0.01, read = "normal" }   # ±t, t = 3 sd
//   sh = 30.0                                                              # fixed
//   d  = { dist = "band", nominal = 10.0, dev = [-0.009, 0.0], read = "uniform" }
//   D  = { dist = "band", nominal = 10.0, dev = [0.0, 0.015], read = "uniform" }
//   mu = { dist = "normal", mean = 0.2, sd = 0.03, truncate = [0.05, 0.5] }
//   eps0   = { dist = "uniform", lo = -0.02, hi = 0.02 }
//   theta0 = { dist = "normal", mean = 0.0, sd = 0.0005 }
//   depth  = 8.0              # the target insertion depth
//   [wrench]                  # optional: X = Fx/Fz, Y = M/(r·Fz) during the push (jams)
//   X = 0.0
//   Y = 0.0
// Each input is a number (fixed) or a table with dist = "fixed" (value),
// "normal" (mean, sd, optional truncate = [lo, hi]), "uniform" (lo, hi) or
// "band" (nominal, tol = t for ±t or dev = [lower, upper] for ISO deviations
// ei, es; read = "uniform" | "normal" (t = 3 sd); optional truncate = true for
// the normal reading). The pegs are d (both, drawn independently), d1 and d2,
// or r1 and r2; the holes D, D1 and D2, or R1 and R2. A diameter's law is
// halved to the radius's. eps0 and theta0 default to 0, the wrench to none.
//   [compliance]              # optional: each sample also runs the insertion (insertion.hpp)
//   kx = 10.0                 # lateral stiffness, > 0
//   ktheta = 1e4              # angular stiffness, > 0
//   lc = 50.0                 # compliance centre above the tips, >= 0
//   chamfer = 0.3             # chamfer width at every mouth, >= 0 (chamfer_angle = 45, degrees)
//   steps = 100               # depth steps of each insertion (1 .. 100000)
//   force_max = 5.0           # peak-force histogram [0, force_max] in force_bins = 50 bins
// The peak-force bins are fixed by the study before sampling (shards merge
// exactly); peaks above force_max are counted apart, not clamped.
// Errors: InputError "FILE:LINE: key: what is wrong".
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <variant>

#include "dualpeg/tolerance.hpp"
#include "dualpeg/tolerance_rows.hpp"

namespace dualpeg::io {

Study parse_study_toml(std::string_view text, const std::string& source_name);
Study read_study_file(const std::string& path);

// A study of a row of pegs (lib: tolerance_rows.hpp), geometry only:
//   name = "four pins"          # samples, seed as above
//   mu = { dist = "normal", mean = 0.2, sd = 0.02, truncate = [0.1, 0.3] }
//   depth = 4.0                 # a number or a law, > 0
//   [[peg]]                     # left to right; x of the axis in P, radius r
//   x = -45.0
//   r = { dist = "band", nominal = 5.0, dev = [-0.009, 0.0], read = "uniform" }
//   [[hole]]                    # one a peg, same order: x in H, radius R
//   x = { dist = "normal", mean = -45.0, sd = 0.003 }
//   R = 5.01
// Each x, r, R a number or a law table as the two-peg keys take. Refused,
// naming the key: the two-peg keys (sp, sh, d…, R1, R2, eps0, theta0,
// capture, depth_bins, [wrench]), [compliance] (insertion of rows is not yet
// available), a hole's chamfer (the geometry treats mouths as sharp);
// entries name themselves "peg2.r", "hole3.x" as row.hpp does.
using AnyStudy = std::variant<Study, RowStudy>;
// A study file of either kind: [[peg]] or [[hole]] entries make it a row study.
AnyStudy parse_any_study_toml(std::string_view text, const std::string& source_name);
// What parse_study_toml says of a row study (shards, partials, merge and Dask
// clients take studies of two pegs only, so far).
inline constexpr std::string_view kRowStudyNotHere =
    "a study of a row of pegs ([[peg]] entries) is run whole: shards, partial results, merging "
    "and Dask clients are not yet available for rows (run dualpeg tolerance STUDY --threads N, or "
    "dualpeg.tolerance(study) without a client)";
// The row study as JSON: {"name", "kind": "row", "pegs", "inputs": {"peg1.x": law, ...}}.
nlohmann::json row_study_json(const RowStudy& st);
// The report of a row study's run: study, samples, seed, outcomes with Wilson
// intervals, failure, does_not_enter, per tilt sign the limits, wedging rate and
// states reached (their sites, counts, of which can wedge), sensitivity.
nlohmann::json row_report_json(const RowStudy& st, std::uint64_t samples, std::uint64_t seed,
                               const RowTally& t, const RowSummary& s);
std::string row_report_text(const RowStudy& st, std::uint64_t samples, std::uint64_t seed,
                            const RowTally& t, const RowSummary& s);

// The study as JSON: {"name", "capture", "depth_bins", "wrench", "inputs": {key: law}}.
nlohmann::json study_json(const Study& st);

// A tally as JSON (the "tally" of a partial).
nlohmann::json tally_json(const Tally& t);

// The partial result of `tolerance --shard I/N` (docs/tolerance.md "Reproducible, and
// past one machine"): {"format": "dualpeg-tolerance-partial", "version": 1,
// "study_source", "study_toml", "samples", "seed", "shard_count", "shards":
// [I...], "tally": tally_json}.
struct Partial {
  std::string study_source, study_toml;
  Study study;  // study_toml read (partial_json writes the text, not this)
  std::uint64_t samples = 0, seed = 0, shard_count = 0;
  std::vector<std::uint64_t> shards;
  Tally tally;
};
nlohmann::json partial_json(const Partial& p);
// A partial read back, trusting nothing (`tolerance merge`): every key of the
// schema present and no other, every count a whole number in its range, the
// shards distinct and below shard_count, the study text itself a valid study,
// the tally's samples those of its shards (shard_range) and its counts
// consistent (Tally::check). Throws InputError "SOURCE: KEY: what is wrong".
Partial partial_from_json(const nlohmann::json& j, const std::string& source);

// The report of a whole run (the same for one run and for merged shards):
// study, samples, seed, outcomes with Wilson intervals, no-entry reasons,
// depth histograms and quantiles, sensitivity; with a compliance "insertion":
// verdicts with Wilson intervals and the peak-force histogram.
nlohmann::json report_json(const Study& st, std::uint64_t samples, std::uint64_t seed,
                           const Tally& t, const Summary& s);
// The same as readable text.
std::string report_text(const Study& st, std::uint64_t samples, std::uint64_t seed,
                        const Tally& t, const Summary& s);

}  // namespace dualpeg::io
