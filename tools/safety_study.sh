#!/usr/bin/env bash
# The safety filter over many seeds (issue 18): each scenario in process, once as it is (the
# filter off, as the paper's runs are) and once from the same resolved scenario (the same
# random starts) with `safety: {enabled: true}`. Writes OUT/summary.md: contacts and the
# smallest gap between outlines with and without the filter, what it costs in formation error
# and settling, and how often it intervened.
#   tools/safety_study.sh OUT [FIRST LAST] [SCENARIO...]   (default seeds 201-400)
# The default scenarios: the paper's pursuit from random starts, the paper's switch and the
# planned one, five followers switching, a push, a dead robot on the path, a delayed network.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:?usage: safety_study.sh OUT [FIRST LAST] [SCENARIO...]}
first=${2:-201} last=${3:-400}
shift $(($# < 3 ? $# : 3))
scenarios=("$@")
[ ${#scenarios[@]} -gt 0 ] || scenarios=(
  scenarios/circle-column.yaml scenarios/line-to-column-direct.yaml scenarios/line-to-column.yaml
  scenarios/switch-five.yaml scenarios/line-to-column-push.yaml tests/data/failover.yaml
  tests/data/impaired-switch.yaml)
echelon=${ECHELON:-$root/build/services/echelon}
mkdir -p "$out"
one() {  # one SCENARIO SEED
  local name dir
  name=$(basename "$1" .yaml) dir="$out/$name/$2"
  "$echelon" --log-level error run "$root/$1" --out "$dir/off" --in-process --seed "$2"
  /usr/bin/python3 - "$dir/off/scenario.yaml" "$dir/on.yaml" <<'PY'
import sys, yaml
s = yaml.safe_load(open(sys.argv[1]))
s.setdefault("safety", {})["enabled"] = True
yaml.safe_dump(s, open(sys.argv[2], "w"))
PY
  "$echelon" --log-level error run "$dir/on.yaml" --out "$dir/on" --in-process
}
export -f one
export out root echelon
for f in "${scenarios[@]}"; do
  echo "$(basename "$f" .yaml): seeds $first-$last"
  seq "$first" "$last" | xargs -P "$(nproc)" -I{} bash -c 'one "$1" "$2"' _ "$f" {}
done
/usr/bin/python3 - "$out" "$first" "$last" "${scenarios[@]}" <<'PY'
import json, os, statistics as st, sys
out, first, last, files = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4:]
seeds = range(first, last + 1)
rows = ["| scenario | filter | contacts | smallest gap (m) | median smallest gap (m) | followers' RMS after the window, mean (m) | median RMS ratio on/off over seeds | seeds within 10 % of the RMS without it | worst settling (s) | seeds it acted in | robot-ticks acted on per seed, mean | seeds with a tick below the clearance whatever the torque |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
def follower_rms(x):
    return st.mean(r["rms_error_after_window_m"] for r in x["robots"]
                   if r["role"] == "follower" and r["rms_error_after_window_m"] is not None)
for f in files:
    name = os.path.basename(f)[:-5]
    off = None
    for mode in ("off", "on"):
        m = [json.load(open(os.path.join(out, name, str(s), mode, "metrics.json"))) for s in seeds]
        gaps = [x["contact"]["smallest_clearance_m"] for x in m]
        smallest = min(range(len(m)), key=lambda i: gaps[i])
        at_start = " (t = 0)" if m[smallest]["contact"].get("t_s") == 0 else ""
        rms = [follower_rms(x) for x in m]
        ratios = [a / b for a, b in zip(rms, off)] if off else []
        ratio = "%.2f" % st.median(ratios) if off else ""
        within = "%d of %d" % (sum(r <= 1.1 for r in ratios), len(ratios)) if off else ""
        settle = max(max(r["settling_time_s"] for r in x["robots"] if r["role"] == "follower") for x in m)
        changed = [sum(r.get("safety_filtered_ticks", 0) for r in x["robots"]) for x in m]
        braking = [sum(r.get("safety_braking_ticks", 0) for r in x["robots"]) for x in m]
        rows.append("| %s | %s | %d of %d | %.3f%s | %.3f | %.4f | %s | %s | %.1f | %s | %s | %s |" % (
            name if mode == "off" else "", mode, sum(g <= 0 for g in gaps), len(gaps), min(gaps), at_start,
            st.median(gaps), st.mean(rms), ratio, within, settle,
            *(("%d" % sum(c > 0 for c in changed), "%.1f" % st.mean(changed), "%d" % sum(b > 0 for b in braking))
              if mode == "on" else ("", "", ""))))
        off = rms
text = "The safety filter over seeds %d-%d (in process):\n\n%s\n" % (first, last, "\n".join(rows))
open(os.path.join(out, "summary.md"), "w").write(text)
print(text)
PY
