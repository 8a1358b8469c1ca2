#!/usr/bin/env bash
# echelon sweep end to end on a small grid: one row per cell, seed and compensation, the
# heatmaps drawn, the perfect cell without compensation equal to a plain in-process run of the
# scenario (same seed), and the cells' delay and loss doing what they say (a 200 ms delay
# without compensation hurts; compensation wins most of it back).
set -euo pipefail
echelon=$1 root=$2 out=$3
rm -rf "$out" && mkdir -p "$out"
"$echelon" --log-level warn sweep "$root/tests/data/sweep-circle.yaml" --out "$out/sweep" \
  --delay-ms 0,200 --loss 0,0.3 --seeds 11-12 --jobs 2 2> "$out/progress.txt"
for f in sweep.csv sweep-summary.csv sweep-rms.png sweep-settling.png sweep-contact.png; do
  [ -s "$out/sweep/$f" ] || { echo "missing $f"; exit 1; }
done
"$echelon" --log-level warn run "$root/tests/data/sweep-circle.yaml" --out "$out/plain" --in-process --seed 11
python3 - "$out" <<'PY'
import csv, json, math, os, sys
out = sys.argv[1]
rows = list(csv.DictReader(open(os.path.join(out, "sweep", "sweep.csv"))))
assert len(rows) == 2 * 2 * 2 * 2, len(rows)  # delays x losses x seeds x compensation
cell = lambda d, p, s, c: next(r for r in rows if float(r["delay_ms"]) == d and float(r["loss"]) == p
                              and int(r["seed"]) == s and int(r["compensation"]) == c)
m = json.load(open(os.path.join(out, "plain", "metrics.json")))
f = [r["rms_error_after_window_m"] for r in m["robots"] if r["role"] == "follower"]
plain = math.sqrt(sum(x * x for x in f) / len(f))
swept = float(cell(0, 0, 11, 0)["formation_rms_after_m"])
print("perfect cell %.6g, plain run %.6g" % (swept, plain))
assert abs(swept - plain) <= 1e-5 * max(plain, 1e-9), (swept, plain)
for s in (11, 12):
    bad, fixed = (float(cell(200, 0.3, s, c)["formation_rms_after_m"]) for c in (0, 1))
    base = float(cell(0, 0, s, 0)["formation_rms_after_m"])
    print("seed %d: perfect %.3f, 200 ms / 30 %% without %.3f, with compensation %.3f" % (s, base, bad, fixed))
    assert bad > base and fixed < bad, (s, base, bad, fixed)
PY
