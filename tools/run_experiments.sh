#!/usr/bin/env bash
# The paper's experiments (scenarios/experiments.json): each scenario once at its own seed
# (over the DDS system with --dds, in process otherwise; the two are identical in lockstep) for
# the figures, then over seeds 1..N in process for the statistics; the model against MuJoCo;
# the noise sweep (tools/noise_sweep.sh); the latency/loss sweeps (tools/network_sweeps.sh); the
# five-follower switch study (tools/switch_study.sh);
# then tools/report.py draws everything and writes OUT/index.md.
#   tools/run_experiments.sh OUT_DIR [--dds] [--seeds N]     (default N = 20)
# --tables: only what the index's generated tables need (the seeds and the switch study, in
# process, no figures): the check that the docs agree with a fresh run (tools/docs_numbers.py).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:?usage: run_experiments.sh OUT_DIR [--dds] [--seeds N]}
shift
mode=in-process seeds=20 tables=0
while [ $# -gt 0 ]; do
  case "$1" in
    --dds) mode=dds ;;
    --tables) tables=1 ;;
    --seeds) seeds=$2; shift ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
echelon=${ECHELON:-$root/build/services/echelon}
mkdir -p "$out"
mapfile -t names < <(/usr/bin/python3 -c 'import json, sys
for e in json.load(open(sys.argv[1]))["experiments"]: print(e["scenario"])' "$root/scenarios/experiments.json")

if [ $tables = 0 ]; then
  echo "[validation] the model against MuJoCo (Figs. 3-6)"
  "$echelon" --log-level warn validate --out "$out/validation" > "$out/validation.txt"
  "$echelon" --log-level warn validate --model paper --out "$out/validation-paper" \
    > "$out/validation-paper.txt" || true  # Eq. (5) as printed misses the tolerance: expected
fi

i=0
for name in "${names[@]}"; do
  i=$((i + 1))
  f=$root/scenarios/$name.yaml
  printf '[%d/%d] %-20s' "$i" "${#names[@]}" "$name"
  if [ $tables = 0 ]; then
    printf ' %s run,' "$mode"
    if [ "$mode" = dds ]; then
      "$root/scripts/netns-run" "$echelon" --log-level warn run "$f" --out "$out/runs/$name"
    else
      "$echelon" --log-level warn run "$f" --out "$out/runs/$name" --in-process
    fi
  fi
  printf ' seeds 1-%d\n' "$seeds"
  seeds_one() {  # one SEED (the statistics need metrics.json only)
    "$echelon" --log-level warn run "$f" --out "$out/seeds/$name/$1" --in-process --seed "$1"
    rm -f "$out/seeds/$name/$1/trajectory.csv"
  }
  export -f seeds_one
  export echelon f out name
  seq 1 "$seeds" | xargs -P "$(nproc)" -I{} bash -c 'seeds_one "$1"' _ {}
done
if [ $tables = 0 ]; then
  echo "[noise sweep]"
  ECHELON=$echelon "$root/tools/noise_sweep.sh" "$out" 10
  echo "[network sweeps]"
  ECHELON=$echelon "$root/tools/network_sweeps.sh" "$out" "$seeds"
fi
echo "[switch study]"
ECHELON=$echelon "$root/tools/switch_study.sh" "$out" "$seeds" > /dev/null
/usr/bin/python3 "$root/tools/report.py" "$out" --experiments "$root/scenarios/experiments.json" \
  $([ $tables = 1 ] && echo --tables-only)
