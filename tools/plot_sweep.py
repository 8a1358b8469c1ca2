#!/usr/bin/python3
"""Heatmaps of an `echelon sweep` folder (sweep.csv): over one-way delay and loss, the mean
formation RMS after the window, the worst settling time and the share of seeds with contact,
each without and with delay compensation side by side. Writes sweep-rms.png,
sweep-settling.png, sweep-contact.png and sweep-summary.csv (the per-cell aggregates) into
the folder.

usage: tools/plot_sweep.py SWEEP_DIR [--title TEXT]
"""
import argparse
import csv
import math
import os
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(folder):
    with open(os.path.join(folder, "sweep.csv")) as f:
        return list(csv.DictReader(f))


def aggregate(rows):
    """(compensation, delay, loss) -> mean RMS, worst RMS, worst settling, contact share,
    seeds, switch completion (worst), share of seeds whose switch completed."""
    cells = defaultdict(list)
    for r in rows:
        cells[(int(r["compensation"]), float(r["delay_ms"]), float(r["loss"]))].append(r)
    out = {}
    for key, rs in cells.items():
        rms = [float(r["formation_rms_after_m"]) for r in rs]
        completion = [float(r["switch_completion_s"]) for r in rs if r["switch_completion_s"] != "nan"]
        out[key] = {
            "mean_rms_m": sum(rms) / len(rms),
            "worst_rms_m": max(rms),
            "worst_settling_s": max(float(r["worst_settling_s"]) for r in rs),
            "contact_share": sum(int(r["contact"]) for r in rs) / len(rs),
            "smallest_clearance_m": min(float(r["smallest_clearance_m"]) for r in rs),
            "worst_switch_completion_s": max(completion) if completion else math.nan,
            "seeds": len(rs),
        }
    return out


def heatmap(folder, agg, field, label, name, title, fmt, log=False):
    comps = sorted({k[0] for k in agg})
    delays = sorted({k[1] for k in agg})
    losses = sorted({k[2] for k in agg})
    fig, axes = plt.subplots(1, len(comps), figsize=(5.2 * len(comps), 4.4), squeeze=False)
    values = [agg[k][field] for k in agg if not math.isnan(agg[k][field])]
    lo, hi = (min(values), max(values)) if values else (0, 1)
    for ax, comp in zip(axes[0], comps):
        grid = [[agg.get((comp, d, p), {}).get(field, math.nan) for p in losses] for d in delays]
        shown = [[math.log10(max(v, 1e-4)) if log and not math.isnan(v) else v for v in row] for row in grid]
        im = ax.imshow(shown, origin="lower", aspect="auto", cmap="viridis",
                       vmin=math.log10(max(lo, 1e-4)) if log else lo,
                       vmax=math.log10(max(hi, 1e-4)) if log else hi)
        for i, row in enumerate(grid):
            for j, v in enumerate(row):
                ax.text(j, i, fmt % v if not math.isnan(v) else "-", ha="center", va="center",
                        color="white", fontsize=8)
        ax.set_xticks(range(len(losses)), ["%g" % p for p in losses])
        ax.set_yticks(range(len(delays)), ["%g" % d for d in delays])
        ax.set_xlabel("loss probability (every robot-to-robot link)")
        ax.set_ylabel("one-way delay, ms")
        ax.set_title("%s compensation" % ("with" if comp else "without"))
        cb = fig.colorbar(im, ax=ax)
        cb.set_label(("log10 " if log else "") + label)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, name), dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("folder")
    ap.add_argument("--title", default=None)
    a = ap.parse_args()
    rows = load(a.folder)
    if not rows:
        raise SystemExit("%s/sweep.csv has no rows" % a.folder)
    agg = aggregate(rows)
    seeds = max(v["seeds"] for v in agg.values())
    title = a.title or os.path.basename(os.path.abspath(a.folder))
    heatmap(a.folder, agg, "mean_rms_m", "formation RMS after the window, m", "sweep-rms.png",
            "%s: mean formation RMS over %d seeds" % (title, seeds), "%.3f", log=True)
    heatmap(a.folder, agg, "worst_settling_s", "worst settling time, s", "sweep-settling.png",
            "%s: worst settling time over %d seeds" % (title, seeds), "%.1f")
    heatmap(a.folder, agg, "contact_share", "share of seeds with contact", "sweep-contact.png",
            "%s: seeds whose outlines touched" % title, "%.2f")
    with open(os.path.join(a.folder, "sweep-summary.csv"), "w", newline="") as f:
        w = csv.writer(f)
        fields = ["mean_rms_m", "worst_rms_m", "worst_settling_s", "contact_share",
                  "smallest_clearance_m", "worst_switch_completion_s", "seeds"]
        w.writerow(["compensation", "delay_ms", "loss"] + fields)
        for key in sorted(agg):
            w.writerow(list(key) + ["%.6g" % agg[key][k] for k in fields])
    print("heatmaps and sweep-summary.csv in %s" % a.folder)


if __name__ == "__main__":
    main()
