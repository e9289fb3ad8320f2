#!/usr/bin/env bash
# Redraws the README's diagrams (the paper's figures 4, 6, 8, 10, 12) from the
# bundled default geometry into docs/figures/. Needs a build in build/.
set -euo pipefail
cd "$(dirname "$0")/.."
dualpeg=build/cli/dualpeg
mkdir -p docs/figures
draw() {  # figure-number mode [options]
  local fig=$1 mode=$2; shift 2
  "$dualpeg" diagram --mode "$mode" "$@" --svg "docs/figures/fig$fig.svg" --png "docs/figures/fig$fig.png" >/dev/null
}
draw 4 two-point-inner
draw 6 two-point-outer
draw 8 three-point-outer --k 1
draw 10 three-point-inner --k 1
draw 12 four-point --k 1 --q 1
echo "figures written to docs/figures/"
