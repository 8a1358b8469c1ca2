#!/usr/bin/python3
"""The experiments' goals (scenarios/goals.yaml) over runs of many seeds.

  goals.py check DIR SCENARIO          DIR/SEED/metrics.json: every goal in every seed, else exit 1
                                       naming the seed, the goal and the value (CI, 20 seeds)
  goals.py study DIR FIRST LAST        DIR/SCENARIO/SEED/metrics.json for each scenario of the
                                       goals file: DIR/goals.md (mean, distribution, worst and the
                                       seeds that miss, per goal), DIR/goals.csv, DIR/goals.png
"""
import argparse
import csv
import json
import math
import os
import statistics
import sys

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
GOALS = os.path.join(ROOT, "scenarios", "goals.yaml")
BOUNDS = {"below": ("<", lambda v, b: v < b), "at_most": ("<=", lambda v, b: v <= b),
          "above": (">", lambda v, b: v > b)}


def load_goals():
    with open(GOALS) as f:
        goals = yaml.safe_load(f)
    for scenario, items in goals.items():
        for g in items:
            kinds = [k for k in BOUNDS if k in g]
            if len(kinds) != 1 or g.get("per") not in ("follower", "run"):
                sys.exit("%s: %s: %s: give per: follower|run and one of %s" % (
                    GOALS, scenario, g.get("metric"), ", ".join(BOUNDS)))
            g["bound"] = kinds[0]
    return goals


def value(metrics, goal):
    """The seed's value for a goal: the worst follower's (the largest for an upper bound, the
    smallest for a lower one), or the run's. A follower that never settles counts as +inf."""
    if goal["per"] == "run":
        v = metrics
        for key in goal["metric"].split("."):
            v = v[key]
        return float(v)
    vs = [r[goal["metric"]] for r in metrics["robots"] if r["role"] == "follower"]
    vs = [math.inf if v is None else float(v) for v in vs]
    return min(vs) if goal["bound"] == "above" else max(vs)


def met(goal, v):
    return BOUNDS[goal["bound"]][1](v, goal[goal["bound"]])


def seed_dirs(folder):
    return sorted((int(d) for d in os.listdir(folder) if d.isdigit()))


def metrics_of(folder, seed):
    with open(os.path.join(folder, str(seed), "metrics.json")) as f:
        return json.load(f)


def check(folder, scenario):
    goals = load_goals()
    if scenario not in goals:
        sys.exit("%s: no goals for '%s'" % (GOALS, scenario))
    failures, worst = [], {}
    seeds = seed_dirs(folder)
    for seed in seeds:
        m = metrics_of(folder, seed)
        for g in goals[scenario]:
            v = value(m, g)
            w = worst.get(g["metric"])
            worse = w is None or (v < w if g["bound"] == "above" else v > w)
            worst[g["metric"]] = v if worse else w
            if not met(g, v):
                failures.append("seed %d: %s = %g, goal %s %g (%s)" % (
                    seed, g["metric"], v, BOUNDS[g["bound"]][0], g[g["bound"]], g["what"]))
    print("%s, %d seeds, worst: %s" % (scenario, len(seeds), ", ".join(
        "%s %.4g" % (k, v) for k, v in worst.items())))
    for line in failures:
        print("MISSED " + line, file=sys.stderr)
    return 1 if failures else 0


def quantile(ordered, q):
    """The nearest-rank quantile of values ordered best first (no interpolation: every figure
    is a seed's value)."""
    return ordered[max(0, math.ceil(q * len(ordered)) - 1)]


def fmt(v):
    return "never" if math.isinf(v) else "%.4g" % v


def study(folder, first, last):
    goals = load_goals()
    seeds = list(range(first, last + 1))
    lines = ["| scenario | goal | bound | mean | 50 % | 90 % | 99 % | worst (seed) | seeds that miss |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    table, panels = [["scenario", "metric", "seed", "value", "met"]], []
    for scenario, items in goals.items():
        runs = {s: metrics_of(os.path.join(folder, scenario), s) for s in seeds}
        for g in items:
            vs = {s: value(m, g) for s, m in runs.items()}
            lower = g["bound"] == "above"
            order = sorted(vs.values(), reverse=lower)  # best first, the worst last
            worst_seed = min(vs, key=vs.get) if lower else max(vs, key=vs.get)
            missed = [s for s in seeds if not met(g, vs[s])]
            finite = [v for v in vs.values() if not math.isinf(v)]
            lines.append("| %s | %s | %s %g | %s | %s | %s | %s | %s (%d) | %s |" % (
                scenario, g["what"], BOUNDS[g["bound"]][0], g[g["bound"]],
                fmt(statistics.mean(finite)) + ("" if len(finite) == len(vs) else " (settled seeds)"),
                fmt(quantile(order, 0.5)), fmt(quantile(order, 0.9)), fmt(quantile(order, 0.99)),
                fmt(vs[worst_seed]), worst_seed,
                "none" if not missed else "%d: %s" % (len(missed), ", ".join(map(str, missed[:12]))
                                                      + (", ..." if len(missed) > 12 else ""))))
            for s in seeds:
                table.append([scenario, g["metric"], s, repr(vs[s]), int(met(g, vs[s]))])
            panels.append((scenario, g, [vs[s] for s in seeds]))
    text = ("Over seeds %d-%d (%d seeds; per seed the worst follower). A percentile p is the "
            "value that p of the seeds do at least as well as (nearest rank).\n\n%s\n"
            % (first, last, len(seeds), "\n".join(lines)))
    with open(os.path.join(folder, "goals.md"), "w") as f:
        f.write(text)
    with open(os.path.join(folder, "goals.csv"), "w", newline="") as f:
        csv.writer(f).writerows(table)
    figure(folder, panels, first, last)
    print(text)
    return 0


def figure(folder, panels, first, last):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    cols = 4
    rows = math.ceil(len(panels) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4 * cols, 2.6 * rows), squeeze=False)
    for ax, (scenario, g, vs) in zip(axes.flat, panels):
        finite = [v for v in vs if not math.isinf(v)]
        ax.hist(finite, bins=30, color="tab:blue", alpha=0.8)
        ax.axvline(g[g["bound"]], color="tab:red", ls="--", lw=1, label="goal")
        never = len(vs) - len(finite)
        ax.set_title("%s\n%s%s" % (scenario, g["metric"], " (%d never)" % never if never else ""),
                     fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[len(panels):]:
        ax.axis("off")
    axes.flat[0].legend(fontsize=7)
    fig.suptitle("The goals over seeds %d-%d: per seed the worst follower (red: the goal)" % (first, last),
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "goals.png"), dpi=80)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("check")
    c.add_argument("dir")
    c.add_argument("scenario")
    s = sub.add_parser("study")
    s.add_argument("dir")
    s.add_argument("first", type=int)
    s.add_argument("last", type=int)
    a = ap.parse_args()
    return check(a.dir, a.scenario) if a.cmd == "check" else study(a.dir, a.first, a.last)


if __name__ == "__main__":
    sys.exit(main())
