#!/usr/bin/env bash
# Redraws the README's diagrams (the paper's figures 4, 6, 8, 10, 12-17) from the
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
# Figures 13-17: (a) the fan in k with the envelope, guaranteed region and apex;
# (b) M/(rFz) against the force ratio at five X. k over [0, inf].
envelope() {  # figure-number mode [options]
  local fig=$1 mode=$2; shift 2
  "$dualpeg" envelope --mode "$mode" --k-range 0:inf "$@" \
    --svg "docs/figures/fig${fig}a.svg" --png "docs/figures/fig${fig}a.png" \
    --ratio-svg "docs/figures/fig${fig}b.svg" --ratio-png "docs/figures/fig${fig}b.png" >/dev/null
}
envelope 13 three-point-outer
envelope 14 three-point-inner
envelope 15 four-point --q-range 0.5:0.5
envelope 16 four-point --q-range 1:1
envelope 17 four-point --q-range 2:2
echo "figures written to docs/figures/"
