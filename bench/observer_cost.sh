#!/usr/bin/env bash
# What the observers cost the control loop: the README's scenario over DDS in lockstep, runs
# alternated (so that the machine's drift falls on every mode) in a private network namespace:
#   plain     the run alone (the baseline, measured in the same invocation)
#   mcap      echelon run --mcap (the recorder also writes run.mcap)
#   monitor   echelon monitor on the run's domain, with one page's event stream open (curl)
#   ros2      echelon ros2-bridge on the run's domain (publishing odometry, transforms, clock and
#             markers at its default rates; no ROS 2 subscriber)
# Prints each mode's median control tick and wall time, and the files' sizes.
#   bench/observer_cost.sh [RUNS (default 6)] [BUILD_DIR (default build)]
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-6} build=${2:-build}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
OUT=$out RUNS=$runs ECHELON=$PWD/$build/services/echelon ROOT=$PWD scripts/netns-run bash -c '
  set -euo pipefail
  source "$ROOT/tests/integration/fleet.sh"
  domain=91
  for i in $(seq "$RUNS"); do
    for mode in plain mcap monitor ros2; do
      rm -rf "$OUT/run"
      flag=()
      if [ $mode = mcap ]; then flag=(--mcap); fi
      if [ $mode = monitor ]; then
        : > "$OUT/monitor.out"
        "$ECHELON" --log-level warn monitor --domain $domain --listen 127.0.0.1:0 > "$OUT/monitor.out" &
        monitor=$!
        wait_for_line "http://" "$OUT/monitor.out"
        curl -s -N "$(grep -o "http://[^ ]*" "$OUT/monitor.out")api/events" > /dev/null &
        page=$!
      fi
      if [ $mode = ros2 ]; then
        : > "$OUT/bridge.log"
        "$ECHELON" ros2-bridge --domain $domain 2> "$OUT/bridge.log" &
        bridge=$!
        wait_for_line "fleet on domain" "$OUT/bridge.log"
      fi
      "$ECHELON" run "$ROOT/scenarios/circle-column-planned.yaml" --out "$OUT/run" --domain $domain \
        "${flag[@]}" 2>&1 |
        sed -nE "s/.*control loop over DDS.*median ([0-9.]+) us.*/$mode tick \1/p; s/.*done: .* in ([0-9.]+) s .*/$mode wall \1/p" >> "$OUT/times"
      if [ $mode = monitor ]; then kill $page; kill -INT $monitor; wait $monitor || true; fi
      if [ $mode = ros2 ]; then kill -INT $bridge; wait $bridge || true; fi
      if [ $mode = mcap ]; then cp "$OUT/run/run.mcap" "$OUT/run.mcap"; fi
      if [ $mode = plain ]; then cp "$OUT/run/trajectory.csv" "$OUT/trajectory.csv"; fi
    done
  done
'
python3 - "$out" <<'PY'
import os, statistics, sys
d = sys.argv[1]
v = {}
for line in open(os.path.join(d, "times")):
    mode, what, x = line.split()
    v.setdefault((mode, what), []).append(float(x))
base = statistics.median(v["plain", "tick"])
for mode in ("plain", "mcap", "monitor", "ros2"):
    tick = statistics.median(v[mode, "tick"])
    print("%-8s median tick %7.1f us (%+5.1f %%)   median wall %5.2f s   (%d runs)" % (
        mode, tick, 100 * (tick / base - 1), statistics.median(v[mode, "wall"]), len(v[mode, "tick"])))
for f in ("trajectory.csv", "run.mcap"):
    print("%-15s %d bytes" % (f, os.path.getsize(os.path.join(d, f))))
PY
