#!/usr/bin/env bash
# The formation manager SIGKILLed mid-run: `echelon run` starts it again, it takes the plans in
# force from the simulator (which keeps them all) and counts its epochs on from them, and it
# serves the operator: a formation switch requested after the restart is accepted and carried
# out; the run ends normally. SCENARIO (tests/data/, default switch.yaml: paced lockstep) may be
# the real-time one: there the fleet runs on the wall clock while the manager is away.
set -euo pipefail
echelon=$1 root=$2 out=$3 domain=$4 scenario=${5:-switch.yaml}
rm -rf "$out" && mkdir -p "$out"
ECHELON=$echelon ROOT=$root OUT=$out DOMAIN=$domain SCENARIO=$scenario "$root/scripts/netns-run" bash -c '
  set -uo pipefail
  source "$ROOT/tests/integration/fleet.sh"
  "$ECHELON" --log-level info run "$ROOT/tests/data/$SCENARIO" --out "$OUT/run" --domain "$DOMAIN" \
    2> "$OUT/run.log" &
  run=$!
  wait_for_line "x real time" "$OUT/run.log" || true
  pkill -9 -f "echelon .* manager .* --domain $DOMAIN( |$)" || { echo "no manager to kill"; exit 1; }
  wait_for_line "manager restarted" "$OUT/run.log" || true
  "$ECHELON" formation set wedge --domain "$DOMAIN" | tee "$OUT/accepted.txt"
  wait $run; rc=$?
  fastdds shm clean > /dev/null 2>&1 || true
  [ $rc = 0 ] || { echo "echelon run exited $rc"; grep -E "warn|error" "$OUT/run.log" | tail; exit 1; }
' || exit 1
grep "the manager died (status 137): starting it again" "$out/run.log"
grep "manager restarted: 1 plan(s) in force, epochs go on from 1" "$out/run.log"
grep -q "accepted: formation .wedge. from t = .* (epoch 2)" "$out/accepted.txt"
# The followers switched to the wedge the restarted manager planned.
[ "$(grep -c "planned transition into .wedge." "$out/run.log")" -eq 3 ]
python3 - "$out/run" <<'PY'
import json, os, sys
m = json.load(open(os.path.join(sys.argv[1], "metrics.json")))
assert m["complete"], m["notes"]
print("complete run; final errors", [round(r["final_error_m"], 3) for r in m["robots"]])
PY
