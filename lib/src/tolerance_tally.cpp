// A tolerance study's counts: adding samples, merging tallies, checking a tally read from a file.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>

#include "dualpeg/errors.hpp"
#include "dualpeg/tolerance.hpp"

namespace dualpeg {

Tally::Tally(int depth_bins, int force_bins)
    : depth_wedges(static_cast<std::size_t>(depth_bins)),
      depth_no_wedge(static_cast<std::size_t>(depth_bins)),
      depth_target(static_cast<std::size_t>(depth_bins)),
      peak_force(static_cast<std::size_t>(force_bins)) {}

Tally Tally::of(const Study& st) {
  return Tally(st.depth_bins, st.compliance ? st.compliance->force_bins : 0);
}

namespace {
// The bin of v in `bins` equal bins over [0, range], the last one closed.
std::size_t histogram_bin(double v, double range, std::size_t bins) {
  if (!(v > 0) || !(range > 0)) return 0;
  const double b = std::floor(v / range * static_cast<double>(bins));
  return std::min(bins - 1, static_cast<std::size_t>(b));
}

// The running exact extremes of a quantity over the `seen` samples so far.
void extend(double& lo, double& hi, std::uint64_t seen, double v_lo, double v_hi) {
  lo = seen ? std::min(lo, v_lo) : v_lo;
  hi = seen ? std::max(hi, v_hi) : v_hi;
}

template <class A>
void add_counts(A& into, const A& from) {
  for (std::size_t k = 0; k < into.size(); ++k) into[k] += from[k];
}
}  // namespace

void Tally::add(const SampleResult& r, const SampleInputs& in, const Study& st) {
  ++samples;
  const auto o = static_cast<std::size_t>(index(r.outcome));
  ++outcomes[o];
  if (r.no_entry != NoEntry::None) ++no_entry[static_cast<std::size_t>(r.no_entry) - 1];
  const double range = st.depth_range();
  const std::size_t bins = depth_wedges.size();
  if (r.two_point) {
    extend(two_point_min, two_point_max, two_points, r.depth, r.depth);
    ++two_points;
    (r.can_wedge ? depth_wedges : depth_no_wedge)[histogram_bin(r.depth, range, bins)]++;
  }
  if (r.outcome != Outcome::DoesNotEnter && !r.can_wedge)
    ++depth_target[histogram_bin(r.wedging_free_depth, range, bins)];
  for (std::size_t i = 0; i < static_cast<std::size_t>(kInputs); ++i)
    if (st.inputs[i].spread()) ++by_bin[i][in.bin[i]][o];
  if (!r.insertion) return;
  const SampleInsertion& ins = *r.insertion;
  const auto v = static_cast<std::size_t>(index(ins.verdict));
  ++verdicts[v];
  if (ins.has_force()) {
    extend(peak_force_min, peak_force_max, forces, ins.peak_force, ins.peak_force);
    ++forces;
    const double top = st.compliance->force_max;
    if (ins.peak_force > top) ++peak_force_over;
    else ++peak_force[histogram_bin(ins.peak_force, top, peak_force.size())];
  }
  for (std::size_t i = 0; i < static_cast<std::size_t>(kInputs); ++i)
    if (st.inputs[i].spread()) ++verdict_by_bin[i][in.bin[i]][v];
}

void Tally::merge(const Tally& other) {
  if (other.depth_wedges.size() != depth_wedges.size())
    throw InputError(fmt::format("cannot merge tallies with {} and {} depth bins",
                                 depth_wedges.size(), other.depth_wedges.size()));
  if (other.peak_force.size() != peak_force.size())
    throw InputError(fmt::format("cannot merge tallies with {} and {} peak-force bins",
                                 peak_force.size(), other.peak_force.size()));
  if (other.two_points)
    extend(two_point_min, two_point_max, two_points, other.two_point_min, other.two_point_max);
  if (other.forces)
    extend(peak_force_min, peak_force_max, forces, other.peak_force_min, other.peak_force_max);
  two_points += other.two_points;
  forces += other.forces;
  samples += other.samples;
  peak_force_over += other.peak_force_over;
  add_counts(outcomes, other.outcomes);
  add_counts(no_entry, other.no_entry);
  add_counts(verdicts, other.verdicts);
  add_counts(depth_wedges, other.depth_wedges);
  add_counts(depth_no_wedge, other.depth_no_wedge);
  add_counts(depth_target, other.depth_target);
  add_counts(peak_force, other.peak_force);
  for (std::size_t i = 0; i < by_bin.size(); ++i)
    for (std::size_t b = 0; b < by_bin[i].size(); ++b) {
      add_counts(by_bin[i][b], other.by_bin[i][b]);
      add_counts(verdict_by_bin[i][b], other.verdict_by_bin[i][b]);
    }
}


namespace {

// Tally::check's tests, each refusal naming "tally.KEY".
struct CountCheck {
  std::uint64_t samples = 0;

