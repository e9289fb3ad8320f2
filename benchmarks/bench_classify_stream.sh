#!/usr/bin/env bash
# Streamed `dualpeg classify --csv` against `awk -F, '{print $1/$2}'` on the
# same wrench CSV, side by side in one run: rows/s (wall and CPU) and peak
# memory (/usr/bin/time -v, max RSS) at 10^5 and 10^7 rows. Memory must not
# grow with the file. Writes benchmarks/results/security.md.
#
# Usage: benchmarks/bench_classify_stream.sh [BUILD_DIR]   (default build/)
#   ROWS="100000 10000000"   REPS=3 (medians reported)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(realpath -m "${1:-$root/build}")
dualpeg=$build/cli/dualpeg
[[ -x $dualpeg ]] || cmake --build "$build" -j2 --target dualpeg_cli >/dev/null
rows_list=${ROWS:-"100000 10000000"}
reps=${REPS:-3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# One measurement: wall seconds, user+sys seconds, max RSS in KB.
measure() {
  /usr/bin/time -v "$@" >/dev/null 2>"$tmp/time.txt" || { cat "$tmp/time.txt" >&2; exit 1; }
  awk -F': ' '/Elapsed \(wall clock\)/ {n = split($2, t, ":"); w = (n == 3 ? t[1] * 3600 + t[2] * 60 + t[3] : t[1] * 60 + t[2])}
              /User time/ {u = $2} /System time/ {s = $2} /Maximum resident/ {m = $2}
              END {printf "%s %s %s\n", w, u + s, m}' "$tmp/time.txt"
}
median() { sort -g | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}'; }

out=$root/benchmarks/results/security.md
{
  echo "# Streamed \`classify --csv\` against awk (issue 9)"
  echo
  echo "$(date -u +%F), $(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg) at the start;"
  echo "\`dualpeg classify --mode two-point-inner --csv FILE --out /dev/null\` and"
  echo "\`awk -F, '{print \$1/\$2}' FILE > /dev/null\` ($(readlink -f "$(command -v awk)")), on the same file,"
  echo "alternating, median of $reps. CPU = user + sys (the machine is shared: wall time follows the load)."
  echo
  echo "| rows | file | program | wall s | rows/s (wall) | CPU s | rows/s (CPU) | peak RSS |"
  echo "|---:|---:|---|---:|---:|---:|---:|---:|"
} >"$tmp/table.md"
for rows in $rows_list; do
  file=$tmp/w$rows.csv
  awk -v n="$rows" 'BEGIN { srand(1); print "fx,fz,m";
    for (i = 0; i < n; i++) printf "%.6g,%.6g,%.6g\n", rand() * 4 - 2, 5 + rand() * 20, rand() * 200 - 100 }' >"$file"
  size=$(du -h "$file" | cut -f1)
  : >"$tmp/d.txt"; : >"$tmp/a.txt"
  for ((i = 0; i < reps; i++)); do
    measure "$dualpeg" classify --mode two-point-inner --csv "$file" --out /dev/null >>"$tmp/d.txt"
    measure awk -F, '{print $1/$2}' "$file" >>"$tmp/a.txt"
  done
  for prog in dualpeg awk; do
    f=$tmp/${prog:0:1}.txt
    wall=$(cut -d' ' -f1 "$f" | median); cpu=$(cut -d' ' -f2 "$f" | median); rss=$(cut -d' ' -f3 "$f" | median)
    awk -v r="$rows" -v s="$size" -v p="$prog" -v w="$wall" -v c="$cpu" -v m="$rss" 'BEGIN {
      printf "| %d | %s | %s | %.2f | %.2f M | %.2f | %.2f M | %.1f MB |\n", r, s, p, w, r / w / 1e6, c, r / c / 1e6, m / 1024 }' >>"$tmp/table.md"
  done
  rm -f "$file"
done
cat "$tmp/table.md" | tee "$out"
