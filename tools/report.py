#!/usr/bin/python3
"""The experiments report: figures and a metrics table from the folder tools/run_experiments.sh
fills (runs/NAME: one run with its trajectory; seeds/NAME/SEED: metrics over seeds;
validation*: the model against MuJoCo). Writes OUT/NAME.png per experiment, OUT/compare-*.png,
OUT/validation.png and OUT/index.md.

usage: tools/report.py OUT --experiments scenarios/experiments.json [--tables-only]

The metrics table and the switch study are generated blocks (tools/docs_numbers.py): the check
that the committed index agrees with a fresh run makes them with `run_experiments.sh --tables`,
which --tables-only serves (no figures; OUT/seeds and OUT/switch-study.md only).
"""
import argparse
import csv
import json
import math
import os
import shutil
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_run import footprint, footprint_size, load  # noqa: E402

DPI = 80
def marker(tier, command, name):
    return "<!-- generated (%s): %s > %s/index.md#%s -->" % (tier, command, command.split()[1][4:], name)


TABLES, SWITCHES = (marker("ci", "tools/run_experiments.sh OUT/experiments --tables", n) for n in ("metrics", "switches"))
NETWORK, NOISE = (marker("full", "tools/run_experiments.sh OUT/report", n) for n in ("network", "noise"))
END = "<!-- end generated -->"
COLORS = plt.rcParams["axes.prop_cycle"].by_key()["color"]


def load_json(path):
    with open(path) as f:
        return json.load(f)


def leader_of(metrics):
    return next(r["robot"] for r in metrics["robots"] if r["role"] == "leader")


def draw_paths(ax, rows, leader, title, size):
    for i, (rid, d) in enumerate(sorted(rows.items())):
        col = COLORS[i % len(COLORS)]
        ax.plot(d["x"], d["y"], color=col, lw=1.2,
                label=f"robot {rid}" + (" (leader)" if rid == leader else ""))
        ax.plot(d["x"][0], d["y"][0], "o", color=col, ms=6)
        ax.plot(d["x"][-1], d["y"][-1], "s", color=col, ms=6)
        n = len(d["t"])
        for j in (n // 3, 2 * n // 3, n - 1):
            footprint(ax, d["x"][j], d["y"][j], d["phi"][j], col, 1.0, size)
            if rid != leader:
                ax.plot(d["x_d"][j], d["y_d"][j], "x", color=col, ms=7, mew=1.5)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best")


def experiment_figure(out, name, run_dir, threshold):
    rows = load(run_dir)
    m = load_json(os.path.join(run_dir, "metrics.json"))
    leader = leader_of(m)
    fig = plt.figure(figsize=(12, 5))
    grid = fig.add_gridspec(2, 2, width_ratios=[1.15, 1])
    draw_paths(fig.add_subplot(grid[:, 0]), rows, leader,
               f"{name}: paths (o start, square end; outlines and x = desired at 1/3, 2/3, end)",
               footprint_size(run_dir))
    ax = fig.add_subplot(grid[0, 1])
    for i, (rid, d) in enumerate(sorted(rows.items())):
        if rid != leader:
            ax.plot(d["t"], [max(e, 1e-4) for e in d["error"]], color=COLORS[i % len(COLORS)],
                    lw=1, label=f"robot {rid}")
    ax.axhline(threshold, color="grey", ls="--", lw=0.8)
    ax.set_yscale("log")
    ax.set_ylabel("distance to desired (m)", fontsize=8)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7, ncol=3)
    ax = fig.add_subplot(grid[1, 1], sharex=ax)
    for i, (rid, d) in enumerate(sorted(rows.items())):
        if rid != leader:
            col = COLORS[i % len(COLORS)]
            ax.plot(d["t"], d["tau_l"], color=col, lw=0.6)
            ax.plot(d["t"], d["tau_r"], color=col, lw=0.6, ls=":")
    ax.set_ylabel("torque (N m; - left, : right)", fontsize=8)
    ax.set_xlabel("t (s)")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, f"{name}.png"), dpi=DPI)
    plt.close(fig)


