#!/usr/bin/env bash
# Two runs on one domain would take each other's plans and ticks: a second `echelon run` on a
# domain in use is refused with the reason (exit 2) and the first run is not disturbed.
set -euo pipefail
echelon=$1 root=$2 out=$3 domain=$4
rm -rf "$out" && mkdir -p "$out"
ECHELON=$echelon ROOT=$root OUT=$out DOMAIN=$domain "$root/scripts/netns-run" bash -c '
  set -uo pipefail
  source "$ROOT/tests/integration/fleet.sh"
  "$ECHELON" --log-level info run "$ROOT/tests/data/switch.yaml" --out "$OUT/first" --domain "$DOMAIN" \
    2> "$OUT/first.log" &
  first=$!
  wait_for_line "x real time" "$OUT/first.log" || true
  "$ECHELON" run "$ROOT/tests/data/short-circle.yaml" --out "$OUT/second" --domain "$DOMAIN" \
    > "$OUT/second.log" 2>&1
  rc=$?
  cat "$OUT/second.log"
  [ $rc = 2 ] || { echo "the second run exited $rc, expected 2"; kill $first; exit 1; }
  # The probe lists whom it heard before it stopped (at the first participant of a run, or
  # after 1.5 s): under load that can be any part of the fleet.
  grep -q "domain $DOMAIN is in use (participants: echelon\." "$OUT/second.log" || exit 1
  [ ! -e "$OUT/second/trajectory.csv" ] || { echo "the second run wrote results"; exit 1; }
  wait $first; rc=$?
  [ $rc = 0 ] || { echo "the first run exited $rc"; tail "$OUT/first.log"; exit 1; }
  echo "the first run finished undisturbed"
'
python3 - "$out/first/metrics.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
assert m["complete"], m["notes"]
print("first run complete:", m["recording"])
PY
