#!/usr/bin/env bash
# A follower's process hung and then SIGKILLed under `echelon run` (real time, the circle column at 2 x): the
# simulator brakes it, the supervisor plans around it, the launcher starts its agent again, and
# once it commands again it gets its slot back and settles on it. The run ends normally. The
# smallest gap between outlines is printed, not asserted (see leader_failure.sh). (In
# lockstep the fleet waits for the dead agent instead: a restart within the simulator's
# --dead-after is a pause in wall time, not a loss.)
# With `shared`, robots 2 and 3 are agents of one process (--robots-per-process 2, echelon
# robots): that process is hung and killed, and both are lost, restarted together and back.
set -euo pipefail
echelon=$1 root=$2 out=$3 domain=$4 mode=${5:-alone}
victims="3" per_process=1 pattern="robot .* --domain $domain .*--id 3( |\$)" name="robot 3"
if [ "$mode" = shared ]; then
  victims="2 3" per_process=2 pattern="robots .* --domain $domain .*--ids 2,3( |\$)" name="robots 2,3"
fi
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
ECHELON=$echelon ROOT=$root OUT=$out DOMAIN=$domain PER_PROCESS=$per_process PATTERN=$pattern "$root/scripts/netns-run" bash -c '
  set -uo pipefail
  source "$ROOT/tests/integration/fleet.sh"
  "$ECHELON" --log-level info run "$OUT/scenario.yaml" --out "$OUT/run" --domain "$DOMAIN" \
    --robots-per-process "$PER_PROCESS" 2> "$OUT/run.log" &
  run=$!
  wait_for_line "x real time" "$OUT/run.log" || true
  sleep 2
  # Hung for 1 s, then killed: a process restarted within the loss limit is a pause, not a
  # loss (CI once saw robot 3 command again 0.36 s after the kill), so the hang makes sure the
  # supervisor sees it lost before the launcher starts it again.
  pid=$(pgrep -f "echelon .* $PATTERN") || { echo "no process to kill ($PATTERN)"; exit 1; }
  kill -STOP $pid
  sleep 1
  kill -9 $pid
  wait $run; rc=$?
  fastdds shm clean > /dev/null 2>&1 || true
  [ $rc = 0 ] || { echo "echelon run exited $rc"; grep -E "warn|error" "$OUT/run.log" | tail; exit 1; }
' || exit 1
grep "the $name died (status 137): starting it again" "$out/run.log"
for v in $victims; do
  grep -E "robot $v lost at t = " "$out/run.log"
  grep -E "robot $v back at t = " "$out/run.log"
done
/usr/bin/python3 - "$out" $victims <<'PY'
import csv, json, os, re, sys
d = sys.argv[1]
log = open(os.path.join(d, "run.log")).read()
m = json.load(open(os.path.join(d, "run", "metrics.json")))
rows = list(csv.DictReader(open(os.path.join(d, "run", "trajectory.csv"))))
for v in sys.argv[2:]:
    lost = float(re.search(r"robot %s lost at t = ([0-9.]+)" % v, log).group(1))
    back = float(re.search(r"robot %s back at t = ([0-9.]+)" % v, log).group(1))
    late = max(float(r["error"]) for r in rows if r["robot"] == v and float(r["t"]) >= 38.0)
    print("robot %s lost at %.2f s, back at %.2f s; its worst error over the last 2 s %.3f m" % (v, lost, back, late))
    assert back > lost
    assert late < 0.15, late
print("smallest gap between outlines %.3f m" % m["contact"]["smallest_clearance_m"])
PY
