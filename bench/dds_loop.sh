#!/usr/bin/env bash
# The control loop over DDS against a raw Fast DDS ping-pong, for several fleet sizes, in one
# run; plus the lockstep speed of the README's scenario and the memory of a robot process.
# Inside a private network namespace (it re-enters one itself). docs/benchmarks.md has figures.
#   bench/dds_loop.sh [BUILD_DIR] [ROBOTS...]      (default: build 4 16 64)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}; shift || true
sizes=${*:-4 16 64}
if [ "${ECHELON_IN_NETNS:-}" != 1 ]; then exec "$root/scripts/netns-run" "$0" "$build" $sizes; fi
echelon=$build/services/echelon
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
qos=$root/deploy/qos/loopback.xml
domain=60
for n in $sizes; do
  followers=$((n - 1))
  # A star of followers on a grid behind the leader; 10 s at 50 Hz = 501 ticks.
  mkdir -p "$work/shapes-$n"
  {
    echo "name: grid"
    echo "description: benchmark grid"
    echo "slots:"
    for i in $(seq 1 $followers); do
      row=$(( (i - 1) / 8 + 1 )) col=$(( (i - 1) % 8 - 4 ))
      python3 -c "import math; x=-3.5*$row; y=3.5*$col; print('  - {reference: leader, distance_m: %.6f, angle_deg: %.6f}' % (math.hypot(x, y), math.degrees(math.atan2(y, x))))"
    done
  } > "$work/shapes-$n/grid.yaml"
  {
    echo "name: bench-$n"
    echo "duration_s: 10"
    echo "seed: 1"
    echo "timing: {mode: lockstep, control_period_s: 0.02, physics_substeps: 20}"
    echo "robot_model: $root/config/robots/table1.yaml"
    echo "controllers: $root/config/controllers.yaml"
    echo "formation: {shapes_dir: $work/shapes-$n, initial: grid}"
    echo "leader: {id: 0, path: {geometry: {kind: line, length_m: 100}, speed: [[0, 0], [2, 0.5]]}}"
    echo "followers:"
    for i in $(seq 1 $followers); do echo "  - {id: $i, controller: fuzzy}"; done
    echo "initial_poses: {random: {radius_m: 0.5, min_separation_m: 0.5}}"
  } > "$work/bench-$n.yaml"
  domain=$((domain + 1))
  "$build/bench/bench_dds_pingpong" "$qos" $domain "$n" 501
  domain=$((domain + 1))
  "$echelon" run "$work/bench-$n.yaml" --out "$work/run-$n" --domain $domain > "$work/log-$n" 2>&1
  grep -E "control loop" "$work/log-$n" | sed 's/^.*\] //'
  grep -E "peak resident" "$work/log-$n" | head -1 | sed 's/^.*\] //'
done
domain=$((domain + 1))
"$echelon" run "$root/scenarios/circle-column.yaml" --out "$work/readme" --domain $domain 2>&1 |
  grep -E "done:|control loop" | sed 's/^.*\] //'
