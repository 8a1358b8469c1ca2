#!/usr/bin/env bash
# What `--mcap` costs the control loop: the README's scenario over DDS in lockstep, runs with and
# without the recording alternated (so that the machine's drift falls on both), in a private
# network namespace. Prints the median control tick and wall time of each, and the file sizes.
#   bench/mcap_cost.sh [RUNS (default 6)] [BUILD_DIR (default build)]
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-6} build=${2:-build}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for i in $(seq "$runs"); do
  for mode in off on; do
    flag=() && [ $mode = on ] && flag=(--mcap)
    rm -rf "$out/run"
    scripts/netns-run "$build/services/echelon" run scenarios/circle-column-planned.yaml \
      --out "$out/run" "${flag[@]}" 2>&1 |
      sed -nE "s/.*control loop over DDS.*median ([0-9.]+) us.*/$mode tick \1/p; s/.*done: .* in ([0-9.]+) s .*/$mode wall \1/p" >> "$out/times"
  done
done
python3 - "$out/times" "$out/run" <<'PY'
import os, statistics, sys
v = {}
for line in open(sys.argv[1]):
    mode, what, x = line.split()
    v.setdefault((mode, what), []).append(float(x))
for mode in ("off", "on"):
    print("%-12s median tick %7.1f us   median wall %5.2f s   (%d runs)" % (
        "--mcap" if mode == "on" else "without", statistics.median(v[mode, "tick"]),
        statistics.median(v[mode, "wall"]), len(v[mode, "tick"])))
print("tick +%.0f %%" % (100 * (statistics.median(v["on", "tick"]) / statistics.median(v["off", "tick"]) - 1)))
for f in ("trajectory.csv", "run.mcap"):
    print("%-15s %d bytes" % (f, os.path.getsize(os.path.join(sys.argv[2], f))))
PY
