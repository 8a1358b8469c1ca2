#!/usr/bin/env bash
# The experiments' goals (scenarios/goals.yaml, which says what each one means) over seeds
# 1-20 on the in-process runner (which a lockstep DDS run equals byte for byte).
# tools/goals_study.sh reports the same goals over 200 seeds nothing was tuned on.
#   experiment_goals.sh ECHELON ROOT OUT SCENARIO
set -euo pipefail
echelon=$1 root=$2 out=$3 scenario=$4
rm -rf "$out" && mkdir -p "$out"
for seed in $(seq 1 20); do
  "$echelon" --log-level warn run "$root/scenarios/$scenario.yaml" --out "$out/$seed" \
    --in-process --seed "$seed"
done
exec /usr/bin/python3 "$root/tools/goals.py" check "$out" "$scenario"
