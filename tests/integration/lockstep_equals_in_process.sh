#!/usr/bin/env bash
# A lockstep run over DDS (separate processes) and the in-process run of the same resolved
# scenario must give byte-identical trajectories (a circle, the planned line-to-column switch,
# a planned switch over a lossy, delayed network and over the ns-3 radio channel, and a failover; the circle also with several
# robots' agents in one process). Runs in its own network
# namespace and domain.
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
# Agents sharing processes (echelon robots: robots 0-2 in one process, robot 3 in another),
# each still its own participant: the same bytes.
"$root/scripts/netns-run" "$echelon" --log-level warn run "$out/dds/scenario.yaml" --out "$out/shared" \
  --domain "$domain" --robots-per-process 3
cmp "$out/dds/trajectory.csv" "$out/shared/trajectory.csv"
echo "identical with three agents to a process"
# Runs SCENARIO over DDS (lockstep) and its resolved copy in process; the trajectories must be
# the same bytes (cmp fails the script otherwise: set -e).
same_run() {
  local name=$1 scenario=$2 what=$3
  "$root/scripts/netns-run" "$echelon" --log-level warn run "$scenario" --out "$out/$name-dds" \
    --domain "$domain"
  "$echelon" --log-level warn run "$out/$name-dds/scenario.yaml" --out "$out/$name-in-process" \
    --in-process
  cmp "$out/$name-dds/trajectory.csv" "$out/$name-in-process/trajectory.csv"
  echo "identical $what: $(wc -l < "$out/$name-dds/trajectory.csv") lines"
}
# The same for a planned formation switch: every robot's agent plans the whole formation from
# the states every robot offers in its poses, and the plans must agree with the in-process run's.
same_run switch "$root/scenarios/line-to-column.yaml" "with a planned switch"
# And over an impaired network: the link model decides, in sim time, which pose each robot reads
# at each tick, and a lockstep robot waits for exactly those.
same_run impaired "$root/tests/data/impaired-switch.yaml" "over an impaired network"
# And over the ns-3 radio channel (a power that loses about half the poses): the simulator
# runs ns-3 and names in each world sample the poses it delivered; each robot waits for
# exactly those. The channel's figures in metrics.json agree too.
same_run radio "$root/tests/data/radio-switch.yaml" "over the ns-3 radio channel"
/usr/bin/python3 - "$out/radio-dds/metrics.json" "$out/radio-in-process/metrics.json" <<'PY'
import json, sys
a, b = (json.load(open(f))["channel"] for f in sys.argv[1:])
assert a == b, "the channel figures differ"
assert 0.2 < a["delivery"] < 0.9, "the radio test wants a lossy channel: %s" % a["delivery"]
print("the same channel: %d of %d poses delivered" % (a["delivered"], a["sent"]))
PY
# And through faults: the leader's agent dead from 15 s, robot 2's hung from 30 s to 40 s. The
# simulator's supervisor promotes robot 1 and re-plans at the same tick as in process; the
# trajectories (the dead and the hung robot braked by their drivers) stay the same bytes.
same_run failover "$root/tests/data/failover.yaml" "through a failover and a rejoin"
# And with the safety filter changing commands (the paper's pursuit from random starts, seed
# 201, whose outlines touch without it): every agent filters against every robot's pose, and a
# lockstep agent waits for exactly the poses the in-process one reads.
"$echelon" --log-level warn run "$root/scenarios/circle-column.yaml" --out "$out/pursuit" \
  --in-process --seed 201
/usr/bin/python3 - "$out/pursuit/scenario.yaml" "$out/pursuit-safe.yaml" <<'PY'
import sys, yaml
s = yaml.safe_load(open(sys.argv[1]))
s["safety"] = {"enabled": True}
s["duration_s"] = 20
yaml.safe_dump(s, open(sys.argv[2], "w"))
PY
same_run safety "$out/pursuit-safe.yaml" "with the safety filter"
awk -F, 'NR > 1 && $17 != 0 { n++ } END { print n " rows with a command the filter changed"; exit !n }' \
  "$out/safety-dds/trajectory.csv"
