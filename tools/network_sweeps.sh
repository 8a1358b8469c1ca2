#!/usr/bin/env bash
# The latency/loss experiments of the report: echelon sweep over the default grid (one-way
# delay 0-200 ms x loss 0-0.5 on every robot-to-robot link), SEEDS seeds, with and without
# delay compensation, for the circle column (the paper's pursuit approach and the planned one)
# and the planned line-to-column switch. Writes OUT/network/<scenario>/ (sweep.csv, heatmaps,
# sweep-summary.csv); tools/report.py puts them in the report.
#   tools/network_sweeps.sh OUT_DIR [SEEDS]      (default 20)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:?usage: network_sweeps.sh OUT_DIR [SEEDS]}
seeds=${2:-20}
echelon=${ECHELON:-$root/build/services/echelon}
for name in circle-column circle-column-planned line-to-column; do
  echo "[network sweep] $name"
  "$echelon" --log-level warn sweep "$root/scenarios/$name.yaml" --out "$out/network/$name" \
    --seeds "1-$seeds" 2> /dev/null
done
