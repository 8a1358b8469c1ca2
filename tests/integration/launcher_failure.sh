#!/usr/bin/env bash
# The launcher's own faults: `echelon run` SIGKILLed mid-run takes every service with it (they
# get SIGTERM from the kernel, parent-death signal) and the recorder still writes what it had;
# SIGHUP stops the run like Ctrl-C (exit 130); a run past --timeout stops with exit 124 and its
# metrics say "timeout". Every results file stays valid JSON.
set -euo pipefail
echelon=$1 root=$2 out=$3 domain=$4
rm -rf "$out" && mkdir -p "$out"
ECHELON=$echelon ROOT=$root OUT=$out DOMAIN=$domain "$root/scripts/netns-run" bash -c '
  set -uo pipefail
  scenario=$ROOT/tests/data/switch.yaml
  services() { pgrep -f "echelon .* --domain $DOMAIN( |$)" || true; }
  wait_for_run() {  # until the simulator is ticking (its progress line)
    for _ in $(seq 100); do grep -q "x real time" "$1" 2>/dev/null && return 0; sleep 0.1; done
    echo "the run did not start: $(tail -5 "$1")"; return 1
  }
  gone_within() {  # every service of the domain exits within $1 s
    for _ in $(seq $(( $1 * 10 ))); do [ -z "$(services)" ] && return 0; sleep 0.1; done
    echo "left running: $(services | xargs -r ps -o pid,args -p)"; return 1
  }

  # 1. SIGKILL: nothing survives it, and the recorder writes what it had.
  "$ECHELON" --log-level info run "$scenario" --out "$OUT/killed" --domain "$DOMAIN" 2> "$OUT/killed.log" &
  run=$!
  wait_for_run "$OUT/killed.log" || exit 1
  kill -9 $run
  wait $run 2>/dev/null
  gone_within 10 || exit 1
  echo "SIGKILL: every service stopped"

  # 2. SIGHUP (the terminal closed): stopped like Ctrl-C.
  "$ECHELON" --log-level info run "$scenario" --out "$OUT/hup" --domain "$DOMAIN" 2> "$OUT/hup.log" &
  run=$!
  wait_for_run "$OUT/hup.log" || exit 1
  kill -HUP $run
  wait $run; rc=$?
  [ $rc = 130 ] || { echo "SIGHUP: exit status $rc, expected 130"; exit 1; }
  gone_within 5 || exit 1
  echo "SIGHUP: exit 130, every service stopped"

  # 3. --timeout: exit 124, not the 130 of an interrupt.
  "$ECHELON" --log-level info run "$scenario" --out "$OUT/timeout" --domain "$DOMAIN" --timeout 4 \
    2> "$OUT/timeout.log"
  rc=$?
  [ $rc = 124 ] || { echo "timeout: exit status $rc, expected 124"; tail "$OUT/timeout.log"; exit 1; }
  grep -q "did not finish within 4 s" "$OUT/timeout.log"
  gone_within 5 || exit 1
  echo "timeout: exit 124"
  fastdds shm clean > /dev/null 2>&1 || true
' || exit 1
python3 - "$out" <<'PY'
import csv, json, os, sys
out = sys.argv[1]
for case, ended in (("killed", "interrupted"), ("hup", "interrupted"), ("timeout", "timeout")):
    m = json.load(open(os.path.join(out, case, "metrics.json")))  # valid JSON, or this throws
    rows = list(csv.DictReader(open(os.path.join(out, case, "trajectory.csv"))))
    print("%s: ended %s, %d rows up to t = %s s, complete %s, notes %s"
          % (case, m["ended"], len(rows), rows[-1]["t"] if rows else "-", m["complete"], m["notes"]))
    assert m["ended"] == ended, (case, m["ended"])
    assert not m["complete"], case
    assert rows and 0 < float(rows[-1]["t"]) < m["duration_s"], case
PY
