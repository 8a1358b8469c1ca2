#!/usr/bin/env bash
# echelon net set on a running real-time system (the transport model): 3 s into the run the
# links into robot 1 go from 50 ms to 150 ms; robot 1 answers, echelon status shows the new
# configuration and what is measured, and the links into the other robots stay as they were.
# Requests naming a robot that is not in the run, or a loss above 1, are refused with the reason.
set -uo pipefail
echelon=$1 root=$2 out=$3 domain=$4
rm -rf "$out" && mkdir -p "$out"
ECHELON=$echelon ROOT=$root OUT=$out DOMAIN=$domain "$root/scripts/netns-run" bash -c '
  "$ECHELON" --log-level info run "$ROOT/tests/data/transport-circle.yaml" --out "$OUT/run" \
    --domain "$DOMAIN" > "$OUT/run.log" 2>&1 & run=$!
  sleep 4
  "$ECHELON" net set --domain "$DOMAIN" --to 1 --delay-ms 150 --loss 0.2 > "$OUT/set.txt" 2>&1
  echo "exit $?" >> "$OUT/set.txt"
  sleep 1
  "$ECHELON" status --domain "$DOMAIN" --timeout 10 > "$OUT/status.txt" 2>&1
  "$ECHELON" net set --domain "$DOMAIN" --from 9 --delay-ms 10 --loss 0 --timeout 3 > "$OUT/unknown.txt" 2>&1
  echo "exit $?" >> "$OUT/unknown.txt"
  "$ECHELON" net set --domain "$DOMAIN" --delay-ms 10 --loss 2 > "$OUT/bad.txt" 2>&1
  echo "exit $?" >> "$OUT/bad.txt"
  wait $run
  echo "run exit $?" > "$OUT/run.exit"
'
for f in set unknown bad status; do echo "--- $f"; cat "$out/$f.txt"; done
grep -q "run exit 0" "$out/run.exit" || { echo "FAILED: the run did not end cleanly"; grep -E "warn|error" "$out/run.log" | tail; exit 1; }
grep -q "robot 1: accepted: 3 link(s) into robot 1 now 150.0 ms" "$out/set.txt" && grep -q "exit 0" "$out/set.txt" ||
  { echo "FAILED: robot 1 did not take the new links"; exit 1; }
grep -q "refused: no robot 9 in this run" "$out/unknown.txt" && grep -q "exit 1" "$out/unknown.txt" ||
  { echo "FAILED: a request naming robot 9 was not refused with the reason"; exit 1; }
grep -q -- "--loss: is a probability: at most 1" "$out/bad.txt" && grep -q "exit 2" "$out/bad.txt" ||
  { echo "FAILED: a loss of 2 was not refused"; exit 1; }
grep -Eq "^ *0->1 +transport +150.0 ms" "$out/status.txt" || { echo "FAILED: status does not show the new configuration"; exit 1; }
python3 - "$out/run/metrics.json" <<'PY'
import json, sys
links = {(l["from"], l["to"]): l for l in json.load(open(sys.argv[1]))["links"]}
into1, into2 = links[(0, 1)], links[(0, 2)]
print("0 -> 1: configured %.0f ms, median %.1f ms; 0 -> 2: configured %.0f ms, median %.1f ms" % (
    into1["configured_delay_ms"], into1["median_latency_ms"], into2["configured_delay_ms"], into2["median_latency_ms"]))
# 4 s at 50 ms, then 12 s at 150 ms: most of the samples came late.
assert into1["configured_delay_ms"] == 150 and into1["median_latency_ms"] > 140, into1
assert into2["configured_delay_ms"] == 50 and abs(into2["median_latency_ms"] - 50) < 5, into2
PY
