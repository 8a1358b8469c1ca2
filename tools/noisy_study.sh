#!/usr/bin/env bash
# The noisy leader (Fig. 28) per follower, over many seeds (issue 14, point 4): the noise-free
# circle column, the noisy leader as received, and the same with the followers' alpha-beta
# filter, on the same random starts, in process. Per follower (its slot 3.5, 7 or 10.5 m behind
# the leader) from the metrics window on: RMS error, the share of ticks with a wheel torque at
# the actuator's limit, and the torque rate (the change of each wheel's torque per tick,
# median and 95th percentile). Writes OUT/summary.md.
#   tools/noisy_study.sh OUT [FIRST LAST]   (default seeds 201-260)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:?usage: noisy_study.sh OUT [FIRST LAST]}
first=${2:-201} last=${3:-260}
echelon=${ECHELON:-$root/build/services/echelon}
mkdir -p "$out"
one() {  # one SEED
  local f
  for f in circle-column noisy-leader noisy-leader-filtered; do
    "$echelon" --log-level error run "$root/scenarios/$f.yaml" --out "$out/$1/$f" --in-process \
      --seed "$1" > /dev/null
  done
}
export -f one
export out root echelon
seq "$first" "$last" | xargs -P "$(nproc)" -I{} bash -c 'one "$1"' _ {}
/usr/bin/python3 - "$out" "$first" "$last" <<'PY'
import csv, os, statistics as st, sys, yaml
out, first, last = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
def pct(xs, q):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(q * (len(xs) - 1)))]
table = {}
for s in range(first, last + 1):
    for f in ("circle-column", "noisy-leader", "noisy-leader-filtered"):
        d = os.path.join(out, str(s), f)
        sc = yaml.safe_load(open(os.path.join(d, "scenario.yaml")))
        limit = sc["robot_model"]["max_torque_nm"] if "max_torque_nm" in sc.get("robot_model", {}) else 5.0
        window = sc["metrics"]["window_start_s"]
        last_tau, per = {}, {}
        for r in csv.DictReader(open(os.path.join(d, "trajectory.csv"))):
            i = r["robot"]
            if i == "0" or r["status"] == "255":
                continue
            tl, tr = float(r["tau_l"]), float(r["tau_r"])
            if float(r["t"]) >= window:
                p = per.setdefault(i, {"e2": [], "sat": 0, "n": 0, "rate": []})
                p["e2"].append(float(r["error"]) ** 2)
                p["n"] += 1
                p["sat"] += max(abs(tl), abs(tr)) >= limit - 1e-6
                if i in last_tau:
                    p["rate"] += [abs(tl - last_tau[i][0]), abs(tr - last_tau[i][1])]
            last_tau[i] = (tl, tr)
        for i, p in per.items():
            c = table.setdefault((f, i), {"rms": [], "sat": [], "rate50": [], "rate95": []})
            c["rms"].append(st.mean(p["e2"]) ** 0.5)
            c["sat"].append(p["sat"] / p["n"])
            c["rate50"].append(pct(p["rate"], 0.5))
            c["rate95"].append(pct(p["rate"], 0.95))
rows = ["| run | follower (slot behind the leader) | RMS after the window, mean / worst (m) | ticks at the torque limit, mean / worst | torque rate per tick, median / p95 (N m), mean over seeds |",
        "| --- | --- | --- | --- | --- |"]
slot = {"1": "1 (3.5 m)", "2": "2 (7 m)", "3": "3 (10.5 m)"}
for (f, i), c in sorted(table.items()):
    rows.append("| %s | %s | %.3f / %.3f | %.1f %% / %.1f %% | %.2f / %.2f |" % (
        f, slot.get(i, i), st.mean(c["rms"]), max(c["rms"]), 100 * st.mean(c["sat"]),
        100 * max(c["sat"]), st.mean(c["rate50"]), st.mean(c["rate95"])))
text = "The noisy leader per follower, seeds %d-%d (in process):\n\n%s\n" % (first, last, "\n".join(rows))
open(os.path.join(out, "summary.md"), "w").write(text)
print(text)
PY
