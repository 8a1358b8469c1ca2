#!/usr/bin/env bash
# A robot process killed in the middle of a run: the simulator notices (its torque writer
# unmatches, or it stays silent past --dead-after), applies zero torque to it and carries on;
# the other robots keep their formation, `echelon status` shows it as not alive, and the run
# ends normally.
set -euo pipefail
echelon=$1 root=$2 out=$3 domain=$4
rm -rf "$out" && mkdir -p "$out"
"$echelon" --log-level warn run "$root/tests/data/switch.yaml" --out "$out/resolved" --in-process
# Paced at 2 x (20 s of wall time) rather than the file's 4 x: the status probe, started 2 s
# after the kill, needs the run to last while it discovers a domain of seven participants, one
# of them dead and not yet expired (on a loaded machine that took more than the 4 s the 4 x
# run leaves).
scenario=$out/scenario.yaml
sed -E 's/realtime_factor: [0-9.]+/realtime_factor: 2/' "$out/resolved/scenario.yaml" > "$scenario"
grep -q "realtime_factor: 2" "$scenario"
# On any failure, say which step failed and show the simulator's log and the status table.
explain() {
  echo "FAILED at line $1: $2"
  [ -f "$out/steps.txt" ] && { echo "--- exit statuses"; cat "$out/steps.txt"; }
  [ -f "$out/status.txt" ] && { echo "--- echelon status"; cat "$out/status.txt"; }
  [ -f "$out/sim.log" ] && { echo "--- simulator log (last 30 lines)"; tail -30 "$out/sim.log"; }
}
trap 'explain $LINENO "$BASH_COMMAND"' ERR
ECHELON=$echelon ROOT=$root OUT=$out DOMAIN=$domain SCENARIO=$scenario "$root/scripts/netns-run" bash -c '
  set -uo pipefail
  source "$ROOT/tests/integration/fleet.sh"
  start_fleet "$SCENARIO" "$DOMAIN" "$OUT/dds" "$OUT/sim.log" 0 1 2 3
  sleep 4
  kill -9 ${robot_pid[3]}
  # The operator sees it: robot 3 is not alive, the others are.
  sleep 2
  "$ECHELON" status --domain "$DOMAIN" --timeout 10 > "$OUT/status.txt"; st=$?
  wait $sim; sim_rc=$?
  wait $rec; rec_rc=$?
  kill $man 2>/dev/null || true
  wait || true
  fastdds shm clean > /dev/null 2>&1 || true  # the killed robot left its segments behind
  echo "status $st, sim $sim_rc, recorder $rec_rc" > "$OUT/steps.txt"
  [ $st = 0 ] && [ $sim_rc = 0 ] && [ $rec_rc = 0 ]
'
grep -E "robot 3 (left|sent no torque)" "$out/sim.log"
grep -E "robot 3: no command for .* brake it to a stop" "$out/sim.log"
# The supervisor re-plans the formation without it (its slot left empty).
grep -E "robot 3 lost at t = " "$out/sim.log"
grep -E "re-planned at t = .* followers 1, 2 " "$out/sim.log"
# Robot 3 shows as NO, or not at all: once in CI (a loaded machine) the simulator's and the
# manager's endpoints matched the status tool only after it had looked, while the robots'
# matched at once (the two are the ones matched with the killed robot, whose lease had not run
# out yet), and the world is what lists robots.
cat "$out/status.txt"
if grep -Eq "^3 .* yes" "$out/status.txt"; then echo "the killed robot shows as alive"; exit 1; fi
[ "$(grep -Ec "^[0-2] .* yes" "$out/status.txt")" = 3 ]
python3 - "$out/dds/trajectory.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
ticks = {int(r["tick"]) for r in rows}
assert max(ticks) == 2000, max(ticks)  # the run went to its end (40 s at 50 Hz)
dead = [r for r in rows if r["robot"] == "3" and r["status"] == "255"]
assert dead and float(dead[0]["t"]) < 30.0, "robot 3 never stopped answering"
# Its motor drivers brake it to a stop (1 m/s^2 from at most 0.7 m/s): not coasting on.
t_dead = float(dead[0]["t"])
late = [abs(float(r["speed"])) for r in dead if float(r["t"]) > t_dead + 2.0]
assert late and max(late) < 0.01, "robot 3 still moves %.3f m/s two seconds after it went silent" % max(late)
others = [r for r in rows if r["robot"] in ("1", "2") and float(r["t"]) > 30.0]
assert all(r["status"] == "0" for r in others)
worst = max(float(r["error"]) for r in others)
print("robot 3 silent from t = %s s; robots 1 and 2 after 30 s: worst error %.3f m" % (dead[0]["t"], worst))
assert worst < 0.1, worst
PY
