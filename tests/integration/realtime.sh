#!/usr/bin/env bash
# Real-time mode end to end: the simulator paces the ticks by the wall clock (2x) and applies
# the newest torque within its lifespan. The run must record nearly every tick with the torque
# its robot sent for it, and the followers must hold the column as they do in lockstep: every
# follower within 0.1 m of its slot at the end, RMS from 20 s below 0.05 m.
# On failure it says what happened (the run's exit, how many rows were recorded) and shows the
# services' log, instead of a traceback.
set -uo pipefail
echelon=$1 root=$2 out=$3 domain=$4
rm -rf "$out" && mkdir -p "$out"
. "$(dirname "$0")/run_or_explain.sh"
run_or_explain "$out/run.log" "$root/tests/data/realtime-circle.yaml" --out "$out/run" --domain "$domain"
python3 - "$out/run" "$out/run.log" <<'PY'
import csv, json, os, sys
def fail(why):
    print("FAILED: " + why)
    print("the run's log (warnings, errors and the recorder's lines):")
    for line in open(sys.argv[2]):
        if any(w in line for w in ("warn", "error", "critical", "record")):
            print("  " + line.rstrip())
    sys.exit(1)
path = os.path.join(sys.argv[1], "trajectory.csv")
if not os.path.exists(path):
    fail("no trajectory.csv was written")
rows = list(csv.DictReader(open(path)))
if not rows:
    fail("trajectory.csv has no rows: the recorder recorded nothing")
ticks = {int(r["tick"]) for r in rows}
unanswered = sum(1 for r in rows if r["status"] == "255") / len(rows)
print("real time: %d ticks recorded, %.1f %% of rows without a torque for their tick" % (len(ticks), 100 * unanswered))
if len(ticks) < 0.95 * 1501:   # 30 s at 50 Hz: states may be dropped, few
    fail("only %d of 1501 ticks recorded" % len(ticks))
if unanswered >= 0.05:
    fail("%.1f %% of rows have no torque for their tick" % (100 * unanswered))
m = json.load(open(os.path.join(sys.argv[1], "metrics.json")))
if m["mode"] != "dds-realtime":
    fail("mode is " + m["mode"])
for r in m["robots"]:
    if r["role"] == "follower":
        print("robot %d: final error %.3f m, RMS from 20 s %.3f m" % (r["robot"], r["final_error_m"], r["rms_error_after_window_m"]))
        if r["final_error_m"] >= 0.1 or r["rms_error_after_window_m"] >= 0.05:
            fail("robot %d does not hold the column: %s" % (r["robot"], r))
PY
