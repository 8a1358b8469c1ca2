#!/usr/bin/env bash
# Formation switches of five followers, the paper's immediate switch against a planned
# transition: scenarios/switch-five.yaml with each pair of shapes below, switched at 25 s, over
# SEEDS seeds in process. Writes OUT/switch-study.csv (one row per run) and OUT/switch-study.md,
# a Markdown table (also printed; tools/report.py puts it in the index): time from the switch
# until every follower stays within 0.1 m, and the smallest gap between outlines from the
# switch on (mean / worst over the seeds; safe from 0.3 m).
#   tools/switch_study.sh OUT_DIR [SEEDS]      (default 20)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:?usage: switch_study.sh OUT_DIR [SEEDS]}
seeds=${2:-20}
echelon=${ECHELON:-$root/build/services/echelon}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"
echo "from,to,transition,seed,settled_after_switch_s,clearance_m" > "$out/switch-study.csv"
for pair in line:column line:wedge wedge:line wedge:column diamond:column column:line; do
  from=${pair%%:*} to=${pair##*:}
  for transition in direct planned; do
    sed -e "s#\.\./config#$root/config#g" \
        -e "s#initial: line, schedule: \[{at_s: 25, shape: column}\], transition: planned#initial: $from, schedule: [{at_s: 25, shape: $to}], transition: $transition#" \
        "$root/scenarios/switch-five.yaml" > "$work/s.yaml"
    grep -q "initial: $from, schedule: \[{at_s: 25, shape: $to}\], transition: $transition" "$work/s.yaml"
    printf '%s -> %s, %s:' "$from" "$to" "$transition"
    for seed in $(seq 1 "$seeds"); do
      "$echelon" --log-level warn run "$work/s.yaml" --out "$work/run" --in-process --seed "$seed"
      /usr/bin/python3 -c 'import json, sys
m = json.load(open(sys.argv[1]))
settle = max(r["settling_time_s"] for r in m["robots"] if r["role"] == "follower")
print("%s,%s,%s,%s,%.2f,%.3f" % (*sys.argv[2:6], settle - 25.0, m["clearance"]["smallest_m"]))' \
        "$work/run/metrics.json" "$from" "$to" "$transition" "$seed" >> "$out/switch-study.csv"
      printf ' %d' "$seed"
    done
    echo
  done
done
/usr/bin/python3 - "$out/switch-study.csv" <<'PY' | tee "$out/switch-study.md"
import csv, sys
from collections import defaultdict
runs = defaultdict(list)
for r in csv.DictReader(open(sys.argv[1])):
    runs[(r["from"], r["to"], r["transition"])].append((float(r["settled_after_switch_s"]), float(r["clearance_m"])))
print("| switch | transition | settled after the switch (s) | clearance (m) | unsafe seeds |")
print("| --- | --- | --- | --- | --- |")
for (a, b, t), v in runs.items():
    s = [x[0] for x in v]; c = [x[1] for x in v]
    print("| %s -> %s | %s | %.1f / %.1f | %.2f / %.2f | %d of %d |" % (
        a, b, t, sum(s) / len(s), max(s), sum(c) / len(c), min(c), sum(x < 0.3 for x in c), len(v)))
PY
