// dualpeg io — running a tolerance study and merging its shards, the same for
// the command line (`dualpeg tolerance`, cli/cmd_tolerance.cpp) and Python
// (dualpeg.tolerance, python/dualpeg/tolerance.py): the study file, partials
// and report are tolerance_study.hpp's.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "dualpeg/io/tolerance_study.hpp"
#include "dualpeg/tolerance.hpp"

namespace dualpeg::io {

// The range of a run's threads (--threads, Python's threads=): 1 to 1024.
inline constexpr std::uint64_t kMaxThreads = 1024;
// The most shards a run is split into (--shard I/N, a partial's shard_count): 2^32.
inline constexpr std::uint64_t kMaxShards = std::uint64_t{1} << 32;

// Samples [range.first, range.end) of a run of `st` with `threads` threads, as
// dualpeg::run (tolerance.hpp; with a compliance through insertion_model()),
// in pieces with poll_cancel() (cancel.hpp) between them, so that a front
// end's cancellation check (Python's Ctrl-C) stops a long run. The tally is
// that of one run: Tally::merge adds integer counts (the rule shards rely on).
Tally run_cancellable(const Study& st, std::uint64_t seed, IndexRange range, int threads);
// The same for a study of a row of pegs (tolerance_rows.hpp).
RowTally run_cancellable(const RowStudy& st, std::uint64_t seed, IndexRange range, int threads);

// The partials of one sharded run added up (`tolerance merge`): sources[k]
// names part k in messages and text_of(k) gives its JSON text (read in order,
// each when its turn comes). Each part is read by partial_from_json;
// all must be of the same run (study, samples, seed, shard count), every
// shard present exactly once. The result holds the first part's run and the
// summed tally. Throws InputError "SOURCE: what is wrong".
Partial merge_partials(const std::vector<std::string>& sources,
                       const std::function<std::string(std::size_t)>& text_of);

}  // namespace dualpeg::io
