#!/usr/bin/env bash
# Fig. 30 as a 2 x 2 (issue 14, point 1): the dynamic fuzzy follower and the kinematic fuzzy
# baseline, each with the literal Eq. (14) planner and with the approach_backward change (not in
# the paper), on the same random starts, in process. Per cell over the seeds: the followers' RMS
# after the metrics window, their mean error over the last 20 s (well after the reversal at
# 30-34 s), the seeds where every follower ends within 0.1 m of its slot, and contacts.
# Writes OUT/summary.md.
#   tools/backward_study.sh OUT [FIRST LAST]   (default seeds 201-400)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:?usage: backward_study.sh OUT [FIRST LAST]}
first=${2:-201} last=${3:-400}
echelon=${ECHELON:-$root/build/services/echelon}
mkdir -p "$out"
one() {  # one SEED: both controllers as shipped, then each with the planner flag flipped
  local s=$1 c flag
  for c in fuzzy kinematic; do
    "$echelon" --log-level error run "$root/scenarios/backward-$c.yaml" --out "$out/$s/$c-shipped" \
      --in-process --seed "$s" > /dev/null
    flag=$([ $c = fuzzy ] && echo follower || echo kinematic)
    /usr/bin/python3 - "$out/$s/$c-shipped/scenario.yaml" "$out/$s/$c-flipped.yaml" "$flag" <<'PY'
import sys, yaml
s = yaml.safe_load(open(sys.argv[1]))
c = s["controllers"][sys.argv[3]]
c["approach_backward"] = not c["approach_backward"]
yaml.safe_dump(s, open(sys.argv[2], "w"))
PY
    "$echelon" --log-level error run "$out/$s/$c-flipped.yaml" --out "$out/$s/$c-flipped" \
      --in-process > /dev/null
  done
}
export -f one
export out root echelon
seq "$first" "$last" | xargs -P "$(nproc)" -I{} bash -c 'one "$1"' _ {}
/usr/bin/python3 - "$out" "$first" "$last" <<'PY'
import csv, json, os, statistics as st, sys, yaml
out, first, last = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
cells = {}
for s in range(first, last + 1):
    for c in ("fuzzy", "kinematic"):
        for v in ("shipped", "flipped"):
            d = os.path.join(out, str(s), "%s-%s" % (c, v))
            sc = yaml.safe_load(open(os.path.join(d, "scenario.yaml")))
            flag = sc["controllers"]["follower" if c == "fuzzy" else "kinematic"]["approach_backward"]
            m = json.load(open(os.path.join(d, "metrics.json")))
            fol = [r for r in m["robots"] if r["role"] == "follower"]
            end = sc["duration_s"]
            late, final = {}, {}
            for row in csv.DictReader(open(os.path.join(d, "trajectory.csv"))):
                if row["robot"] == "0" or float(row["t"]) < end - 20.0:
                    continue
                late.setdefault(row["robot"], []).append(float(row["error"]))
                final[row["robot"]] = float(row["error"])
            cells.setdefault((c, flag), []).append(dict(
                rms=st.mean(r["rms_error_after_window_m"] for r in fol),
                late=st.mean(st.mean(v) for v in late.values()),
                settled=max(final.values()) < 0.1,
                contact=m["contact"]["smallest_clearance_m"] <= 0.0,
                late_contact=m["clearance"]["smallest_m"] <= 0.0))  # from the window on
rows = ["| controller | planner | followers' RMS after the window, mean / worst (m) | mean error over the last 20 s, mean / worst (m) | seeds ending within 0.1 m | seeds with contact (of them after the window) |",
        "| --- | --- | --- | --- | --- | --- |"]
for (c, flag), xs in sorted(cells.items()):
    rows.append("| %s | %s | %.3f / %.3f | %.3f / %.3f | %d of %d | %d (%d) |" % (
        "dynamic fuzzy (the paper's)" if c == "fuzzy" else "kinematic fuzzy (ref. [12], reconstructed)",
        "approach_backward (not in the paper)" if flag else "literal Eq. (14)",
        st.mean(x["rms"] for x in xs), max(x["rms"] for x in xs),
        st.mean(x["late"] for x in xs), max(x["late"] for x in xs),
        sum(x["settled"] for x in xs), len(xs), sum(x["contact"] for x in xs),
        sum(x["late_contact"] for x in xs)))
text = "Fig. 30 as a 2 x 2, seeds %d-%d (in process):\n\n%s\n" % (first, last, "\n".join(rows))
open(os.path.join(out, "summary.md"), "w").write(text)
print(text)
PY