def comparison_figure(out, comp, runs_dir):
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
    for i, (label, scenario) in enumerate(comp["runs"].items()):
        col = COLORS[i % len(COLORS)]
        folder = os.path.join(runs_dir, scenario)
        rows = load(folder)
        m = load_json(os.path.join(folder, "metrics.json"))
        leader = leader_of(m)
        followers = [d for rid, d in sorted(rows.items()) if rid != leader]
        if i == 0:
            d = rows[leader]
            axes[0].plot(d["x"], d["y"], color="black", lw=1.5, label="leader")
        for j, d in enumerate(followers):
            axes[0].plot(d["x"], d["y"], color=col, lw=0.9, label=label if j == 0 else None)
        t = followers[0]["t"]
        worst = [max(d["error"][k] for d in followers) for k in range(len(t))]
        axes[1].plot(t, [max(e, 1e-4) for e in worst], color=col, lw=1, label=label)
        period = t[1] - t[0]
        effort, energy, e_sum, w_sum = [], [], 0.0, 0.0
        for k in range(len(t)):
            for d in followers:
                e_sum += (d["tau_l"][k] ** 2 + d["tau_r"][k] ** 2) * period
                w_sum += (abs(d["tau_l"][k] * d["wl"][k]) + abs(d["tau_r"][k] * d["wr"][k])) * period
            effort.append(e_sum)
            energy.append(w_sum)
        axes[2].plot(t, energy, color=col, lw=1.2, label=f"{label}: energy (J)")
        axes[2].plot(t, effort, color=col, lw=1.0, ls="--", label=f"{label}: effort (N² m² s)")
    axes[0].set_aspect("equal", adjustable="datalim")
    axes[0].set_title("follower paths", fontsize=9)
    axes[0].legend(fontsize=7)
    axes[1].set_yscale("log")
    axes[1].set_title("worst follower's distance to its desired pose (m)", fontsize=9)
    axes[1].set_xlabel("t (s)")
    axes[1].legend(fontsize=7)
    axes[2].set_title("cumulative over the followers", fontsize=9)
    axes[2].set_xlabel("t (s)")
    axes[2].legend(fontsize=6)
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.suptitle(comp["title"], fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out, f"compare-{comp['name']}.png"), dpi=DPI)
    plt.close(fig)


def validation_figure(out):
    cases = [("fig3-arbitrary-torque", "Fig. 3: arbitrary torques"),
             ("fig4-equal-speed", "Fig. 4: equal wheel speeds"),
             ("fig5-unequal-speed", "Fig. 5: unequal wheel speeds"),
             ("fig6-equal-torque", "Fig. 6: equal torques"),
             ("unequal-torque", "unequal torques (Eq. (5) test)")]
    fig, axes = plt.subplots(2, len(cases), figsize=(16, 6.4))
    for j, (case, title) in enumerate(cases):
        series = [("validation", "model", "model (first principles)", "black", "-"),
                  ("validation", "mujoco-indirect", "MuJoCo, indirect", COLORS[0], "--"),
                  ("validation", "mujoco-direct", "MuJoCo, direct", COLORS[1], ":"),
                  ("validation-paper", "model", "Eq. (5) as printed", COLORS[3], "-.")]
        ref = None
        for folder, kind, label, col, ls in series:
            path = os.path.join(out, folder, f"{case}-{kind}.csv")
            if not os.path.exists(path):
                continue
            with open(path) as f:
                d = list(csv.DictReader(f))
            t = [float(r["t"]) for r in d]
            x = [float(r["x0"]) for r in d]
            y = [float(r["y0"]) for r in d]
            axes[0, j].plot(x, y, color=col, ls=ls, lw=1.2, label=label)
            if ref is None:
                ref = (x, y)
                continue
            n = min(len(x), len(ref[0]))
            dev = [max(1e-7, math.hypot(x[k] - ref[0][k], y[k] - ref[1][k])) for k in range(n)]
            axes[1, j].plot(t[:n], dev, color=col, ls=ls, lw=1.2, label=label)
        axes[0, j].set_title(title, fontsize=9)
        axes[0, j].set_aspect("equal", adjustable="datalim")
        axes[0, j].set_xlabel("x0 (m)")
        axes[1, j].set_yscale("log")
        axes[1, j].set_xlabel("t (s)")
        for ax in axes[:, j]:
            ax.grid(alpha=0.3, which="both")
    axes[0, 0].set_ylabel("y0 (m)")
    axes[1, 0].set_ylabel("deviation from the model (m)")
    axes[0, 0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "validation.png"), dpi=DPI)
    plt.close(fig)


def noise_sweep_figure(out):
    """Worst follower's RMS against the noise scale, as received and filtered (mean and worst
    over the seeds of tools/noise_sweep.sh)."""
    with open(os.path.join(out, "noise-sweep.csv")) as f:
        rows = list(csv.DictReader(f))
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for i, (filtered, label) in enumerate((("0", "as received (paper)"), ("1", "alpha-beta filtered"))):
        scales = sorted({float(r["scale"]) for r in rows})
        for ax, key, ylabel in ((axes[0], "rms_m", "worst follower's RMS from 20 s (m)"),
                                (axes[1], "effort", "effort, sum of followers (N² m² s)")):
            means, worsts = [], []
            for sc in scales:
                v = [float(r[key]) for r in rows if float(r["scale"]) == sc and r["filtered"] == filtered]
                means.append(statistics.mean(v))
                worsts.append(max(v))
            ax.plot(scales, means, "o-", color=COLORS[i], label=f"{label}: mean")
            ax.plot(scales, worsts, "x--", color=COLORS[i], label=f"{label}: worst")
            ax.set_ylabel(ylabel, fontsize=8)
    for ax in axes:
        ax.set_xlabel("noise scale (1 = 5 cm, 0.02 rad, 0.05 m/s per tick)", fontsize=8)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("Noisy leader data: formation error and effort against the noise level", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "noise-sweep.png"), dpi=DPI)
    plt.close(fig)


