#!/usr/bin/env bash
# A follower's process hung and then SIGKILLed under `echelon run` (real time, the circle column at 2 x): the
# simulator brakes it, the supervisor plans around it, the launcher starts its agent again, and
# once it commands again it gets its slot back and settles on it. The run ends normally. The
# smallest gap between outlines is printed, not asserted (see leader_failure.sh). (In
# lockstep the fleet waits for the dead agent instead: a restart within the simulator's
# --dead-after is a pause in wall time, not a loss.)
set -euo pipefail
echelon=$1 root=$2 out=$3 domain=$4
rm -rf "$out" && mkdir -p "$out"
"$echelon" --log-level warn run "$root/tests/data/failover.yaml" --out "$out/resolved" --in-process
/usr/bin/python3 - "$out/resolved/scenario.yaml" > "$out/scenario.yaml" <<'PY'
import sys, yaml
s = yaml.safe_load(open(sys.argv[1]))
s["faults"] = {"loss_after_s": 0.5}
s["duration_s"] = 40
s["timing"].update({"mode": "realtime", "realtime_factor": 2})
s["metrics"] = {"window_start_s": 30, "settling_threshold_m": 0.1, "clearance_from_s": 0}
print(yaml.safe_dump(s))
PY
ECHELON=$echelon ROOT=$root OUT=$out DOMAIN=$domain "$root/scripts/netns-run" bash -c '
  set -uo pipefail
  source "$ROOT/tests/integration/fleet.sh"
  "$ECHELON" --log-level info run "$OUT/scenario.yaml" --out "$OUT/run" --domain "$DOMAIN" 2> "$OUT/run.log" &
  run=$!
  wait_for_line "x real time" "$OUT/run.log" || true
  sleep 2
  # Hung for 1 s, then killed: a process restarted within the loss limit is a pause, not a
  # loss (CI once saw robot 3 command again 0.36 s after the kill), so the hang makes sure the
  # supervisor sees it lost before the launcher starts it again.
  pid=$(pgrep -f "echelon .* robot .* --domain $DOMAIN .*--id 3( |$)") || { echo "no robot 3 to kill"; exit 1; }
  kill -STOP $pid
  sleep 1
  kill -9 $pid
  wait $run; rc=$?
  fastdds shm clean > /dev/null 2>&1 || true
  [ $rc = 0 ] || { echo "echelon run exited $rc"; grep -E "warn|error" "$OUT/run.log" | tail; exit 1; }
' || exit 1
grep "the robot 3 died (status 137): starting it again" "$out/run.log"
grep -E "robot 3 lost at t = " "$out/run.log"
grep -E "robot 3 back at t = " "$out/run.log"
/usr/bin/python3 - "$out" <<'PY'
import csv, json, os, re, sys
d = sys.argv[1]
log = open(os.path.join(d, "run.log")).read()
lost = float(re.search(r"robot 3 lost at t = ([0-9.]+)", log).group(1))
back = float(re.search(r"robot 3 back at t = ([0-9.]+)", log).group(1))
m = json.load(open(os.path.join(d, "run", "metrics.json")))
rows = list(csv.DictReader(open(os.path.join(d, "run", "trajectory.csv"))))
late = max(float(r["error"]) for r in rows if r["robot"] == "3" and float(r["t"]) >= 38.0)
print("robot 3 lost at %.2f s, back at %.2f s; its worst error over the last 2 s %.3f m; smallest gap "
      "between outlines %.3f m" % (lost, back, late, m["contact"]["smallest_clearance_m"]))
assert back > lost
assert late < 0.15, late
PY
