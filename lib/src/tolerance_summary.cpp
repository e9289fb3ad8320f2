// A tolerance study's statistics: rates with Wilson intervals, the wedging-free
// depth's quantiles and the inputs' sensitivity (tolerance.hpp: summarise).
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "dualpeg/tolerance.hpp"

namespace dualpeg {

std::uint64_t outcome_failures(const std::array<std::uint64_t, kOutcomes>& c) {
  return c[static_cast<std::size_t>(index(Outcome::DoesNotEnter))] +
         c[static_cast<std::size_t>(index(Outcome::Jams))] +
         c[static_cast<std::size_t>(index(Outcome::Wedges))];
}
std::uint64_t insertion_failures(const std::array<std::uint64_t, kInsertionVerdicts>& c) {
  return c[static_cast<std::size_t>(index(InsertionVerdict::DoesNotEnter))] +
         c[static_cast<std::size_t>(index(InsertionVerdict::Jammed))] +
         c[static_cast<std::size_t>(index(InsertionVerdict::Wedged))];
}

Interval wilson(std::uint64_t k, std::uint64_t n, double z) {
  if (n == 0) return {0, 1};
  // The ends for m successes are (a ∓ z·s)/(n + z²) with a = m + z²/2 and
  // s = √(m(n − m)/n + z²/4). The + end has no cancellation; the − end does
  // (centre − half-width left 2⁻⁵⁸ for 0 of 100), so it is written as
  // m² / (n·(a + z·s)): (a − z·s)(a + z·s) = m²(1 + z²/n). So 0 successes give
  // the lower end 0 exactly, and the mirror (n − k failures) gives k = n the
  // upper end 1 exactly, each end keeping its relative precision.
  const double nn = static_cast<double>(n), z2 = z * z;
  const auto ends = [&](double m) {
    const double plus = m + z2 / 2 + z * std::sqrt(m * (nn - m) / nn + z2 / 4);
    return Interval{m * m / (nn * plus), plus / (nn + z2)};
  };
  if (2 * k <= n) return ends(static_cast<double>(k));
  const Interval mirror = ends(static_cast<double>(n - k));
  return {1 - mirror.hi, 1 - mirror.lo};
}

namespace {

template <class What>
auto rate(What o, std::uint64_t k, std::uint64_t n) {
  using Rate = std::conditional_t<std::is_same_v<What, Outcome>, OutcomeRate, VerdictRate>;
  return Rate{o, k, n ? static_cast<double>(k) / static_cast<double>(n) : 0.0, wilson(k, n)};
}

}  // namespace

// Adjusted binned main-effect index of an indicator (tolerance.hpp).
double first_order_index(const std::array<std::uint64_t, kBins>& n_b,
                         const std::array<std::uint64_t, kBins>& k_b) {
  std::uint64_t n = 0, k = 0;
  for (int b = 0; b < kBins; ++b) n += n_b[static_cast<std::size_t>(b)], k += k_b[static_cast<std::size_t>(b)];
  if (n < 2 || k == 0 || k == n) return 0;
  const double nn = static_cast<double>(n), p = static_cast<double>(k) / nn;
  double between = 0;
  for (std::size_t b = 0; b < static_cast<std::size_t>(kBins); ++b) {
    if (n_b[b] == 0) continue;
    const double pb = static_cast<double>(k_b[b]) / static_cast<double>(n_b[b]);
    between += static_cast<double>(n_b[b]) * (pb - p) * (pb - p);
  }
  const double eta2 = between / (nn * p * (1 - p));
  const double null = (kBins - 1) / (nn - 1);
  return null < 1 ? (eta2 - null) / (1 - null) : 0.0;
}

Interval decile_range(const Distribution& d, std::size_t b) {
  return {b == 0 ? d.low() : d.quantile(static_cast<double>(b) / kBins),
          b + 1 == kBins ? d.high() : d.quantile(static_cast<double>(b + 1) / kBins)};
}

namespace {

// Quantiles of the wedging-free depth: the wedging samples' two-point depth
// and the others' target depth, one histogram of bins `resolution` wide.
std::vector<std::pair<double, double>> wedging_free_quantiles(const Study& st, const Tally& t,
                                                              double resolution) {
  std::vector<std::pair<double, double>> out;
  const std::size_t bins = t.depth_wedges.size();
  const double range = st.depth_range();
  // With a fixed target depth the non-wedging samples are a point mass there,
  // which is kept exact rather than spread over its bin.
  const Distribution& target = st.input(Input::Depth);
  std::vector<std::uint64_t> h(bins);
  std::uint64_t entering = 0;
  for (std::size_t b = 0; b < bins; ++b) {
    h[b] = t.depth_wedges[b] + (target.spread() ? t.depth_target[b] : 0);
    entering += t.depth_wedges[b] + t.depth_target[b];
  }
  if (entering == 0) return out;
  for (double p : {0.001, 0.01, 0.05, 0.1, 0.5}) {
    const double want = p * static_cast<double>(entering);
    double before = 0, depth = target.spread() ? range : target.low();
    for (std::size_t b = 0; b < bins; ++b) {
      const double here = static_cast<double>(h[b]);
      if (before + here >= want && here > 0) {
        depth = (static_cast<double>(b) + (want - before) / here) * resolution;
        break;
      }
      before += here;
    }
    // Not reached in the histogram: the fixed target depth's point mass (all
    // wedging depths are below it).
    out.emplace_back(p, depth);
  }
  return out;
}

// The sensitivity of input i (spread) from its decile counts.
InputSensitivity sensitivity(const Study& st, const Tally& t, Input i) {
  const auto k = static_cast<std::size_t>(index(i));
  const Distribution& d = st.input(i);
  InputSensitivity sens;
  sens.input = i;
  std::array<std::uint64_t, kBins> n_b{}, fail_b{}, insertion_fail_b{};
  for (std::size_t b = 0; b < static_cast<std::size_t>(kBins); ++b) {
    auto& bin = sens.bins[b];
    const Interval range = decile_range(d, b);
    bin.lo = range.lo;
    bin.hi = range.hi;
    bin.outcomes = t.by_bin[k][b];
    bin.verdicts = t.verdict_by_bin[k][b];
    for (auto c : bin.outcomes) bin.samples += c;
    n_b[b] = bin.samples;
    fail_b[b] = outcome_failures(bin.outcomes);
    insertion_fail_b[b] = insertion_failures(bin.verdicts);
  }
  sens.failure = first_order_index(n_b, fail_b);
  sens.insertion_failure = first_order_index(n_b, insertion_fail_b);
  // The index of each outcome (or verdict) indicator from its decile counts.
  const auto index_of = [&](auto count_in) {
    std::array<std::uint64_t, kBins> k_b{};
    for (std::size_t b = 0; b < static_cast<std::size_t>(kBins); ++b) k_b[b] = count_in(sens.bins[b]);
    return first_order_index(n_b, k_b);
  };
  for (Outcome o : kAllOutcomes)
    sens.by_outcome[static_cast<std::size_t>(index(o))] = index_of(
        [o](const InputSensitivity::Bin& b) { return b.outcomes[static_cast<std::size_t>(index(o))]; });
  for (InsertionVerdict v : kAllInsertionVerdicts)
    sens.by_verdict[static_cast<std::size_t>(index(v))] = index_of(
        [v](const InputSensitivity::Bin& b) { return b.verdicts[static_cast<std::size_t>(index(v))]; });
  return sens;
}

}  // namespace

Summary summarise(const Study& st, const Tally& t) {
  Summary s;
  s.samples = t.samples;
  for (Outcome o : kAllOutcomes)
    s.outcomes[static_cast<std::size_t>(index(o))] =
        rate(o, t.outcomes[static_cast<std::size_t>(index(o))], t.samples);
  s.no_entry = t.no_entry;
  s.failure = rate(Outcome::Wedges, outcome_failures(t.outcomes), t.samples);
  for (InsertionVerdict v : kAllInsertionVerdicts)
    s.verdicts[static_cast<std::size_t>(index(v))] =
        rate(v, t.verdicts[static_cast<std::size_t>(index(v))], t.samples);
  s.insertion_failure = rate(InsertionVerdict::Wedged, insertion_failures(t.verdicts), t.samples);
  const std::size_t bins = t.depth_wedges.size();
  s.resolution = bins ? st.depth_range() / static_cast<double>(bins) : 0;
  s.wedging_free_quantiles = wedging_free_quantiles(st, t, s.resolution);
  for (int k = 0; k < kInputs; ++k)
    if (st.inputs[static_cast<std::size_t>(k)].spread())
      s.sensitivity.push_back(sensitivity(st, t, static_cast<Input>(k)));
  const bool by_insertion = st.compliance.has_value();
  std::stable_sort(s.sensitivity.begin(), s.sensitivity.end(), [by_insertion](const auto& a, const auto& b) {
    return by_insertion ? a.insertion_failure > b.insertion_failure : a.failure > b.failure;
  });
  return s;
}

}  // namespace dualpeg
