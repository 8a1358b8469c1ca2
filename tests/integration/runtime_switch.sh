#!/usr/bin/env bash
# An operator switches a running formation (line -> wedge) with `echelon formation set`; the
# followers plan the transition and converge to the new formation. A request for an unknown shape is refused with the
# reason and disturbs nothing, as is one with a NaN switch time or one after the run's end. Runs inside a private network namespace.
set -euo pipefail
echelon=$1 root=$2 out=$3 domain=$4
rm -rf "$out" && mkdir -p "$out"
ECHELON=$echelon ROOT=$root OUT=$out DOMAIN=$domain "$root/scripts/netns-run" bash -c '
  set -euo pipefail
  "$ECHELON" run "$ROOT/tests/data/switch.yaml" --out "$OUT/run" --domain "$DOMAIN" --mcap 2> "$OUT/run.log" &
  run=$!
  trap "kill $run 2>/dev/null || true" EXIT  # a failed check must not leave the run going
  # Until the simulator ticks (echelon run now first listens up to 1.5 s for another run on the
  # domain: a fixed second was not always enough in CI, and the status probe found no robot).
  source "$ROOT/tests/integration/fleet.sh"
  wait_for_line "robots up" "$OUT/run.log"
  "$ECHELON" formation list --domain "$DOMAIN" | tee "$OUT/list.txt"
  grep -q "column" "$OUT/list.txt"
  if "$ECHELON" formation set hexagon --domain "$DOMAIN" > "$OUT/refused.txt"; then
    echo "an unknown shape was accepted"; exit 1
  fi
  cat "$OUT/refused.txt"
  grep -q "refused: unknown formation .hexagon." "$OUT/refused.txt"
  # A NaN time never leaves the command line; the manager refuses one after the end of the run.
  if "$ECHELON" formation set wedge --at nan --domain "$DOMAIN" > "$OUT/nan.txt" 2>&1; then
    echo "a NaN switch time was accepted"; exit 1
  fi
  cat "$OUT/nan.txt"
  grep -q "is not a number of seconds" "$OUT/nan.txt"
  if "$ECHELON" formation set wedge --at 1e9 --domain "$DOMAIN" > "$OUT/late.txt"; then
    echo "a switch after the end of the run was accepted"; exit 1
  fi
  cat "$OUT/late.txt"
  grep -q "refused: time .* is after the run.s end" "$OUT/late.txt"
  "$ECHELON" formation set wedge --domain "$DOMAIN" | tee "$OUT/accepted.txt"
  grep -q "accepted: formation .wedge. from t = " "$OUT/accepted.txt"
  "$ECHELON" status --domain "$DOMAIN" --timeout 2 | tee "$OUT/status.txt"
  grep -q "leader" "$OUT/status.txt"
  wait $run
'
# Every follower planned its transition when the requested plan took effect (the scenario asks
# for planned transitions; a fallback to the immediate switch is logged as a warning).
grep "planned transition into .wedge." "$out/run.log"
[ "$(grep -c "planned transition into .wedge." "$out/run.log")" -eq 3 ]
# The recording (--mcap) holds the manager's answers, the new plan and every tick of
# trajectory.csv, as an independent reader decodes them; and the requests the recorder heard (an
# operator command lives for a moment: docs/recording.md says which it can miss).
"$root/tests/mcap/check.sh" "$out/run" --expect-status "unknown formation 'hexagon'" \
  --expect-status "formation 'wedge' from t = " > "$out/mcap.json"
grep -q '"echelon/formation_request"' "$out/mcap.json"
python3 - "$out/mcap.json" <<'PY'
import json, sys
counts = json.load(open(sys.argv[1]))["files"]["run.mcap"]["counts"]
print("mcap:", counts)
assert counts["echelon/formation_request"] >= 1 and counts["echelon/formation_status"] >= 4, counts
assert counts["echelon/formation_plan"] >= 2, counts  # the scenario's first plan and the wedge
PY
# After the switch (about 10 s into the run) every follower settles on its wedge slot: in the
# last 6 s (from 34 s) the error stays below 0.1 m.
python3 - "$out/run/trajectory.csv" <<'PY'
import csv, sys
worst = {}
for r in csv.DictReader(open(sys.argv[1])):
    if r["robot"] != "0" and float(r["t"]) >= 34.0:
        worst[r["robot"]] = max(worst.get(r["robot"], 0.0), float(r["error"]))
print("worst error after 34 s:", worst)
assert len(worst) == 3, worst
assert all(e < 0.1 for e in worst.values()), worst
PY
