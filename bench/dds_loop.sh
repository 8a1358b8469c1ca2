#!/usr/bin/env bash
# The control loop over DDS against a raw Fast DDS ping-pong of the same messages and profiles
# (bench_dds_pingpong: bare, with the recorder's and manager's readers, and with those and the
# robot-to-robot pose exchange too), for several fleet sizes; rounds interleave the four so that the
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
  # A star of followers on a grid behind the leader; 10 s at 50 Hz = 501 ticks (2 s = 101
  # ticks from 48 robots on: a tick takes tens of milliseconds there).
  seconds=10 ticks=501
  if [ "$n" -ge 48 ]; then seconds=2 ticks=101; fi
  "$root/bench/grid_scenario.sh" "$n" "$work" "$seconds" > /dev/null
  : > "$work/raw-$n" ; : > "$work/bys-$n" ; : > "$work/pos-$n" ; : > "$work/loop-$n"
  for r in $(seq 1 "$rounds"); do
    domain=$((domain + 1))
    "$build/bench/bench_dds_pingpong" "$qos" $domain "$n" $ticks | sed -n 's/.*median \([0-9.]*\) us, p99 \([0-9.]*\) us/\1 \2/p' >> "$work/raw-$n"
    domain=$((domain + 1))
    "$build/bench/bench_dds_pingpong" "$qos" $domain "$n" $ticks --bystanders |
      sed -n 's/.*median \([0-9.]*\) us, p99 \([0-9.]*\) us/\1 \2/p' >> "$work/bys-$n"
    domain=$((domain + 1))
    "$build/bench/bench_dds_pingpong" "$qos" $domain "$n" $ticks --bystanders --poses |
      sed -n 's/.*median \([0-9.]*\) us, p99 \([0-9.]*\) us/\1 \2/p' >> "$work/pos-$n"
    domain=$((domain + 1))
    "$echelon" run "$work/bench-$n.yaml" --out "$work/run-$n" --domain $domain > "$work/log-$n" 2>&1
    sed -n 's/.*control loop.*median \([0-9.]*\) us, p99 \([0-9.]*\) us/\1 \2/p' "$work/log-$n" >> "$work/loop-$n"
  done
  raw=$(cut -d' ' -f1 "$work/raw-$n" | median) raw99=$(cut -d' ' -f2 "$work/raw-$n" | median)
  bys=$(cut -d' ' -f1 "$work/bys-$n" | median) bys99=$(cut -d' ' -f2 "$work/bys-$n" | median)
  pos=$(cut -d' ' -f1 "$work/pos-$n" | median) pos99=$(cut -d' ' -f2 "$work/pos-$n" | median)
  loop=$(cut -d' ' -f1 "$work/loop-$n" | median) loop99=$(cut -d' ' -f2 "$work/loop-$n" | median)
  rss=$(grep -h "peak resident" "$work/log-$n" | sed 's/.*memory \([0-9.]*\) MB.*/\1/' | median)
  printf '%3d robots, median of %d rounds: raw %7.0f us (p99 %7.0f) | raw + recorder/manager readers %7.0f us (p99 %7.0f) | raw + readers + poses %7.0f us (p99 %7.0f) | echelon %7.0f us (p99 %7.0f) | ratio %.2f / %.2f / %.2f | robot RSS %s MB\n' \
    "$n" "$rounds" "$raw" "$raw99" "$bys" "$bys99" "$pos" "$pos99" "$loop" "$loop99" \
    "$(awk -v a="$loop" -v b="$raw" 'BEGIN {print a / b}')" \
    "$(awk -v a="$loop" -v b="$bys" 'BEGIN {print a / b}')" \
    "$(awk -v a="$loop" -v b="$pos" 'BEGIN {print a / b}')" "$rss"
done
domain=$((domain + 1))
"$echelon" run "$root/scenarios/circle-column.yaml" --out "$work/readme" --domain $domain 2>&1 |
  grep -E "done:|control loop" | sed 's/^.*\] //'