def noise_sweep_table(out):
    """The noise sweep's numbers: the worst follower's RMS from 20 s per noise scale, as received
    and filtered, mean / worst over the seeds (a generated block)."""
    with open(os.path.join(out, "noise-sweep.csv")) as f:
        rows = list(csv.DictReader(f))
    lines = [NOISE, "| noise scale | as received: RMS, mean / worst (m) | filtered: RMS, mean / worst (m) |",
             "| --- | --- | --- |"]
    for sc in sorted({r["scale"] for r in rows}, key=float):
        cell = lambda filtered: "%.3f / %.3f" % (  # noqa: E731
            statistics.mean(float(r["rms_m"]) for r in rows if r["scale"] == sc and r["filtered"] == filtered),
            max(float(r["rms_m"]) for r in rows if r["scale"] == sc and r["filtered"] == filtered))
        lines.append("| %s | %s | %s |" % (sc, cell("0"), cell("1")))
    return lines + [END]


def network_sweep_section(out, network):
    """The latency/loss sweeps (tools/network_sweeps.sh): a table of a few cells and the
    heatmaps, copied next to index.md as network-<scenario>-<what>.png."""
    lines = ["", "## Latency and loss on every robot-to-robot link (tools/network_sweeps.sh, echelon sweep)", "",
             "Formation RMS after the window (mean / worst seed, followers' RMS combined), worst settling, "
             "smallest clearance from the window's start, contact seeds (any time, the approach "
             "included); without and with delay compensation.", "", NETWORK,
             "| scenario | delay (ms) | loss | compensation | RMS (m) | worst settle (s) | clearance (m) | contact seeds |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    shown = {"intricate-column": [(0, 0), (0, 0.5), (100, 0), (200, 0), (200, 0.8), (400, 0), (400, 0.8)]}
    default = [(0, 0), (0, 0.5), (100, 0), (50, 0.1), (100, 0.2), (200, 0.3), (200, 0.5)]
    pictures = []
    for name in sorted(os.listdir(network)):
        summary = os.path.join(network, name, "sweep-summary.csv")
        if not os.path.exists(summary):
            continue
        with open(summary) as f:
            rows = list(csv.DictReader(f))
        for d, p in shown.get(name, default):
            for comp in ("0", "1"):
                r = next((r for r in rows if float(r["delay_ms"]) == d and float(r["loss"]) == p
                          and r["compensation"] == comp), None)
                if r:
                    lines.append("| %s | %g | %g | %s | %.4f / %.4f | %.1f | %.2f | %d |" % (
                        name, d, p, "on" if comp == "1" else "off", float(r["mean_rms_m"]),
                        float(r["worst_rms_m"]), float(r["worst_settling_s"]),
                        float(r["smallest_clearance_m"]),
                        round(float(r["contact_share"]) * int(r["seeds"]))))
        for what in ("rms", "settling", "contact"):
            src = os.path.join(network, name, "sweep-%s.png" % what)
            if os.path.exists(src):
                dst = "network-%s-%s.png" % (name, what)
                shutil.copyfile(src, os.path.join(out, dst))
                pictures += ["", "![%s %s](%s)" % (name, what, dst)]
    return lines + [END] + pictures


def seed_statistics(seeds_dir):
    """Per seed the worst follower (largest error, latest settling, ...) and the fleet's sums."""
    per_seed = []
    for seed in sorted(os.listdir(seeds_dir), key=int):
        m = load_json(os.path.join(seeds_dir, seed, "metrics.json"))
        f = [r for r in m["robots"] if r["role"] == "follower"]
        threshold = m["settling_threshold_m"]
        per_seed.append({
            "settle": max(r["settling_time_s"] for r in f),
            "settled": all(r["final_error_m"] <= threshold for r in f),
            "rms": max(r["rms_error_after_window_m"] for r in f),
            "max_after": max(r["max_error_after_window_m"] for r in f),
            "effort": sum(r["control_effort_n2m2s"] for r in f),
            "energy": sum(r["energy_j"] for r in f),
            "torque": max(r["max_torque_nm"] for r in f),
            "clearance": m["clearance"]["smallest_m"],
            "clearance_from": m["clearance"]["from_s"],
            "contact": m["contact"]["smallest_clearance_m"] == 0.0,
            "safe": m["clearance"]["safe"],
            "duration": m["duration_s"],
            "window": m["window_start_s"],
        })
    return per_seed


def fmt_settle(values, settled, duration):
    mean = statistics.mean(values)
    worst = max(values)
    unsettled = sum(1 for s in settled if not s)
    tail = f" ({unsettled} never)" if unsettled else ""
    return f"{mean:.1f} / {worst:.1f}{tail}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--experiments", required=True)
    ap.add_argument("--tables-only", action="store_true")
    a = ap.parse_args()
    spec = load_json(a.experiments)
    runs_dir = os.path.join(a.out, "runs")
    lines = ["# echelon experiments", "",
             "Generated by `tools/run_experiments.sh` (tools/report.py). Each metric over the seeds: "
             "mean / worst. Per seed, the worst follower counts (latest settling, largest RMS); "
             "effort and energy are summed over the followers; clearance is the smallest gap "
             "between two robots' outlines (config/robots/table1.yaml: 2 m x 1.5 m) from the time given (after the approach "
             "from the random starts), safe when at least 0.3 m; contact counts the seeds in which "
             "two outlines touched at any time, the approach included (the controllers have no "
             "collision avoidance).", "",
             TABLES,
             "| scenario | paper | seeds | settle to 0.1 m (s) | RMS after window (m) | max after window (m) "
             "| effort (N² m² s) | energy (J) | max torque (N m) | clearance from t (m) | unsafe seeds | contact seeds |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    figures = []
    for e in spec["experiments"]:
        name = e["scenario"]
        stats = seed_statistics(os.path.join(a.out, "seeds", name))
        col = lambda k: [s[k] for s in stats]  # noqa: E731
        mean_worst = lambda k, f="%.3f": (f + " / " + f) % (statistics.mean(col(k)), max(col(k)))  # noqa: E731
        lines.append("| %s | %s | %d | %s | %s | %s | %.0f / %.0f | %.0f / %.0f | %.2f / %.2f | %.0f s: %.2f / %.2f | %d | %d |" % (
            name, e["paper"], len(stats), fmt_settle(col("settle"), col("settled"), stats[0]["duration"]),
            mean_worst("rms"), mean_worst("max_after"),
            statistics.mean(col("effort")), max(col("effort")),
            statistics.mean(col("energy")), max(col("energy")),
            statistics.mean(col("torque")), max(col("torque")),
            stats[0]["clearance_from"], statistics.mean(col("clearance")), min(col("clearance")),
            sum(1 for s in stats if not s["safe"]), sum(1 for s in stats if s["contact"])))
        if a.tables_only:
            continue
        run_dir = os.path.join(runs_dir, name)
        m = load_json(os.path.join(run_dir, "metrics.json"))
        experiment_figure(a.out, name, run_dir, m["settling_threshold_m"])
        figures += ["", f"## {name} ({e['paper']})", "", f"![{name}]({name}.png)"]
        print(f"report: {name}", flush=True)
    lines.append(END)
    study = os.path.join(a.out, "switch-study.md")
    if os.path.exists(study):
        with open(study) as f:
            lines += ["", "## Switches of five followers, immediate against planned (tools/switch_study.sh)",
                      "", "Settled: from the switch at 25 s until every follower stays within 0.1 m; "
                      "clearance: the smallest gap between outlines from the switch on; mean / worst.",
                      "", SWITCHES, f.read().strip(), END]
    if a.tables_only:
        with open(os.path.join(a.out, "index.md"), "w") as f:
            f.write("\n".join(lines) + "\n")
        return 0
    for comp in spec["comparisons"]:
        comparison_figure(a.out, comp, runs_dir)
        figures += ["", f"## {comp['title']}", "", f"![{comp['name']}](compare-{comp['name']}.png)"]
    if os.path.exists(os.path.join(a.out, "noise-sweep.csv")):
        noise_sweep_figure(a.out)
        figures += ["", "## Noise level sweep (tools/noise_sweep.sh)", "", "![noise sweep](noise-sweep.png)", ""]
        figures += noise_sweep_table(a.out)
    network = os.path.join(a.out, "network")
    if os.path.isdir(network):
        figures += network_sweep_section(a.out, network)
    if os.path.isdir(os.path.join(a.out, "validation")):
        validation_figure(a.out)
        figures += ["", "## The model against MuJoCo (Figs. 3-6)", "", "![validation](validation.png)"]
    with open(os.path.join(a.out, "index.md"), "w") as f:
        f.write("\n".join(lines + figures) + "\n")
    print("index:", os.path.join(a.out, "index.md"))


if __name__ == "__main__":
    sys.exit(main())
