#!/usr/bin/env bash
# The leader's process SIGKILLed mid-run, in lockstep and in real time (the circle column, paced
# at 2 x): the simulator's drivers brake it to rest, the supervisor takes it as lost within
# 0.5 s of sim time and promotes robot 1 (the first follower by rank) within 1 s, robots 2 and
# 3 settle on their slots on it, `echelon status` shows robot 1 leading, and the log says all of
# it. The smallest gap between outlines is printed, not asserted: the re-formation is not
# collision-free in every case (once in CI robots 2 and 3 touched, 6 s after the promotion);
# keeping robots apart is the safety layer's (issue 18).
#   leader_failure.sh ECHELON ROOT OUT DOMAIN MODE   (MODE: lockstep or realtime; CMake makes a
#   test of each, the real-time one labelled wall_clock: not under the sanitizers)
set -euo pipefail
echelon=$1 root=$2 out=$3 domain=$4 mode=$5
rm -rf "$out" && mkdir -p "$out"
"$echelon" --log-level warn run "$root/tests/data/failover.yaml" --out "$out/resolved" --in-process
{
  mkdir -p "$out/$mode"
  # The failover scenario without its in-process faults, 40 s at 2 x in this mode.
  /usr/bin/python3 - "$out/resolved/scenario.yaml" "$mode" > "$out/$mode/scenario.yaml" <<'PY'
import sys, yaml
s = yaml.safe_load(open(sys.argv[1]))
s["faults"] = {"loss_after_s": 0.5}
s["duration_s"] = 40
s["timing"].update({"mode": sys.argv[2], "realtime_factor": 2})
s["metrics"] = {"window_start_s": 30, "settling_threshold_m": 0.1, "clearance_from_s": 0}
print(yaml.safe_dump(s))
PY
  ECHELON=$echelon ROOT=$root OUT=$out/$mode DOMAIN=$domain "$root/scripts/netns-run" bash -c '
    set -uo pipefail
    source "$ROOT/tests/integration/fleet.sh"
    start_fleet "$OUT/scenario.yaml" "$DOMAIN" "$OUT/run" "$OUT/sim.log" 0 1 2 3
    wait_for_line "robots up" "$OUT/sim.log" || true
    sleep 4
    kill -9 ${robot_pid[0]}
    sleep 4
    "$ECHELON" status --domain "$DOMAIN" --timeout 10 > "$OUT/status.txt"; st=$?
    wait $sim; sim_rc=$?
    wait $rec; rec_rc=$?
    kill $man 2>/dev/null; wait
    fastdds shm clean > /dev/null 2>&1
    echo "status $st, sim $sim_rc, recorder $rec_rc"
    [ $st = 0 ] && [ $sim_rc = 0 ] && [ $rec_rc = 0 ]
  ' || { echo "FAILED ($mode)"; tail -20 "$out/$mode/sim.log"; exit 1; }
  grep -E "robot 0 lost at t = " "$out/$mode/sim.log"
  grep -E "robot 1 promoted at t = " "$out/$mode/sim.log"
  cat "$out/$mode/status.txt"
  grep -Eq "^1 +leader " "$out/$mode/status.txt" || { echo "status does not show robot 1 leading"; exit 1; }
  /usr/bin/python3 - "$out/$mode" <<'PY'
import csv, json, os, re, sys
d = sys.argv[1]
log = open(os.path.join(d, "sim.log")).read()
lost = float(re.search(r"robot 0 lost at t = ([0-9.]+)", log).group(1))
promoted = float(re.search(r"robot 1 promoted at t = ([0-9.]+)", log).group(1))
rows = list(csv.DictReader(open(os.path.join(d, "run", "trajectory.csv"))))
m = json.load(open(os.path.join(d, "run", "metrics.json")))
silent = [float(r["t"]) for r in rows if r["robot"] == "0" and r["status"] == "255"]
died = min(silent)
late = {i: max(float(r["error"]) for r in rows if r["robot"] == i and float(r["t"]) >= 35.0) for i in "123"}
print("%s: leader silent from %.2f s, lost at %.2f s, robot 1 promoted at %.2f s; worst error from 35 s %s; "
      "smallest gap between outlines %.3f m" % (os.path.basename(d), died, lost, promoted,
      {k: round(v, 3) for k, v in late.items()}, m["contact"]["smallest_clearance_m"]))
assert promoted - died <= 1.0 + 0.02, (died, promoted)  # within 1 s of sim time
assert late["1"] < 0.1 and late["2"] < 0.15 and late["3"] < 0.15, late
speed = [abs(float(r["speed"])) for r in rows if r["robot"] == "0" and float(r["t"]) > died + 2.0]
assert max(speed) < 0.01, max(speed)  # the dead leader braked to rest
PY
}
