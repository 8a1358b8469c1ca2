#!/usr/bin/env bash
# A planned scenario over many seeds, in process (issue 14, point 2): per seed, whether outlines
# touched, the smallest gap between them, whether a follower found no planned path and fell back
# to the paper's pursuit (its agent logs it), the worst settling time and the followers' RMS.
# Writes OUT/summary.md (a row per range of seeds) and OUT/seeds.csv.
#   tools/approach_study.sh OUT [--scenario FILE] [FIRST-LAST ...]
#   (default seeds 201-400, scenarios/circle-column-planned.yaml)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:?usage: approach_study.sh OUT [--scenario FILE] [FIRST-LAST ...]}
shift
scenario=scenarios/circle-column-planned.yaml
if [ "${1:-}" = --scenario ]; then scenario=$2; shift 2; fi
ranges=("$@")
[ ${#ranges[@]} -gt 0 ] || ranges=(201-400)
echelon=${ECHELON:-$root/build/services/echelon}
mkdir -p "$out"
one() {  # one SEED
  "$echelon" --log-level warn run "$root/$scenario" --out "$out/$1" --in-process --seed "$1" \
    2> "$out/$1.log" > /dev/null || { echo "seed $1 failed: $out/$1.log" >&2; return 255; }
}
export -f one
export out root echelon scenario
for r in "${ranges[@]}"; do seq "${r%-*}" "${r#*-}"; done |
  xargs -P "$(nproc)" -I{} bash -c 'one "$1"' _ {}
/usr/bin/python3 - "$out" "$scenario" "${ranges[@]}" <<'PY'
import json, os, statistics as st, sys
out, scenario = sys.argv[1], sys.argv[2]
ranges = [tuple(map(int, r.split("-"))) for r in sys.argv[3:]]
rows, lines = [], ["seed,contact,smallest_gap_m,gap_at_s,pair,fallback,worst_settling_s,rms_m"]
for s in [s for a, b in ranges for s in range(a, b + 1)]:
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
text = ["| seeds | contacts | fell back to pursuit | smallest gap (m) | median smallest gap (m) | worst settling (s) | median settling (s) | followers' RMS after the window, mean / worst (m) |",
        "| --- | --- | --- | --- | --- | --- | --- | --- |"]
for a, b in ranges:
    rs = [r for r in rows if a <= r["seed"] <= b]
    gaps = sorted(r["gap"] for r in rs)
    text.append("| %d-%d | %d | %d | %.3f | %.3f | %.1f | %.1f | %.4f / %.4f |" % (
        a, b, sum(r["contact"] for r in rs), sum(r["fallback"] for r in rs), gaps[0],
        st.median(gaps), max(r["settle"] for r in rs), st.median(r["settle"] for r in rs),
        st.mean(r["rms"] for r in rs), max(r["rms"] for r in rs)))
bad = [r for r in rows if r["contact"] or r["fallback"]]
if bad:
    def what(r):
        parts = (["contact at %.2f s" % r["at"] if r["at"] is not None else "contact"] if r["contact"] else [])
        return "%d (%s)" % (r["seed"], ", ".join(parts + (["fallback"] if r["fallback"] else [])))
    text += ["", "Seeds with contact or a fallback: " + ", ".join(what(r) for r in bad)]
open(os.path.join(out, "summary.md"), "w").write("\n".join(text) + "\n")
print("\n".join(text))
PY
