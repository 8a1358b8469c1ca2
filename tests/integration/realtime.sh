#!/usr/bin/env bash
# Real-time mode end to end: the simulator paces the ticks by the wall clock (5x) and applies
# the newest torque within its lifespan. The run must record nearly every tick with the torque
# its robot sent for it, and the followers must hold the column as they do in lockstep: every
# follower within 0.1 m of its slot at the end, RMS from 20 s below 0.05 m.
set -euo pipefail
echelon=$1 root=$2 out=$3 domain=$4
rm -rf "$out" && mkdir -p "$out"
"$root/scripts/netns-run" "$echelon" --log-level warn run "$root/tests/data/realtime-circle.yaml" \
  --out "$out/run" --domain "$domain"
python3 - "$out/run" <<'PY'
import csv, json, os, sys
rows = list(csv.DictReader(open(os.path.join(sys.argv[1], "trajectory.csv"))))
ticks = {int(r["tick"]) for r in rows}
unanswered = sum(1 for r in rows if r["status"] == "255") / len(rows)
print("real time: %d ticks recorded, %.1f %% of rows without a torque for their tick" % (len(ticks), 100 * unanswered))
assert len(ticks) >= 0.95 * 1501, len(ticks)   # 30 s at 50 Hz: states may be dropped, few
assert unanswered < 0.05, unanswered
m = json.load(open(os.path.join(sys.argv[1], "metrics.json")))
assert m["mode"] == "dds-realtime", m["mode"]
for r in m["robots"]:
    if r["role"] == "follower":
        print("robot %d: final error %.3f m, RMS from 20 s %.3f m" % (r["robot"], r["final_error_m"], r["rms_error_after_window_m"]))
        assert r["final_error_m"] < 0.1, r
        assert r["rms_error_after_window_m"] < 0.05, r
PY
