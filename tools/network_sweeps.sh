#!/usr/bin/env bash
# The latency/loss experiments of the report: echelon sweep over the default grid (one-way
# delay 0-200 ms x loss 0-0.5 on every robot-to-robot link), SEEDS seeds, with and without
# delay compensation, for the circle column (the paper's pursuit approach and the planned one)
# and the planned line-to-column switch; the figure-eight (intricate-column, whose curvature
# changes sign: where the compensation's constant-curvature prediction is not exact) over longer
# delays and heavier loss, seeds 1-10. Writes OUT/network/<scenario>/ (sweep.csv, heatmaps,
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
echo "[network sweep] intricate-column"
"$echelon" --log-level warn sweep "$root/scenarios/intricate-column.yaml" --out "$out/network/intricate-column" \
  --seeds "1-$((seeds < 10 ? seeds : 10))" --delay-ms 0,50,100,200,400 --loss 0,0.2,0.5,0.8 2> /dev/null
