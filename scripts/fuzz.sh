#!/usr/bin/env bash
# Builds the libFuzzer targets with clang and runs each for a bounded time.
# Usage: scripts/fuzz.sh [SECONDS per target, default 60]
# Crashing inputs land in fuzz/findings/<target>/; copy each into
# fuzz/regressions/<target>/ once fixed so the test suite replays it.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
if ! dpkg-query -W -f='${Status}' libclang-rt-14-dev 2>/dev/null | grep -q "ok installed"; then
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq clang libclang-rt-14-dev >&2
fi
cmake --preset fuzz >/dev/null
# The libraries' own allocations at exit (CLN's and GiNaC's globals) are not
# leaks of ours: the suppressions the test presets use.
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp:print_suppressions=0"
targets=(fuzz_geometry fuzz_parts fuzz_wrench_csv fuzz_csv_stream); [[ -f fuzz/fuzz_derivation.cpp ]] && targets+=(fuzz_derivation)
cmake --build --preset fuzz -j2 --target "${targets[@]}"
# Seeds: the real folders, not copies of them (issue 9).
declare -A seeds=([geometry]="geometries" [parts]="geometries/parts" [wrench_csv]="fuzz/corpus/wrench_csv"
                  [csv_stream]="fuzz/corpus/wrench_csv" [derivation]="derivations")
for target in geometry parts wrench_csv csv_stream derivation; do
  bin=build-fuzz/fuzz/fuzz_$target
  [[ -x $bin ]] || continue
  mkdir -p "fuzz/findings/$target" "build-fuzz/corpus/$target"
  echo "== fuzz_$target for ${seconds}s"
  timeout=5; [[ $target == derivation ]] && timeout=30  # the checker under ASan takes seconds per file
  "$bin" -max_total_time="$seconds" -timeout="$timeout" -artifact_prefix="fuzz/findings/$target/" \
    "build-fuzz/corpus/$target" ${seeds[$target]} "fuzz/regressions/$target"
done
