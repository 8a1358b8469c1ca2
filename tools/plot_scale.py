#!/usr/bin/python3
"""The cost against the fleet size (issue 16, docs/benchmarks.md "Against the fleet size"):
in process, the wall time per simulated second and the memory (tools/scale_in_process.sh's
scale-inproc.csv); over DDS, the control loop's median, the lockstep speed, the time until
every robot is up and the memory per robot (tools/scale_dds.sh's scale-dds.csv, one line per
agents-per-process setting). Log-log, with the slope of the last two sizes printed; guides of
slope 1 and 2 show where the cost grows faster than linearly.

usage: tools/plot_scale.py --inproc FOLDER --dds FOLDER --out PNG
"""
import argparse
import csv
import math
import os
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def rows(folder, name):
    path = os.path.join(folder, name)
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def slope(xs, ys):
    """The log-log slope between the two largest sizes."""
    if len(xs) < 2 or ys[-1] <= 0 or ys[-2] <= 0:
        return float("nan")
    return math.log(ys[-1] / ys[-2]) / math.log(xs[-1] / xs[-2])


def guides(ax, xs, y0):
    """Lines of slope 1 and 2 through the first point."""
    if not xs:
        return
    lo, hi = min(xs), max(xs)
    for power, style in ((1, ":"), (2, "--")):
        ax.plot([lo, hi], [y0, y0 * (hi / lo) ** power], "k" + style, lw=0.8,
                label="N" if power == 1 else "N^2")


def finish(ax, title):
    ax.set_title(title)
    ax.set_xlabel("robots")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--inproc", required=True)
    ap.add_argument("--dds", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()

    inproc = sorted(rows(a.inproc, "scale-inproc.csv"), key=lambda r: int(r["robots"]))
    dds = defaultdict(list)
    for r in rows(a.dds, "scale-dds.csv"):
        if r["loop_median_us"]:
            dds[int(r["per_process"])].append(r)
    for k in dds:
        dds[k].sort(key=lambda r: int(r["robots"]))

    fig, axes = plt.subplots(2, 2, figsize=(11, 8.5))
    # In process: wall seconds per simulated second, and memory.
    ax = axes[0][0]
    n = [int(r["robots"]) for r in inproc]
    cost = [float(r["wall_s"]) / float(r["seconds"]) for r in inproc]
    ax.loglog(n, cost, "o-", label="in process")
    guides(ax, n, cost[0] if cost else 1)
    finish(ax, "in process: wall s per simulated s (slope %.2f)" % slope(n, cost))

    ax = axes[0][1]
    mem = [float(r["memory_mb"]) for r in inproc]
    ax.loglog(n, mem, "o-", label="in process, whole run")
    for k, rs in sorted(dds.items()):
        ax.loglog([int(r["robots"]) for r in rs], [float(r["robots_mb"]) for r in rs], "s-",
                  label="DDS, robot processes, %d per process" % k)
    guides(ax, n, mem[0] if mem else 1)
    finish(ax, "peak resident memory (MB)")

    # Over DDS: the loop and the time to start.
    ax = axes[1][0]
    for k, rs in sorted(dds.items()):
        x = [int(r["robots"]) for r in rs]
        y = [float(r["loop_median_us"]) / 1000 for r in rs]
        ax.loglog(x, y, "s-", label="%d per process (slope %.2f)" % (k, slope(x, y)))
    first = next(iter(sorted(dds.items())), (None, []))[1]
    if first:
        guides(ax, [int(r["robots"]) for r in first], float(first[0]["loop_median_us"]) / 1000)
    finish(ax, "DDS lockstep: control loop median (ms)")

    ax = axes[1][1]
    for k, rs in sorted(dds.items()):
        x = [int(r["robots"]) for r in rs]
        ax.loglog(x, [float(r["up_s"]) for r in rs], "s-", label="up after (s), %d per process" % k)
        ax.loglog(x, [float(r["speed"]) for r in rs], "^--",
                  label="x real time, %d per process" % k)
    finish(ax, "DDS lockstep: start-up and speed")

    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print("wrote", a.out)


if __name__ == "__main__":
    main()
