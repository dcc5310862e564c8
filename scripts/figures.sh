#!/bin/sh
# Remakes the paper's figures in docs/figures (docs/PAPER.md, Reproducing the paper's figures),
# each with one tendril command: headless (OSMesa), deterministic, about a minute on two cores.
set -eu
cd "$(dirname "$0")/.."
T=${TENDRIL:-build/release/app/tendril}
[ -x "$T" ] || { echo "figures.sh: build first (scripts/test.sh or cmake), or set TENDRIL" >&2; exit 2; }
OUT=${1:-docs/figures}
mkdir -p "$OUT"
export DISPLAY=
set -x
"$T" screenshot --scenario a1-moving-obstacles --times 0,6,12,18 --size 640x400 --out "$OUT/fig3-a1.png"
"$T" screenshot --scenario a2-base-obstacle --times 0,6,12,18 --size 640x400 --out "$OUT/fig4-a2.png"
"$T" screenshot --scenario b-moving-target --times 0,60,120,190 --size 640x400 --out "$OUT/fig5-b.png"
"$T" plot --scenario b-moving-target --figure strains --size 900x560 --out "$OUT/fig5-strains.png"
"$T" plot --scenario e-prototype-line --figure tip --size 900x560 --out "$OUT/fig6a-tip.png"
"$T" plot --scenario e-prototype-line --figure distances --size 900x560 --out "$OUT/fig6b-distances.png"
