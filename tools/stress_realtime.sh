#!/usr/bin/env bash
# Runs the real-time integration test N times in a row under load, each from a cold start
# (no Fast DDS segments left in /dev/shm), and counts the failures (issue 19).
#   tools/stress_realtime.sh ECHELON N OUT [HOGS]
# HOGS (default 2) busy loops compete for the cores. Removes /dev/shm/*fastrtps* and
# /dev/shm/*fast_datasharing* before every run: run it when no other DDS program is running.
set -uo pipefail
echelon=$1 n=$2 out=$3 hogs=${4:-2}
root=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out"
pids=()
for _ in $(seq 1 "$hogs"); do (while :; do :; done) & pids+=($!); done
trap 'kill "${pids[@]}" 2>/dev/null' EXIT
failed=0
for i in $(seq 1 "$n"); do
  rm -f /dev/shm/*fastrtps* /dev/shm/*fast_datasharing* 2>/dev/null
  if "$root/tests/integration/realtime.sh" "$echelon" "$root" "$out/$i" $((60 + i % 30)) \
      > "$out/$i.log" 2>&1; then
    echo "run $i: ok ($(grep -o '[0-9]* ticks recorded' "$out/$i.log"))"
  else
    failed=$((failed + 1))
    echo "run $i: FAILED: $(grep -m1 FAILED "$out/$i.log")"
  fi
done
echo "$((n - failed)) passed, $failed failed"
