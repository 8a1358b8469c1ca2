#!/usr/bin/env bash
# A planned scenario over many seeds, in process (issue 14, point 2): per seed, whether outlines
# touched, the smallest gap between them, whether a follower found no planned path and fell back
# to the paper's pursuit (its agent logs it), the worst settling time and the followers' RMS.
# Writes OUT/summary.md and OUT/seeds.csv.
#   tools/approach_study.sh OUT [FIRST LAST] [SCENARIO]
#   (default seeds 201-400, scenarios/circle-column-planned.yaml)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:?usage: approach_study.sh OUT [FIRST LAST] [SCENARIO]}
first=${2:-201} last=${3:-400} scenario=${4:-scenarios/circle-column-planned.yaml}
echelon=${ECHELON:-$root/build/services/echelon}
mkdir -p "$out"
one() {  # one SEED
  "$echelon" --log-level warn run "$root/$scenario" --out "$out/$1" --in-process --seed "$1" \
    2> "$out/$1.log" > /dev/null || { echo "seed $1 failed: $out/$1.log" >&2; return 255; }
}
export -f one
export out root echelon scenario
seq "$first" "$last" | xargs -P "$(nproc)" -I{} bash -c 'one "$1"' _ {}
/usr/bin/python3 - "$out" "$first" "$last" "$scenario" <<'PY'
import json, os, statistics as st, sys
out, first, last, scenario = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
rows, lines = [], ["seed,contact,smallest_gap_m,gap_at_s,pair,fallback,worst_settling_s,rms_m"]
for s in range(first, last + 1):
    m = json.load(open(os.path.join(out, str(s), "metrics.json")))
    log = open(os.path.join(out, "%d.log" % s)).read()
    c = m["contact"]
    fol = [r for r in m["robots"] if r["role"] == "follower"]
    settle = max(r["settling_time_s"] if r["settling_time_s"] is not None else float("inf") for r in fol)
    rms = st.mean(r["rms_error_after_window_m"] for r in fol)
    fallback = "no transition into" in log
    row = dict(seed=s, contact=c["smallest_clearance_m"] <= 0, gap=c["smallest_clearance_m"],
               at=c.get("t_s"), pair=c.get("robots"),
               fallback=fallback, settle=settle, rms=rms)
    rows.append(row)
    lines.append("%d,%d,%.4f,%s,%s,%d,%.2f,%.5f" % (s, row["contact"], row["gap"], row["at"],
                 "-".join(map(str, row["pair"] or [])), fallback, settle, rms))
open(os.path.join(out, "seeds.csv"), "w").write("\n".join(lines) + "\n")
n = len(rows)
gaps = sorted(r["gap"] for r in rows)
text = ["# %s over seeds %d-%d (in process)" % (scenario, first, last), "",
        "| seeds | contacts | fell back to pursuit | smallest gap (m) | median smallest gap (m) | worst settling (s) | median settling (s) | followers' RMS after the window, mean / worst (m) |",
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
        "| %d | %d | %d | %.3f | %.3f | %.1f | %.1f | %.4f / %.4f |" % (
            n, sum(r["contact"] for r in rows), sum(r["fallback"] for r in rows), gaps[0],
            st.median(gaps), max(r["settle"] for r in rows), st.median(r["settle"] for r in rows),
            st.mean(r["rms"] for r in rows), max(r["rms"] for r in rows)), ""]
bad = [r for r in rows if r["contact"] or r["fallback"]]
if bad:
    text.append("Seeds with contact or a fallback: " + ", ".join(
        "%d (%s%s)" % (r["seed"], "contact %.2f s" % r["at"] if r["contact"] and r["at"] is not None else
                       "contact" if r["contact"] else "", ", fallback" if r["fallback"] else "") for r in bad))
open(os.path.join(out, "summary.md"), "w").write("\n".join(text) + "\n")
print("\n".join(text))
PY
