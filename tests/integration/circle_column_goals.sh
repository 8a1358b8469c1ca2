#!/usr/bin/env bash
# Issue goals for the paper's Figs. 22-23 (circle, column of three, random non-overlapping
# starts within 3 m of the desired poses): in every one of 20 seeds, every follower is within
# 0.10 m of its desired pose by 20 s and its RMS error from 20 s on is below 0.05 m. On the
# in-process runner, which a lockstep DDS run equals byte for byte.
set -euo pipefail
echelon=$1 root=$2 out=$3
rm -rf "$out" && mkdir -p "$out"
for seed in $(seq 1 20); do
  "$echelon" --log-level warn run "$root/scenarios/circle-column.yaml" --out "$out/$seed" \
    --in-process --seed "$seed"
done
python3 - "$out" <<'PY'
import json, os, sys
worst_settle = worst_rms = 0.0
for seed in range(1, 21):
    m = json.load(open(os.path.join(sys.argv[1], str(seed), "metrics.json")))
    for r in m["robots"]:
        if r["role"] != "follower":
            continue
        worst_settle = max(worst_settle, r["settling_time_s"])
        worst_rms = max(worst_rms, r["rms_error_after_window_m"])
        assert r["settling_time_s"] < 20.0, (seed, r)
        assert r["rms_error_after_window_m"] < 0.05, (seed, r)
print("20 seeds: worst settling %.2f s (< 20), worst RMS from 20 s %.4f m (< 0.05)" % (worst_settle, worst_rms))
PY
