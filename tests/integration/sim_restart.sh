#!/usr/bin/env bash
# The simulator SIGKILLed mid-run under `echelon run`, twice, in lockstep (the failover scenario:
# the leader dead from 15 s, robot 2 hung from 30 s to 40 s, so supervisor plans are in force):
# the launcher starts it again with --resume, it goes on from its checkpoint of the tick it was
# killed in, the agents give a tick they had answered the same answer again, and the trajectory
# is the same bytes as the in-process run's: no tick lost, none twice, nothing changed. Then
# once in real time (2x): the run ends normally with the followers on their slots.
set -euo pipefail
echelon=$1 root=$2 out=$3 domain=$4
rm -rf "$out" && mkdir -p "$out"
"$echelon" --log-level warn run "$root/tests/data/failover.yaml" --out "$out/resolved" --in-process
# Lockstep paced at 10x (a ceiling: the trajectory is the same), so that the kills land mid-run.
/usr/bin/python3 - "$out/resolved/scenario.yaml" "$out" <<'PY'
import sys, yaml
s = yaml.safe_load(open(sys.argv[1]))
s["timing"]["realtime_factor"] = 10
open(sys.argv[2] + "/lockstep.yaml", "w").write(yaml.safe_dump(s))
s["timing"].update({"mode": "realtime", "realtime_factor": 2})
s["duration_s"] = 30
s["faults"] = {"loss_after_s": 0.5}
s["metrics"] = {"window_start_s": 20, "settling_threshold_m": 0.1, "clearance_from_s": 0}
open(sys.argv[2] + "/realtime.yaml", "w").write(yaml.safe_dump(s))
PY
"$echelon" --log-level warn run "$out/lockstep.yaml" --out "$out/in-process" --in-process
ECHELON=$echelon ROOT=$root OUT=$out DOMAIN=$domain "$root/scripts/netns-run" bash -c '
  set -uo pipefail
  source "$ROOT/tests/integration/fleet.sh"
  kill_sim() { pkill -9 -f "echelon .* sim .* --domain $DOMAIN " || { echo "no simulator to kill"; exit 1; }; }
  "$ECHELON" --log-level info run "$OUT/lockstep.yaml" --out "$OUT/lockstep" --domain "$DOMAIN" 2> "$OUT/lockstep.log" &
  run=$!
  wait_for_line "x real time" "$OUT/lockstep.log" || true
  sleep 1
  kill_sim
  wait_for_line "resuming from its checkpoint" "$OUT/lockstep.log" || { echo "no resumed simulator"; exit 1; }
  sleep 1
  kill_sim
  wait $run; rc=$?
  [ $rc = 0 ] || { echo "lockstep: echelon run exited $rc"; grep -E "warn|error" "$OUT/lockstep.log" | tail -20; exit 1; }
  "$ECHELON" --log-level info run "$OUT/realtime.yaml" --out "$OUT/realtime" --domain "$DOMAIN" 2> "$OUT/realtime.log" &
  run=$!
  wait_for_line "x real time" "$OUT/realtime.log" || true
  sleep 3
  kill_sim
  wait $run; rc=$?
  fastdds shm clean > /dev/null 2>&1 || true
  [ $rc = 0 ] || { echo "real time: echelon run exited $rc"; grep -E "warn|error" "$OUT/realtime.log" | tail -20; exit 1; }
' || exit 1
grep -c "the simulator died (status 137): starting it again" "$out/lockstep.log"
grep "resuming from its checkpoint" "$out/lockstep.log"
cmp "$out/lockstep/trajectory.csv" "$out/in-process/trajectory.csv"
echo "lockstep, the simulator killed twice: identical to the in-process run ($(wc -l < "$out/in-process/trajectory.csv") lines)"
grep "resuming from its checkpoint" "$out/realtime.log"
# No robot is silent here: the simulator's own downtime must not count as theirs (it once took
# every robot for lost on resuming, and promoted robot 1 over the live leader).
if grep " lost at t = " "$out/realtime.log"; then echo "real time: a robot was taken for lost"; exit 1; fi
/usr/bin/python3 - "$out" <<'PY'
import csv, json, os, sys
d = sys.argv[1]
m = json.load(open(os.path.join(d, "lockstep", "metrics.json")))
assert m["complete"] and m["ended"] == "finished", (m["complete"], m["ended"])
m = json.load(open(os.path.join(d, "realtime", "metrics.json")))
rows = list(csv.DictReader(open(os.path.join(d, "realtime", "trajectory.csv"))))
ticks = {int(r["tick"]) for r in rows}
print("real time, the simulator killed once: %d of 1501 ticks recorded, ended %s" % (len(ticks), m["ended"]))
assert m["ended"] == "finished", m["ended"]
assert len(ticks) >= 0.9 * 1501, len(ticks)
for r in m["robots"]:
    if r["role"] == "follower":
        print("robot %d: final error %.3f m" % (r["robot"], r["final_error_m"]))
        assert r["final_error_m"] < 0.15, r
PY
