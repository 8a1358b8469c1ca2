#!/usr/bin/env bash
# In-process speed and memory against the fleet size (issue 16, docs/results.md "A large
# fleet"): for each N, scenarios/grid-40.yaml with N followers and DURATION s of sim, run once
# in process; prints robots, wall seconds, speed against real time and peak resident memory,
# and appends them to OUT/scale-inproc.csv (tools/plot_scale.py draws docs/images/scale.png).
#   tools/scale_in_process.sh OUT DURATION N...     e.g. tools/scale_in_process.sh /tmp/scale 10 100 250
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:?usage: scale_in_process.sh OUT DURATION N...} duration=${2:?duration in s}
shift 2
echelon=${ECHELON:-$root/build/services/echelon}
mkdir -p "$out"
csv=$out/scale-inproc.csv
[ -f "$csv" ] || echo "robots,seconds,wall_s,speed,memory_mb" > "$csv"
echo "| robots | wall (s) | x real time | peak memory (MB) |"
echo "| --- | --- | --- | --- |"
for n in "$@"; do
  file="$out/grid-$n.yaml"
  {
    sed -n '/^name:/,/^followers:/p' "$root/scenarios/grid-40.yaml" |
      sed "s#\.\./config#$root/config#g; s/^duration_s: .*/duration_s: $duration/; s/length_m: 100/length_m: 1000/"
    for i in $(seq 1 "$n"); do echo "  - {id: $i, controller: fuzzy}"; done
    echo "initial_poses: {random: {radius_m: 0.5, min_separation_m: 2.6}}"
    echo "metrics: {window_start_s: $((duration / 2)), clearance_from_s: 0}"
  } > "$file"
  /usr/bin/time -f "%e %M" -o "$out/time-$n" "$echelon" --log-level warn run "$file" --in-process \
    --out "$out/run-$n" > /dev/null
  read -r wall kb < "$out/time-$n"
  awk -v n=$((n + 1)) -v w="$wall" -v d="$duration" -v kb="$kb" -v csv="$csv" 'BEGIN {
    printf "| %d | %.1f | %.2f | %.0f |\n", n, w, d / w, kb / 1024
    printf "%d,%s,%s,%.3f,%.0f\n", n, d, w, d / w, kb / 1024 >> csv }'
done
