#!/usr/bin/env bash
# The control loop over DDS against a raw Fast DDS ping-pong of the same messages and profiles
# (bench_dds_pingpong), for several fleet sizes; rounds interleave the three so that the
# machine's state affects them alike. Then the lockstep speed of the README's scenario and the
# memory of a robot process. Inside a private network namespace (it re-enters one itself).
# docs/benchmarks.md has the figures.
#   bench/dds_loop.sh [BUILD_DIR] [ROUNDS] [ROBOTS...]      (default: build 3 4 16 64)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}; shift || true
rounds=${1:-3}; shift || true
sizes=${*:-4 16 64}
if [ "${ECHELON_IN_NETNS:-}" != 1 ]; then exec "$root/scripts/netns-run" "$0" "$build" "$rounds" $sizes; fi
echelon=$build/services/echelon
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
qos=$root/deploy/qos/loopback.xml
domain=60
median() { sort -g | awk '{v[NR] = $1} END {print v[int((NR + 1) / 2)]}'; }
for n in $sizes; do
  followers=$((n - 1))
  # A star of followers on a grid behind the leader; 10 s at 50 Hz = 501 ticks (2 s = 101
  # ticks from 48 robots on: a tick takes tens of milliseconds there).
  seconds=10 ticks=501
  if [ "$n" -ge 48 ]; then seconds=2 ticks=101; fi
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
    echo "duration_s: $seconds"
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
  : > "$work/raw-$n" ; : > "$work/bys-$n" ; : > "$work/loop-$n"
  for r in $(seq 1 "$rounds"); do
    domain=$((domain + 1))
    "$build/bench/bench_dds_pingpong" "$qos" $domain "$n" $ticks | sed -n 's/.*median \([0-9.]*\) us, p99 \([0-9.]*\) us/\1 \2/p' >> "$work/raw-$n"
    domain=$((domain + 1))
    "$build/bench/bench_dds_pingpong" "$qos" $domain "$n" $ticks --bystanders |
      sed -n 's/.*median \([0-9.]*\) us, p99 \([0-9.]*\) us/\1 \2/p' >> "$work/bys-$n"
    domain=$((domain + 1))
    "$echelon" run "$work/bench-$n.yaml" --out "$work/run-$n" --domain $domain > "$work/log-$n" 2>&1
    sed -n 's/.*control loop.*median \([0-9.]*\) us, p99 \([0-9.]*\) us/\1 \2/p' "$work/log-$n" >> "$work/loop-$n"
  done
  raw=$(cut -d' ' -f1 "$work/raw-$n" | median) raw99=$(cut -d' ' -f2 "$work/raw-$n" | median)
  bys=$(cut -d' ' -f1 "$work/bys-$n" | median) bys99=$(cut -d' ' -f2 "$work/bys-$n" | median)
  loop=$(cut -d' ' -f1 "$work/loop-$n" | median) loop99=$(cut -d' ' -f2 "$work/loop-$n" | median)
  rss=$(grep -h "peak resident" "$work/log-$n" | sed 's/.*memory \([0-9.]*\) MB/\1/' | median)
  printf '%3d robots, median of %d rounds: raw %7.0f us (p99 %7.0f) | raw + recorder/manager readers %7.0f us (p99 %7.0f) | echelon %7.0f us (p99 %7.0f) | ratio %.2f / %.2f | robot RSS %s MB\n' \
    "$n" "$rounds" "$raw" "$raw99" "$bys" "$bys99" "$loop" "$loop99" \
    "$(awk -v a="$loop" -v b="$raw" 'BEGIN {print a / b}')" \
    "$(awk -v a="$loop" -v b="$bys" 'BEGIN {print a / b}')" "$rss"
done
domain=$((domain + 1))
"$echelon" run "$root/scenarios/circle-column.yaml" --out "$work/readme" --domain $domain 2>&1 |
  grep -E "done:|control loop" | sed 's/^.*\] //'
