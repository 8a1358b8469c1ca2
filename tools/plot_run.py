#!/usr/bin/python3
"""Plots of one run folder (trajectory.csv from echelon run, or its run.mcap from
echelon run --mcap): paths with start and end markers and the desired formation at a few
instants, distance to the desired pose over time, and wheel torques. Writes paths.png,
errors.png and torques.png into the folder.

usage: tools/plot_run.py RESULTS_DIR [--title TEXT] [--source csv|mcap]
  --source: what to read (default: trajectory.csv when the folder has one, else run.mcap)
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(folder, source=None):
    """Per robot, each trajectory.csv column as a list of floats. From run.mcap (its
    /echelon/trajectory channel, the same rows as the CSV's, the same doubles) when `source` is
    "mcap", or when it is None and the folder has no trajectory.csv."""
    csv_path = os.path.join(folder, "trajectory.csv")
    if source is None:
        source = "csv" if os.path.exists(csv_path) else "mcap"
    rows = {}
    if source == "mcap":
        from mcap_reader import messages

        for _topic, _t, data in messages(os.path.join(folder, "run.mcap"), {"/echelon/trajectory"}):
            tick = json.loads(data)
            for r in tick["robots"]:
                d = rows.setdefault(int(r["robot"]), {k: [] for k in CSV_COLUMNS})
                for k in CSV_COLUMNS:
                    v = tick[k] if k in ("tick", "t") else r[k]
                    d[k].append(float("nan") if v is None else float(v))
        return rows
    with open(csv_path) as f:
        for r in csv.DictReader(f):
            rid = int(r["robot"])
            d = rows.setdefault(rid, {k: [] for k in r})
            for k, v in r.items():
                d[k].append(float(v))
    return rows


CSV_COLUMNS = ["tick", "t", "robot", "x", "y", "phi", "speed", "yaw_rate", "wl", "wr", "x_d", "y_d",
               "error", "tau_l", "tau_r", "status", "safety", "safety_change"]


def footprint_size(folder):
    """The robots' outline (length, width) from the resolved scenario.yaml, centred on the axle
    midpoint (footprint_*_m in the robot model)."""
    size = {"footprint_length_m": 2.0, "footprint_width_m": 1.5}
    path = os.path.join(folder, "scenario.yaml")
    if os.path.exists(path):
        with open(path) as f:
            for line in f:
                key, _, value = line.strip().partition(":")
                if key in size:
                    size[key] = float(value)
    return size["footprint_length_m"], size["footprint_width_m"]


def footprint(ax, x, y, phi, color, alpha, size):
    c, s = math.cos(phi), math.sin(phi)
    hl, hw = size[0] / 2, size[1] / 2
    pts = [(hl, hw), (hl, -hw), (-hl, -hw), (-hl, hw), (hl, hw)]
    ax.plot([x + c * a - s * b for a, b in pts], [y + s * a + c * b for a, b in pts],
            color=color, alpha=alpha, lw=0.8)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("folder")
    ap.add_argument("--title", default=None)
    ap.add_argument("--source", choices=["csv", "mcap"], default=None)
    a = ap.parse_args()
    rows = load(a.folder, a.source)
    meta = {}
    mpath = os.path.join(a.folder, "metrics.json")
    if os.path.exists(mpath):
        with open(mpath) as f:
            meta = json.load(f)
    leader = next((m["robot"] for m in meta.get("robots", []) if m["role"] == "leader"), 0)
    title = a.title or meta.get("scenario", os.path.basename(a.folder))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    size = footprint_size(a.folder)

    fig, ax = plt.subplots(figsize=(8, 7))
    for i, (rid, d) in enumerate(sorted(rows.items())):
        col = colors[i % len(colors)]
        label = f"robot {rid}" + (" (leader)" if rid == leader else "")
        ax.plot(d["x"], d["y"], color=col, lw=1.4, label=label)
        ax.plot(d["x"][0], d["y"][0], "o", color=col, ms=7)
        ax.plot(d["x"][-1], d["y"][-1], "s", color=col, ms=7)
        n = len(d["t"])
        for j in (n // 4, n // 2, 3 * n // 4, n - 1):
            footprint(ax, d["x"][j], d["y"][j], d["phi"][j], col, 0.8, size)
            if rid != leader:
                ax.plot(d["x_d"][j], d["y_d"][j], "x", color=col, ms=8, mew=2)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{title}: paths (o start, square end, x desired, outlines at 1/4, 1/2, 3/4, end)",
                 fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(a.folder, "paths.png"), dpi=110)

    fig, ax = plt.subplots(figsize=(8, 4))
    for i, (rid, d) in enumerate(sorted(rows.items())):
        if rid == leader:
            continue
        ax.plot(d["t"], d["error"], color=colors[i % len(colors)], label=f"robot {rid}")
    ax.axhline(0.1, color="grey", ls="--", lw=0.8, label="0.1 m")
    ax.set_yscale("log")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("distance to desired pose (m)")
    ax.set_title(f"{title}: formation error", fontsize=10)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(a.folder, "errors.png"), dpi=110)

    fig, axes = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    for i, (rid, d) in enumerate(sorted(rows.items())):
        col = colors[i % len(colors)]
        axes[0].plot(d["t"], d["tau_l"], color=col, lw=0.8, label=f"robot {rid}")
        axes[1].plot(d["t"], d["tau_r"], color=col, lw=0.8)
    axes[0].set_ylabel("tau_l (N m)")
    axes[1].set_ylabel("tau_r (N m)")
    axes[1].set_xlabel("t (s)")
    axes[0].legend(fontsize=8, ncol=4)
    axes[0].set_title(f"{title}: wheel torques", fontsize=10)
    for x in axes:
        x.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(a.folder, "torques.png"), dpi=110)
    print(f"plots in {a.folder}: paths.png errors.png torques.png")


if __name__ == "__main__":
    sys.exit(main())
