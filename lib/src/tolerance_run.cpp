// Running a tolerance study: samples [first, end) over threads, and shards of a study.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <fmt/format.h>
#include <mutex>
#include <thread>

#include "dualpeg/errors.hpp"
#include "dualpeg/parse.hpp"
#include "dualpeg/tolerance.hpp"
#include "dualpeg/tolerance_rows.hpp"

namespace dualpeg {

IndexRange shard_range(std::uint64_t samples, std::uint64_t i, std::uint64_t n) {
  if (n == 0 || i >= n)
    throw InputError(fmt::format("shard {}/{}: need 0 <= I < N", i, n));
  if (n > (std::uint64_t{1} << 32)) throw InputError(fmt::format("shard {}/{}: N must be <= 2^32", i, n));
  // ⌊k·samples/n⌋ = k·q + ⌊k·r/n⌋ with samples = q·n + r, exact without overflow.
  const std::uint64_t q = samples / n, r = samples % n;
  const auto at = [&](std::uint64_t k) { return k * q + (k * r) / n; };
  return {at(i), at(i + 1)};
}

namespace {

// The range and thread count of a run (the study is checked by its caller).
void check_range(std::uint64_t first, std::uint64_t end, int threads) {
  if (end < first) throw InputError("samples: the range is reversed");
  check_samples(end - first, "samples: the range's size", 0);
  if (threads < 1) throw InputError(fmt::format("threads: must be >= 1 (got {})", threads));
}

// Runs work(t) on `threads` threads (t = 0 .. threads − 1; on the calling
// thread when there is one and no progress to report), calling
// progress(done(), total) every 100 ms meanwhile when given.
template <class Work, class Done>
void on_threads(int threads, const Work& work, const Progress& progress, const Done& done,
                std::uint64_t total) {
  if (threads == 1 && !progress) return work(0);
  std::atomic<int> running{threads};
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      work(static_cast<std::size_t>(t));
      running.fetch_sub(1);
    });
  if (progress)
    while (running.load() > 0) {
      progress(done(), total);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  for (auto& th : pool) th.join();
}

// Samples [first, end) in chunks of `chunk` over `threads` threads, handed out
// as they finish: sample(t, i) runs sample i on thread t. The first exception
// stops every thread and is rethrown here; progress as on_threads.
template <class Sample>
void run_chunks(std::uint64_t first, std::uint64_t end, std::uint64_t chunk, int threads,
                const Progress& progress, const Sample& sample) {
  const std::uint64_t total = end - first, chunks = (total + chunk - 1) / chunk;
  std::atomic<std::uint64_t> next{0}, done{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  const auto work = [&](std::size_t t) {
    try {
      for (std::uint64_t c; (c = next.fetch_add(1)) < chunks;) {
        const std::uint64_t b = first + c * chunk, e = std::min(end, b + chunk);
        for (std::uint64_t i = b; i < e; ++i) sample(t, i);
        done.fetch_add(e - b);
      }
    } catch (...) {
      std::lock_guard lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next.store(chunks);
    }
  };
  on_threads(threads, work, progress, [&] { return done.load(); }, total);
  if (failure) std::rethrow_exception(failure);
  if (progress) progress(total, total);
}

}  // namespace

Tally run(const Study& st, std::uint64_t seed, std::uint64_t first, std::uint64_t end,
          int threads, const Progress& progress, const EachSample& each,
          const InsertionModel& insertion) {
  validate(st);
  if (st.compliance && !insertion)
    throw InputError("compliance: the study has a [compliance] but the run was given no insertion "
                     "model (tolerance_insertion.hpp: insertion_model())");
  check_range(first, end, threads);
  const std::uint64_t total = end - first;
  // Work is handed out in chunks of samples: large for the geometry-only
  // evaluation (< 1 µs a sample), one sample at a time when each runs an
  // insertion (tens of ms), so that every thread has work.
  const std::uint64_t kChunk = st.compliance ? 1 : 4096;
  struct Kept {
    SampleInputs in;
    SampleResult r;
  };
  std::vector<Kept> kept(each ? total : 0);
  std::vector<Tally> tallies(static_cast<std::size_t>(threads), Tally::of(st));
  run_chunks(first, end, kChunk, threads, progress, [&](std::size_t t, std::uint64_t i) {
    const SampleInputs in = draw(st, seed, i);
    SampleResult r = evaluate(st, in);
    if (st.compliance) r.insertion = insertion(st, in);
    tallies[t].add(r, in, st);
    if (each) kept[i - first] = {in, r};
  });
  Tally out = Tally::of(st);
  for (const auto& t : tallies) out.merge(t);
  if (each)
    for (std::uint64_t i = 0; i < total; ++i) each(first + i, kept[i].in, kept[i].r);
  return out;
}

RowTally run(const RowStudy& st, std::uint64_t seed, std::uint64_t first, std::uint64_t end,
             int threads, const Progress& progress) {
  validate(st);
  check_range(first, end, threads);
  std::vector<RowTally> tallies(static_cast<std::size_t>(threads), RowTally::of(st));
  std::vector<Row> rows(static_cast<std::size_t>(threads));  // one a thread, its vectors reused
  run_chunks(first, end, 4096, threads, progress, [&](std::size_t t, std::uint64_t i) {
    const RowSample in = draw(st, seed, i);
    sample_row(st, in, rows[t]);
    tallies[t].add(evaluate(rows[t], Friction{in.value[st.mu()]}, in.value[st.depth()]), in, st);
  });
  RowTally out = RowTally::of(st);
  for (const auto& t : tallies) out.merge(t);
  return out;
}

}  // namespace dualpeg
