#!/usr/bin/env bash
# Services started by hand, one robot three seconds after the others: it receives the plan the
# manager published before it existed (transient local), and since the run is lockstep the
# trajectory is still byte-identical to the in-process run.
set -euo pipefail
echelon=$1 root=$2 out=$3 domain=$4
rm -rf "$out" && mkdir -p "$out"
"$echelon" --log-level warn run "$root/tests/data/short-circle.yaml" --out "$out/in-process" --in-process
scenario=$out/in-process/scenario.yaml
ECHELON=$echelon OUT=$out DOMAIN=$domain SCENARIO=$scenario "$root/scripts/netns-run" bash -c '
  set -euo pipefail
  common=(--scenario "$SCENARIO" --domain "$DOMAIN")
  "$ECHELON" --log-level warn record "${common[@]}" --out "$OUT/dds" & rec=$!
  "$ECHELON" --log-level warn manager "${common[@]}" & man=$!
  for id in 0 1 2; do "$ECHELON" --log-level warn robot "${common[@]}" --id $id & done
  "$ECHELON" --log-level warn sim "${common[@]}" & sim=$!
  sleep 3
  "$ECHELON" --log-level warn robot "${common[@]}" --id 3 &
  wait $sim
  wait $rec
  kill $man 2>/dev/null || true
  wait
'
cmp "$out/dds/trajectory.csv" "$out/in-process/trajectory.csv"
echo "the late robot got the plan; trajectories identical"
