#include "dualpeg/io/tolerance_run.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <optional>
#include <set>

#include "dualpeg/cancel.hpp"
#include "dualpeg/errors.hpp"
#include "dualpeg/parse.hpp"
#include "dualpeg/tolerance_insertion.hpp"

namespace dualpeg::io {

Tally run_cancellable(const Study& st, std::uint64_t seed, IndexRange range, int threads) {
  // A piece takes some 50 ms a thread: 2^16 samples of the geometry alone (< 1 µs
  // each), one insertion a thread with a compliance (tens of ms each).
  const std::uint64_t piece = static_cast<std::uint64_t>(std::max(threads, 1)) *
                              (st.compliance ? 1 : std::uint64_t{1} << 16);
  const InsertionModel insertion = st.compliance ? insertion_model() : InsertionModel{};
  Tally total = Tally::of(st);
  std::uint64_t first = range.first;
  do {  // once at least: an empty range is run's to check
    const std::uint64_t end = std::min(range.end, first + piece);  // reversed: run's error
    total.merge(run(st, seed, first, end, threads, {}, {}, insertion));
    first = end;
    poll_cancel();
  } while (first < range.end);
  return total;
}

RowTally run_cancellable(const RowStudy& st, std::uint64_t seed, IndexRange range, int threads) {
  // A piece of 2^14 samples a thread: some 50 ms at a few µs a sample.
  const std::uint64_t piece = static_cast<std::uint64_t>(std::max(threads, 1)) * (std::uint64_t{1} << 14);
  RowTally total = RowTally::of(st);
  std::uint64_t first = range.first;
  do {  // once at least: an empty range is run's to check
    const std::uint64_t end = std::min(range.end, first + piece);
    total.merge(run(st, seed, first, end, threads));
    first = end;
    poll_cancel();
  } while (first < range.end);
  return total;
}

Partial merge_partials(const std::vector<std::string>& sources,
                       const std::function<std::string(std::size_t)>& text_of) {
  if (sources.empty()) throw InputError("tolerance merge: give the partial results to merge");
  std::optional<Partial> run;  // the first part's run (study, samples, seed, shard count)
  std::set<std::uint64_t> seen;
  std::optional<Tally> total;
  for (std::size_t k = 0; k < sources.size(); ++k) {
    const std::string& source = sources[k];
    const std::string name = echo(source, 200);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text_of(k));
    } catch (const nlohmann::json::parse_error& e) {
      throw InputError(fmt::format("{}: not JSON: {}", name, e.what()));
    }
    Partial p;
    try {
      p = partial_from_json(j, source);
    } catch (const nlohmann::json::exception& e) {
      throw InputError(fmt::format("{}: not a tolerance partial: {}", name, e.what()));
    }
    if (!run) {
      run = p;
    } else if (p.study_toml != run->study_toml || p.samples != run->samples || p.seed != run->seed ||
               p.shard_count != run->shard_count) {
      throw InputError(fmt::format(
          "{}: belongs to another run (study, samples, seed or shard count differ from {})", name,
          echo(sources.front(), 200)));
    }
    for (const std::uint64_t i : p.shards)
      if (!seen.insert(i).second)
        throw InputError(fmt::format("{}: shard {}/{} is given twice", name, i, run->shard_count));
    if (!total) total = std::move(p.tally);
    else total->merge(p.tally);
  }
  const std::uint64_t count = run->shard_count;
  if (seen.size() != count) {
    std::string missing;
    for (std::uint64_t i = 0; i < count && missing.size() < 200; ++i)
      if (!seen.count(i)) missing += fmt::format("{}{}", missing.empty() ? "" : ", ", i);
    throw InputError(fmt::format("tolerance merge: missing shards of {}: {}", count, missing));
  }
  // Each part's tally holds its shards' samples, and the shards are all there once.
  Partial merged = std::move(*run);
  merged.shards.assign(seen.begin(), seen.end());
  merged.tally = std::move(*total);
  return merged;
}

}  // namespace dualpeg::io
