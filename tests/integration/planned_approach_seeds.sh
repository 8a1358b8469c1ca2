#!/usr/bin/env bash
# Issue 14's seeds of the planned approach on the circle (circle-column-planned), in process:
# in 228 a follower 0.12 m from its slot but facing 132 degrees away was taken for on its slot
# and touched its neighbour; 210 and 229 found no path at 0.45 m, fell back to the paper's
# pursuit and touched. Each must now be planned (no fallback logged) and keep its outlines apart.
#   planned_approach_seeds.sh ECHELON ROOT OUT
set -euo pipefail
echelon=$1 root=$2 out=$3
rm -rf "$out" && mkdir -p "$out"
for seed in 210 228 229; do
  "$echelon" --log-level warn run "$root/scenarios/circle-column-planned.yaml" --out "$out/$seed" \
    --in-process --seed "$seed" 2> "$out/$seed.log" > /dev/null
  if grep -q "no transition into" "$out/$seed.log"; then
    echo "seed $seed fell back to pursuit:"; cat "$out/$seed.log"; exit 1
  fi
  /usr/bin/python3 - "$out/$seed/metrics.json" "$seed" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))["contact"]
print("seed %s: planned; smallest gap between outlines %.3f m (robots %s at %.2f s)" % (
    sys.argv[2], c["smallest_clearance_m"], c["robots"], c["t_s"]))
assert c["smallest_clearance_m"] > 0.0, c
PY
done
