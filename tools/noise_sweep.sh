#!/usr/bin/env bash
# Formation error against the noise on the leader data a follower receives, as received and
# through the followers' filter (network.filter): scenarios/noisy-leader.yaml with its noise scaled
# by 0, 0.25, 0.5, 1, 2 (1 = 5 cm, 0.02 rad, 0.05 m/s per tick), SEEDS seeds each, in process.
# Writes OUT/noise-sweep.csv (scale, filtered, seed, worst follower's RMS from 20 s, effort).
#   tools/noise_sweep.sh OUT_DIR [SEEDS]      (default 10)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:?usage: noise_sweep.sh OUT_DIR [SEEDS]}
seeds=${2:-10}
echelon=${ECHELON:-$root/build/services/echelon}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"
echo "scale,filtered,seed,rms_m,effort" > "$out/noise-sweep.csv"
for scale in 0 0.25 0.5 1 2; do
  for filtered in 0 1; do
    noise=$(awk -v s="$scale" 'BEGIN {printf "{position_m: %g, heading_rad: %g, speed_mps: %g}", 0.05 * s, 0.02 * s, 0.05 * s}')
    {
      sed -e '/^network:/d' -e '/^  links:/d' -e '/^  filter:/d' -e "s#\.\./config#$root/config#g" \
        "$root/scenarios/noisy-leader.yaml"
      echo "network:"
      echo "  links: [{from: '*', to: '*', noise: $noise}]"
      [ "$filtered" = 1 ] && echo "  filter: {position_gain: 0.2, heading_gain: 0.2, rate_gain: 0.1}"
    } > "$work/s.yaml"
    printf 'noise x%s %s:' "$scale" "$([ "$filtered" = 1 ] && echo filtered || echo 'as received')"
    for seed in $(seq 1 "$seeds"); do
      "$echelon" --log-level warn run "$work/s.yaml" --out "$work/run" --in-process --seed "$seed"
      /usr/bin/python3 -c 'import json, sys
m = json.load(open(sys.argv[1]))
f = [r for r in m["robots"] if r["role"] == "follower"]
print("%s,%s,%s,%.6f,%.3f" % (sys.argv[2], sys.argv[3], sys.argv[4],
      max(r["rms_error_after_window_m"] for r in f), sum(r["control_effort_n2m2s"] for r in f)))' \
        "$work/run/metrics.json" "$scale" "$filtered" "$seed" >> "$out/noise-sweep.csv"
      printf ' %d' "$seed"
    done
    echo
  done
done
