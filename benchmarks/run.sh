#!/usr/bin/env bash
# Runs every dualpeg benchmark and the SymPy comparison, prints one table and
# writes benchmarks/results/*.json (see benchmarks/README.md).
#
# Usage: benchmarks/run.sh [BUILD_DIR]     (default: build/, the release preset)
#   REPS=5 (repetitions per benchmark; medians are reported)
#   COLD_RUNS=5 (fresh processes per side of the symbolic comparison)
#   SKIP_GBENCH=1 (keep results/bench_*.json, rerun only the symbolic comparison)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(realpath -m "${1:-$root/build}")
out=$root/benchmarks/results
reps=${REPS:-5}
cold=${COLD_RUNS:-5}
mkdir -p "$out"

# Debian's python3-sympy (for /usr/bin/python3, not any other python3 on PATH).
"$root/scripts/setup.sh" --bench
py=/usr/bin/python3

if [[ ! -f $build/CMakeCache.txt ]]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$build" -j2 --target bench_model bench_envelope bench_verify symbolic_check >/dev/null

echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)" >&2
for b in bench_model bench_envelope bench_verify; do
  [[ -n ${SKIP_GBENCH:-} ]] && break
  echo "== $b" >&2
  "$build/benchmarks/$b" --benchmark_repetitions="$reps" --benchmark_display_aggregates_only=true \
    --benchmark_out="$out/$b.json" --benchmark_out_format=json >&2
done

# Streamed classify --csv against awk (issue 9): writes results/security.md.
[[ -z ${SKIP_GBENCH:-} ]] && "$root/benchmarks/bench_classify_stream.sh" "$build" >&2
# The batch classifier and the sensor transform (bench_package), and the Python
# module's vectorised classify (bench_python.py) when the module is built.
if [[ -z ${SKIP_GBENCH:-} ]]; then
  cmake --build "$build" -j2 --target bench_package >/dev/null
  echo "== bench_package" >&2
  "$build/benchmarks/bench_package" --benchmark_repetitions="$reps" --benchmark_display_aggregates_only=true \
    --benchmark_out="$out/bench_package.json" --benchmark_out_format=json >&2
  if cmake --build "$build" -j2 --target dualpeg_python >/dev/null 2>&1; then
    echo "== bench_python" >&2
    PYTHONPATH=$build/python $py "$root/benchmarks/bench_python.py" --reps "$reps" \
      --json "$out/bench_python.json"
  fi
fi

# The symbolic check, cold (one fresh process per run), C++ and SymPy on the
# same derivation files and the same contact sites.
echo "== symbolic check: C++ (GiNaC) vs SymPy, $cold cold runs each" >&2
sc=$build/benchmarks/symbolic_check
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$sc" --sites "$out/contact_sites.json"
"$sc" "$root/derivations" --verdicts "$tmp/verdicts.json" >/dev/null
for ((i = 0; i < cold; ++i)); do "$sc" "$root/derivations"; done >"$tmp/cpp.jsonl"
# The same without the slip search (explain): the work the SymPy port does.
for ((i = 0; i < cold; ++i)); do "$sc" "$root/derivations" --verdicts-only; done >"$tmp/cpp_verdicts.jsonl"
# Every SymPy run also asserts the same verdicts as the C++ checker (after timing).
for ((i = 0; i < cold; ++i)); do
  $py "$root/benchmarks/sympy_check.py" "$root/derivations" "$out/contact_sites.json" \
    --verdicts "$tmp/verdicts.json"
done >"$tmp/sympy.jsonl"
$py - "$tmp/cpp.jsonl" "$tmp/sympy.jsonl" "$out/symbolic.json" "$tmp/cpp_verdicts.jsonl" <<'PY'
import json, statistics, sys
cpp = [json.loads(l) for l in open(sys.argv[1])]
sym = [json.loads(l) for l in open(sys.argv[2])]
ver = [json.loads(l) for l in open(sys.argv[4])]
json.dump({"cpp_runs": cpp, "cpp_verdicts_only_runs": ver, "sympy_runs": sym},
          open(sys.argv[3], "w"), indent=1)
PY

echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)" >&2
$py "$root/benchmarks/table.py" "$out"
