#!/usr/bin/env bash
# The in-process failover scenario (tests/data/failover.yaml: the leader dead at 15 s, robot 2
# hung 30-40 s) over many seeds (random starts): how often two outlines touch, and when, and
# how far the followers end from their slots. The test runs seed 7 only.
#   tools/failover_seeds.sh OUT_DIR [FIRST LAST]     (default seeds 301-330; about 0.1 s each)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:?usage: failover_seeds.sh OUT_DIR [FIRST LAST]}
first=${2:-301} last=${3:-330}
echelon=${ECHELON:-$root/build/services/echelon}
for s in $(seq "$first" "$last"); do
  "$echelon" --log-level error run "$root/tests/data/failover.yaml" --out "$out/$s" --in-process --seed "$s"
done
/usr/bin/python3 - "$out" "$first" "$last" <<'PY'
import json, os, sys
out, first, last = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
seeds = range(first, last + 1)
m = {s: json.load(open(os.path.join(out, str(s), "metrics.json"))) for s in seeds}
touch = [(s, m[s]["contact"]["t_s"], m[s]["contact"]["robots"]) for s in seeds
         if m[s]["contact"]["smallest_clearance_m"] <= 0]
final = {s: max(r["final_error_m"] for r in m[s]["robots"] if r["role"] == "follower") for s in seeds}
print("%d seeds: contact in %d (before the leader's death at 15 s: %d; 15-30 s: %d; after "
      "robot 2 hangs at 30 s: %d)" % (len(seeds), len(touch), sum(t < 15 for _, t, _ in touch),
      sum(15 <= t < 30 for _, t, _ in touch), sum(t >= 30 for _, t, _ in touch)))
for s, t, r in touch: print("  seed %d: robots %s at %.2f s" % (s, r, t))
print("worst final follower error: %.3f m (median over seeds %.3f m)"
      % (max(final.values()), sorted(final.values())[len(final) // 2]))
PY
