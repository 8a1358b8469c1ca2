#!/usr/bin/env bash
# Runs every scenario in scenarios/ (in process by default, --dds for the DDS system), plots
# each, and writes an index page with the figures and a metrics table.
#   tools/run_experiments.sh OUT_DIR [--dds]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:?usage: run_experiments.sh OUT_DIR [--dds]}
mode=${2:-}
echelon=${ECHELON:-$root/build/services/echelon}
mkdir -p "$out"
scenarios=("$root"/scenarios/*.yaml)
i=0
for f in "${scenarios[@]}"; do
  i=$((i + 1))
  name=$(basename "$f" .yaml)
  echo "[$i/${#scenarios[@]}] $name"
  if [ "$mode" = --dds ]; then
    "$root/scripts/netns-run" "$echelon" --log-level warn run "$f" --out "$out/$name"
  else
    "$echelon" --log-level warn run "$f" --out "$out/$name" --in-process
  fi
  /usr/bin/python3 "$root/tools/plot_run.py" "$out/$name" > /dev/null
done
/usr/bin/python3 - "$out" "${scenarios[@]}" <<'PY'
import json, os, sys
out = sys.argv[1]
lines = ["# echelon experiments", "",
         "| scenario | followers settle (max, s) | RMS after window (max, m) | effort (sum) | energy (sum, J) | closest approach (m) |",
         "| --- | --- | --- | --- | --- | --- |"]
figures = []
for path in sys.argv[2:]:
    name = os.path.basename(path)[:-5]
    m = json.load(open(os.path.join(out, name, "metrics.json")))
    f = [r for r in m["robots"] if r["role"] == "follower"]
    lines.append("| %s | %.1f | %.3f | %.0f | %.0f | %.2f |" % (
        name, max(r["settling_time_s"] for r in f), max(r["rms_error_after_window_m"] for r in f),
        sum(r["control_effort_n2m2s"] for r in f), sum(r["energy_j"] for r in f),
        m["closest_approach"]["distance_m"]))
    figures += ["", "## " + name, "", "![paths](%s/paths.png)" % name,
                "![errors](%s/errors.png)" % name]
open(os.path.join(out, "index.md"), "w").write("\n".join(lines + figures) + "\n")
print("index:", os.path.join(out, "index.md"))
PY
