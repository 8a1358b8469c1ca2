#!/usr/bin/env bash
# A lockstep run over DDS (separate processes) and the in-process run of the same resolved
# scenario must give byte-identical trajectories (a circle, the planned line-to-column switch,
# and a planned switch over a lossy, delayed network). Runs in its own network namespace and
# domain.
set -euo pipefail
echelon=$1 root=$2 out=$3 domain=$4
rm -rf "$out" && mkdir -p "$out"
"$root/scripts/netns-run" "$echelon" --log-level warn run "$root/tests/data/short-circle.yaml" \
  --out "$out/dds" --domain "$domain"
"$echelon" --log-level warn run "$out/dds/scenario.yaml" --out "$out/in-process" --in-process
rows=$(wc -l < "$out/dds/trajectory.csv")
[ "$rows" -eq $((401 * 4 + 1)) ] || { echo "expected 1605 lines, found $rows"; exit 1; }
cmp "$out/dds/trajectory.csv" "$out/in-process/trajectory.csv"
# Every torque was recorded (no row with the 'missing' status 255) and nobody braked for lack
# of data.
if awk -F, 'NR > 1 && $16 != 0 { bad++ } END { exit !bad }' "$out/dds/trajectory.csv"; then
  echo "rows with a non-zero status:"; awk -F, 'NR > 1 && $16 != 0' "$out/dds/trajectory.csv" | head
  exit 1
fi
echo "identical: $rows lines"
# The same for a planned formation switch: every robot's agent plans the whole formation from
# the states every robot offers in its poses, and the plans must agree with the in-process run's.
"$root/scripts/netns-run" "$echelon" --log-level warn run "$root/scenarios/line-to-column.yaml" \
  --out "$out/switch-dds" --domain "$domain"
"$echelon" --log-level warn run "$out/switch-dds/scenario.yaml" --out "$out/switch-in-process" \
  --in-process
cmp "$out/switch-dds/trajectory.csv" "$out/switch-in-process/trajectory.csv"
echo "identical with a planned switch: $(wc -l < "$out/switch-dds/trajectory.csv") lines"
# And over an impaired network: the link model decides, in sim time, which pose each robot reads
# at each tick, and a lockstep robot waits for exactly those.
"$root/scripts/netns-run" "$echelon" --log-level warn run "$root/tests/data/impaired-switch.yaml" \
  --out "$out/impaired-dds" --domain "$domain"
"$echelon" --log-level warn run "$out/impaired-dds/scenario.yaml" --out "$out/impaired-in-process" \
  --in-process
cmp "$out/impaired-dds/trajectory.csv" "$out/impaired-in-process/trajectory.csv"
echo "identical over an impaired network: $(wc -l < "$out/impaired-dds/trajectory.csv") lines"
