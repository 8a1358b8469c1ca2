#!/usr/bin/env bash
# The experiments' goals over many seeds (issue 14, point 3): every scenario of
# scenarios/goals.yaml in process (a lockstep DDS run is the same bytes) over seeds FIRST-LAST,
# then tools/goals.py: OUT/goals.md (per goal the mean, the distribution, the worst seed and
# the seeds that miss), OUT/goals.csv (every seed's value), OUT/goals.png (histograms).
#   tools/goals_study.sh OUT [FIRST LAST]   (default seeds 601-800: used for nothing else)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:?usage: goals_study.sh OUT [FIRST LAST]}
first=${2:-601} last=${3:-800}
echelon=${ECHELON:-$root/build/services/echelon}
mkdir -p "$out"
mapfile -t scenarios < <(/usr/bin/python3 -c 'import sys, yaml
print("\n".join(yaml.safe_load(open(sys.argv[1]))))' "$root/scenarios/goals.yaml")
one() {  # one SCENARIO SEED (only metrics.json is kept)
  "$echelon" --log-level error run "$root/scenarios/$1.yaml" --out "$out/$1/$2" --in-process \
    --seed "$2" > /dev/null || { echo "$1 seed $2 failed" >&2; return 255; }
  rm -f "$out/$1/$2/trajectory.csv"
}
export -f one
export out root echelon
for s in "${scenarios[@]}"; do seq "$first" "$last" | sed "s/^/$s /"; done |
  xargs -P "$(nproc)" -L 1 bash -c 'one "$1" "$2"' _
/usr/bin/python3 "$root/tools/goals.py" study "$out" "$first" "$last"
