#!/usr/bin/env bash
# The intricate path (Figs. 24-25; issue 14, point 5) over many seeds, in process: where on the
# figure-eight the followers' error peaks. Per run, from the leader's recorded motion: the path
# covered, the crossings (where its curvature changes sign) and the tightest bends (the largest
# |curvature|); per follower the largest error from 2 s before to 10 s after each tight bend against the
# largest within 5 s of each crossing (after the metrics window). Writes OUT/summary.md and
# OUT/intricate.png (the first seed: each follower's error and the leader's curvature).
#   tools/intricate_study.sh OUT [FIRST LAST]   (default seeds 1-20)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:?usage: intricate_study.sh OUT [FIRST LAST]}
first=${2:-1} last=${3:-20}
echelon=${ECHELON:-$root/build/services/echelon}
mkdir -p "$out"
one() {  # one SEED
  "$echelon" --log-level error run "$root/scenarios/intricate-column.yaml" --out "$out/$1" \
    --in-process --seed "$1" > /dev/null || { echo "seed $1 failed" >&2; return 255; }
}
export -f one
export out root echelon
seq "$first" "$last" | xargs -P "$(nproc)" -I{} bash -c 'one "$1"' _ {}
/usr/bin/python3 - "$out" "$first" "$last" <<'PY'
import csv, json, math, os, statistics as st, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

out, first, last = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
BEFORE_BEND_S, AFTER_BEND_S, AROUND_CROSSING_S = 2.0, 10.0, 5.0


def analyse(folder):
    m = json.load(open(os.path.join(folder, "metrics.json")))
    rows = {}
    for r in csv.DictReader(open(os.path.join(folder, "trajectory.csv"))):
        rows.setdefault(int(r["robot"]), []).append(r)
    lead = rows[0]
    t = [float(r["t"]) for r in lead]
    covered = sum(math.hypot(float(b["x"]) - float(a["x"]), float(b["y"]) - float(a["y"]))
                  for a, b in zip(lead, lead[1:]))
    # Curvature of the leader's path once it moves (the ramp ends at 2 s).
    k = [float(r["yaw_rate"]) / float(r["speed"]) if float(r["speed"]) > 0.1 else 0.0 for r in lead]
    moving = [i for i in range(len(t)) if t[i] >= 3.0]
    crossings = [t[i] for i, j in zip(moving, moving[1:]) if (k[i] > 0) != (k[j] > 0)]
    kmax = max(abs(k[i]) for i in moving)
    bends, i = [], moving[0]
    while i < len(t) - 1:  # local maxima of |k| within 2 % of the largest, one per bend
        if abs(k[i]) >= 0.98 * kmax and abs(k[i]) >= abs(k[i - 1]) and abs(k[i]) >= abs(k[i + 1]):
            if not bends or t[i] - bends[-1] > 5.0:
                bends.append(t[i])
        i += 1
    window = m["window_start_s"]
    per = {}
    for rid, rs in sorted(rows.items()):
        if rid == 0:
            continue
        e = [(float(r["t"]), float(r["error"])) for r in rs if float(r["t"]) >= window]
        peak_t, peak = max(e, key=lambda p: p[1])
        late = [r for r in rs if float(r["t"]) >= window]
        slot_speed = max(math.hypot(float(b["x_d"]) - float(a["x_d"]), float(b["y_d"]) - float(a["y_d"]))
                         / (float(b["t"]) - float(a["t"])) for a, b in zip(late, late[1:]))
        near = lambda ts, lo, hi: max((v for tt, v in e if any(c + lo <= tt <= c + hi for c in ts)), default=float("nan"))
        per[rid] = dict(rms=next(r["rms_error_after_window_m"] for r in m["robots"] if r["robot"] == rid),
                        peak=peak, peak_t=peak_t, slot_speed=slot_speed,
                        after_bends=near(bends, -BEFORE_BEND_S, AFTER_BEND_S),
                        at_crossings=near(crossings, -AROUND_CROSSING_S, AROUND_CROSSING_S),
                        lag=min((peak_t - b for b in bends), key=abs))
    return dict(covered=covered, crossings=crossings, bends=bends, kmax=kmax, per=per, t=t, k=k,
                rows=rows, window=window)


runs = {s: analyse(os.path.join(out, str(s))) for s in range(first, last + 1)}
a0 = runs[first]
lines = ["Seeds %d-%d (%d runs, in process). The leader covers %.1f m; its curvature changes sign "
         "at t = %s s (the crossings) and is largest (|k| = %.3f 1/m) at t = %s s (the tight bends). "
         "Per follower, mean / worst over the seeds:" % (
             first, last, len(runs), a0["covered"], ", ".join("%.1f" % c for c in a0["crossings"]),
             a0["kmax"], ", ".join("%.1f" % b for b in a0["bends"])), "",
         "| follower | RMS after the window (m) | largest error (m) | largest from %g s before to %g s after a tight bend (m) | largest within %g s of a crossing (m) | the peak's time from the nearest tight bend (s) | its slot's largest speed (m/s) |" % (BEFORE_BEND_S, AFTER_BEND_S, AROUND_CROSSING_S),
         "| --- | --- | --- | --- | --- | --- | --- |"]
for rid in sorted(a0["per"]):
    col = lambda key: [r["per"][rid][key] for r in runs.values()]  # noqa: E731
    mw = lambda key: "%.3f / %.3f" % (st.mean(col(key)), max(col(key)))  # noqa: E731
    lines.append("| robot %d | %s | %s | %s | %s | %.1f / %.1f | %.2f |" % (
        rid, mw("rms"), mw("peak"), mw("after_bends"), mw("at_crossings"),
        st.mean(col("lag")), max(col("lag"), key=abs), max(col("slot_speed"))))
unchanged = all(r["crossings"] == a0["crossings"] and r["bends"] == a0["bends"] for r in runs.values())
lines += ["", "The leader's path is the same in every seed: %s." % ("yes" if unchanged else "NO")]
text = "\n".join(lines) + "\n"
open(os.path.join(out, "summary.md"), "w").write(text)
print(text)

fig, ax = plt.subplots(figsize=(11, 3.8))
for rid, rs in sorted(a0["rows"].items()):
    if rid:
        ax.plot([float(r["t"]) for r in rs], [float(r["error"]) for r in rs], lw=0.9, label="robot %d" % rid)
ax.set_ylim(0, 0.5)
ax.set_xlabel("t (s)")
ax.set_ylabel("distance to desired (m)")
ax.axvline(a0["window"], color="grey", lw=0.6)
k2 = ax.twinx()
k2.plot(a0["t"], a0["k"], color="black", lw=0.7, ls=":", label="leader's curvature")
k2.set_ylabel("leader's curvature (1/m)")
for b in a0["bends"]:
    ax.axvline(b, color="tab:red", lw=0.5, ls="--")
for c in a0["crossings"]:
    ax.axvline(c, color="tab:green", lw=0.8)
ax.legend(loc="upper left", fontsize=7)
k2.legend(loc="upper right", fontsize=7)
ax.set_title("intricate-column, seed %d: error against the leader's curvature (red dashed: tight bends, green: crossings)" % first, fontsize=9)
fig.tight_layout()
fig.savefig(os.path.join(out, "intricate.png"), dpi=80)
PY
