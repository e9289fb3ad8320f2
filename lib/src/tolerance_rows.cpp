// Tolerance studies of a row of pegs: the study's checks, one sample, the
// counts and their statistics (tolerance_rows.hpp). The run over threads is
// tolerance_run.cpp's.
#include "dualpeg/tolerance_rows.hpp"

#include <algorithm>
#include <fmt/format.h>

#include "dualpeg/errors.hpp"
#include "dualpeg/parse.hpp"

namespace dualpeg {

RowStudy row_study(int pegs) {
  RowStudy st;
  st.pegs = pegs;
  st.inputs.assign(static_cast<std::size_t>(4 * std::max(pegs, 0) + 2), Distribution::fixed(0.0));
  return st;
}

std::string row_input_name(int k, int pegs) {
  if (k == 4 * pegs) return "mu";
  if (k == 4 * pegs + 1) return "depth";
  const bool hole = k >= 2 * pegs;
  const int j = hole ? k - 2 * pegs : k;
  return fmt::format("{}{}.{}", hole ? "hole" : "peg", j / 2 + 1, j % 2 == 0 ? "x" : hole ? "R" : "r");
}

void validate(const RowStudy& st) {
  check_samples(st.samples, "samples:");
  if (st.pegs < 1 || st.pegs > kMaxPegs)
    throw InputError(Field{"peg"}, fmt::format(": a row study needs 1 to {} pegs (got {})", kMaxPegs, st.pegs));
  if (st.inputs.size() != static_cast<std::size_t>(4 * st.pegs + 2))
    throw InputError(fmt::format("a row study of {} pegs has {} inputs, not {}", st.pegs, 4 * st.pegs + 2,
                                 st.inputs.size()));
  for (std::size_t k = 0; k < st.inputs.size(); ++k) {
    const std::string name = row_input_name(static_cast<int>(k), st.pegs);
    try {
      st.inputs[k].validate();
    } catch (const InputError& e) {
      throw InputError(Field{name}, std::string(": ") + e.what());
    }
  }
  // Radii, μ and the depth must be > 0 at their laws' low ends.
  const auto positive = [&](std::size_t k, const char* what) {
    const double low = st.inputs[k].low();
    if (!(low > 0))
      throw InputError(Field{row_input_name(static_cast<int>(k), st.pegs)},
                       fmt::format(": {} must be > 0, but the law can draw {} (truncate it, lo > 0)", what, low));
  };
  for (int i = 0; i < st.pegs; ++i) positive(st.peg_r(i), "a radius"), positive(st.hole_R(i), "a radius");
  positive(st.mu(), "friction");
  positive(st.depth(), "the target depth");
  // Parts with no spread that cannot be assembled are refused, not counted.
  const bool fixed_parts = std::none_of(st.inputs.begin(), st.inputs.begin() + static_cast<long>(st.mu()),
                                        [](const Distribution& d) { return d.spread(); });
  if (!fixed_parts) return;
  Row row;
  sample_row(st, draw(st, 0, 0), row);
  try {
    validate(row);
  } catch (const InputError& e) {
    // validate(Row) names the entry first: its field, the rest of its message, and why it matters here.
    constexpr std::string_view why = " (the parts have no spread: they cannot be assembled at all)";
    if (e.field().empty()) throw InputError(std::string(e.what()) + std::string(why));
    throw InputError(Field{e.field()}, std::string(e.what()).substr(e.field().size()) + std::string(why));
  }
}

RowSample draw(const RowStudy& st, std::uint64_t seed, std::uint64_t sample) {
  RowSample in;
  const std::size_t n = st.inputs.size();
  draw_laws(st.inputs, seed, sample, std::span<double>(in.value.data(), n),
            std::span<std::uint8_t>(in.bin.data(), n));
  return in;
}

void sample_row(const RowStudy& st, const RowSample& in, Row& row) {
  const auto n = static_cast<std::size_t>(st.pegs);
  row.pegs.resize(n);
  row.holes.resize(n);
  for (int i = 0; i < st.pegs; ++i) {
    const auto k = static_cast<std::size_t>(i);
    row.pegs[k] = {in.value[st.peg_x(i)], in.value[st.peg_r(i)]};
    row.holes[k] = {in.value[st.hole_x(i)], in.value[st.hole_R(i)], {}};
  }
}

std::string_view outcome_name(RowOutcome o) {
  static constexpr std::array<std::string_view, kRowOutcomes> names = {"does-not-enter", "no-two-point",
                                                                       "two-point", "wedges"};
  return names[static_cast<std::size_t>(index(o))];
}

RowSampleResult evaluate(const Row& row, Friction f, double depth) {
  RowSampleResult out;
  try {
    validate(row);
  } catch (const InputError&) {
    return out;  // parts that cannot be assembled: does-not-enter
  }
  bool contact = false, wedges = false;
  for (Tilt tilt : {Tilt::Plus, Tilt::Minus}) {
    const RowLargestTilt lt = largest_tilt_of_valid(row, depth, tilt);
    RowTiltOutcome& t = out.tilts[tilt == Tilt::Plus ? 0 : 1];
    t.limit = lt.limit;
    t.active = lt.active;
    t.can_wedge = state_wedging(row, f, {lt.x0, depth, lt.theta}, lt.active, false).result.possible;
    contact = contact || lt.limit == TiltLimit::Contact;
    wedges = wedges || t.can_wedge;
  }
  out.outcome = wedges ? RowOutcome::Wedges : contact ? RowOutcome::TwoPoint : RowOutcome::NoTwoPoint;
  return out;
}

RowTally RowTally::of(const RowStudy& st) {
  RowTally t;
  t.by_bin.resize(st.inputs.size());
  return t;
}

void RowTally::add(const RowSampleResult& r, const RowSample& in, const RowStudy& st) {
  ++samples;
  const auto o = static_cast<std::size_t>(index(r.outcome));
  ++outcomes[o];
  if (r.outcome != RowOutcome::DoesNotEnter)
    for (std::size_t s = 0; s < 2; ++s) {
      const RowTiltOutcome& to = r.tilts[s];
      ++tilts[s].limits[static_cast<std::size_t>(to.limit)];
      tilts[s].wedges += to.can_wedge;
      auto& state = tilts[s].states[to.active.bits];
      ++state[0];
      state[1] += to.can_wedge;
    }
  for (std::size_t k = 0; k < by_bin.size(); ++k)
    if (st.inputs[k].spread()) ++by_bin[k][in.bin[k]][o];
}

namespace {
template <class A>
void add_counts(A& into, const A& from) {
  for (std::size_t k = 0; k < into.size(); ++k) into[k] += from[k];
}
}  // namespace

void RowTally::merge(const RowTally& other) {
  if (other.by_bin.size() != by_bin.size())
    throw InputError(fmt::format("cannot merge row tallies of {} and {} inputs", by_bin.size(),
                                 other.by_bin.size()));
  samples += other.samples;
  add_counts(outcomes, other.outcomes);
  for (std::size_t s = 0; s < 2; ++s) {
    add_counts(tilts[s].limits, other.tilts[s].limits);
    tilts[s].wedges += other.tilts[s].wedges;
    for (const auto& [bits, c] : other.tilts[s].states) add_counts(tilts[s].states[bits], c);
  }
  for (std::size_t k = 0; k < by_bin.size(); ++k)
    for (std::size_t b = 0; b < by_bin[k].size(); ++b) add_counts(by_bin[k][b], other.by_bin[k][b]);
}

std::uint64_t row_failures(const std::array<std::uint64_t, kRowOutcomes>& c) {
  return c[static_cast<std::size_t>(index(RowOutcome::DoesNotEnter))] +
         c[static_cast<std::size_t>(index(RowOutcome::Wedges))];
}

RowSummary summarise(const RowStudy& st, const RowTally& t) {
  const auto rate = [&](RowOutcome o, std::uint64_t k) {
    return RowOutcomeRate{o, k, t.samples ? static_cast<double>(k) / static_cast<double>(t.samples) : 0.0,
                          wilson(k, t.samples)};
  };
  RowSummary s;
  s.samples = t.samples;
  for (RowOutcome o : kAllRowOutcomes)
    s.outcomes[static_cast<std::size_t>(index(o))] = rate(o, t.outcomes[static_cast<std::size_t>(index(o))]);
  s.failure = rate(RowOutcome::Wedges, row_failures(t.outcomes));
  for (std::size_t k = 0; k < 2; ++k) s.tilt_wedges[k] = rate(RowOutcome::Wedges, t.tilts[k].wedges);
  for (std::size_t k = 0; k < st.inputs.size(); ++k) {
    const Distribution& d = st.inputs[k];
    if (!d.spread()) continue;
    RowInputSensitivity sens;
    sens.input = static_cast<int>(k);
    std::array<std::uint64_t, kBins> n_b{};
    for (std::size_t b = 0; b < static_cast<std::size_t>(kBins); ++b) {
      auto& bin = sens.bins[b];
      const Interval range = decile_range(d, b);
      bin.lo = range.lo;
      bin.hi = range.hi;
      bin.outcomes = t.by_bin[k][b];
      for (auto c : bin.outcomes) bin.samples += c;
      n_b[b] = bin.samples;
    }
    const auto index_of = [&](auto count_in) {
      std::array<std::uint64_t, kBins> k_b{};
      for (std::size_t b = 0; b < static_cast<std::size_t>(kBins); ++b) k_b[b] = count_in(sens.bins[b]);
      return first_order_index(n_b, k_b);
    };
    sens.failure = index_of([](const RowInputSensitivity::Bin& b) { return row_failures(b.outcomes); });
    for (RowOutcome o : kAllRowOutcomes)
      sens.by_outcome[static_cast<std::size_t>(index(o))] = index_of(
          [o](const RowInputSensitivity::Bin& b) { return b.outcomes[static_cast<std::size_t>(index(o))]; });
    s.sensitivity.push_back(sens);
  }
  std::stable_sort(s.sensitivity.begin(), s.sensitivity.end(),
                   [](const auto& a, const auto& b) { return a.failure > b.failure; });
  return s;
}

}  // namespace dualpeg