  void require(bool ok, std::string_view key, const std::string& what) const {
    if (!ok) throw InputError(fmt::format("tally.{}: {}", key, what));
  }
  // Sums of counts each at most samples (<= 2^53 each, a few dozen terms: no
  // overflow once each count is checked).
  template <class Counts>
  std::uint64_t sum(const Counts& counts, std::string_view key) const {
    std::uint64_t total = 0;
    for (std::uint64_t c : counts) {
      require(c <= samples, key, fmt::format("a count of {} in a tally of {} samples", c, samples));
      total += c;
    }
    return total;
  }
  void equal(std::uint64_t got, std::uint64_t want, std::string_view key, std::string_view of) const {
    require(got == want, key, fmt::format("the counts add up to {}, but {} is {}", got, of, want));
  }
  // Extremes over `seen` values: 0 when none, else ordered, in [lo_end, hi_end]
  // and in the first and last non-empty bins of the histogram `h` over
  // [0, range] (the values at or below range).
  void extremes(double lo, double hi, std::uint64_t seen, std::string_view key, double lo_end,
                double hi_end, const std::vector<std::uint64_t>& h, double range) const {
    if (!seen) {
      require(lo == 0 && hi == 0, key, "min and max must be 0 when no sample has one");
      return;
    }
    require(std::isfinite(lo) && std::isfinite(hi) && lo_end <= lo && lo <= hi && hi <= hi_end, key,
            fmt::format("min {} and max {} must satisfy {} <= min <= max <= {}", lo, hi, lo_end, hi_end));
    const auto first = std::find_if(h.begin(), h.end(), [](auto c) { return c > 0; });
    const auto last = std::find_if(h.rbegin(), h.rend(), [](auto c) { return c > 0; });
    if (lo <= range)
      require(first != h.end() && static_cast<std::size_t>(first - h.begin()) == histogram_bin(lo, range, h.size()),
              key, fmt::format("min {} is not in the histogram's first non-empty bin", lo));
    if (hi <= range)
      require(last != h.rend() && static_cast<std::size_t>(h.rend() - last) - 1 == histogram_bin(hi, range, h.size()),
              key, fmt::format("max {} is not in the histogram's last non-empty bin", hi));
  }
  // Each input's decile counts: its outcomes (or verdicts) again, when it has spread.
  template <class ByInput, class Totals, class NameOf>
  void deciles(const Study& st, const ByInput& by_input, const Totals& totals, std::string_view key,
               const NameOf& name_of) const {
    for (std::size_t i = 0; i < by_input.size(); ++i) {
      const std::string name = fmt::format("{}[{}] ({})", key, i, input_key(static_cast<Input>(i)));
      for (std::size_t o = 0; o < totals.size(); ++o) {
        std::uint64_t total = 0;
        for (const auto& bin : by_input[i]) {
          require(bin[o] <= samples, name, fmt::format("a count of {} in a tally of {} samples", bin[o], samples));
          total += bin[o];
        }
        if (!st.inputs[i].spread())
          require(total == 0, name, "the input is fixed: it has no decile counts");
        else
          require(total == totals[o], name,
                  fmt::format("its deciles count {} {}, the tally {}", total, name_of(o), totals[o]));
      }
    }
  }
};

template <class Counts, class Which>
std::uint64_t at(const Counts& counts, Which which) {
  return counts[static_cast<std::size_t>(index(which))];
}

// The outcomes, the two-point counts, the depth histograms and their extremes.
void check_outcomes(const Tally& t, const Study& st, const CountCheck& c) {
  c.require(t.depth_wedges.size() == static_cast<std::size_t>(st.depth_bins) &&
                t.depth_no_wedge.size() == t.depth_wedges.size() &&
                t.depth_target.size() == t.depth_wedges.size(),
            "depth_wedges", fmt::format("the study has {} depth bins", st.depth_bins));
  c.equal(c.sum(t.outcomes, "outcomes"), t.samples, "outcomes", "tally.samples");
  c.require(st.has_wrench || at(t.outcomes, Outcome::Jams) == 0, "outcomes",
            "jams counted in a study without a [wrench]");
  const std::uint64_t dne = at(t.outcomes, Outcome::DoesNotEnter), wedges = at(t.outcomes, Outcome::Wedges);
  const std::uint64_t slides = at(t.outcomes, Outcome::TwoPoint) + at(t.outcomes, Outcome::Jams);
  c.equal(c.sum(t.no_entry, "no_entry"), dne, "no_entry", "does-not-enter");
  c.require(t.two_points == slides + wedges, "two_points",
            fmt::format("{} two-point contacts, but two-point + jams + wedges is {}", t.two_points,
                        slides + wedges));
  c.equal(c.sum(t.depth_wedges, "depth_wedges"), wedges, "depth_wedges", "wedges");
  c.equal(c.sum(t.depth_no_wedge, "depth_no_wedge"), slides, "depth_no_wedge", "two-point + jams");
  c.equal(c.sum(t.depth_target, "depth_target"), t.samples - dne - wedges, "depth_target",
          "the entering samples that do not wedge");
  std::vector<std::uint64_t> two_point_depths(t.depth_wedges.size());
  for (std::size_t b = 0; b < t.depth_wedges.size(); ++b)
    two_point_depths[b] = t.depth_wedges[b] + t.depth_no_wedge[b];
  c.extremes(t.two_point_min, t.two_point_max, t.two_points, "two_point_min/max", 0, st.depth_range(),
             two_point_depths, st.depth_range());
  c.deciles(st, t.by_bin, t.outcomes, "by_bin",
            [](std::size_t o) { return outcome_name(kAllOutcomes[o]); });
}

// The insertion verdicts, the peak forces and their histogram (with a compliance).
void check_insertion(const Tally& t, const StudyCompliance& sc, const Study& st, const CountCheck& c) {
  c.require(t.peak_force.size() == static_cast<std::size_t>(sc.force_bins), "peak_force",
            fmt::format("the study has {} peak-force bins", sc.force_bins));
  c.equal(c.sum(t.verdicts, "verdicts"), t.samples, "verdicts", "tally.samples");
  const std::uint64_t with_force = at(t.verdicts, InsertionVerdict::Inserted) +
                                   at(t.verdicts, InsertionVerdict::Jammed) +
                                   at(t.verdicts, InsertionVerdict::Wedged);
  c.require(t.forces == with_force, "forces",
            fmt::format("{} peak forces, but inserted + jammed + wedged is {}", t.forces, with_force));
  c.require(t.peak_force_over <= t.forces, "peak_force_over",
            fmt::format("{} above the range of {} peaks", t.peak_force_over, t.forces));
  c.equal(c.sum(t.peak_force, "peak_force"), t.forces - t.peak_force_over, "peak_force",
          "forces - peak_force_over");
  c.require((t.peak_force_over > 0) == (t.forces > 0 && t.peak_force_max > sc.force_max), "peak_force_over",
            fmt::format("{} peaks above force_max {} but the largest is {}", t.peak_force_over,
                        sc.force_max, t.peak_force_max));
  const double inf = std::numeric_limits<double>::infinity();
  c.extremes(t.peak_force_min, t.peak_force_max, t.forces, "peak_force_min/max", -inf, inf,
             t.peak_force, sc.force_max);
  c.deciles(st, t.verdict_by_bin, t.verdicts, "verdict_by_bin",
            [](std::size_t v) { return verdict_name(kAllInsertionVerdicts[v]); });
}

}  // namespace

void Tally::check(const Study& st) const {
  const CountCheck c{samples};
  check_outcomes(*this, st, c);
  if (st.compliance) return check_insertion(*this, *st.compliance, st, c);
  c.require(c.sum(verdicts, "verdicts") == 0 && peak_force.empty() && forces == 0 && peak_force_over == 0,
            "verdicts", "insertion counts in a study without a [compliance]");
}

}  // namespace dualpeg
