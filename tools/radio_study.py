#!/usr/bin/python3
"""The ns-3 radio channel's experiments (network.model: ns3; issue 17), in process.

  tools/radio_study.py OUT [--seeds 401-403] [--part spread,crowd,cost] [--echelon PATH] [--jobs N]

spread  one follower kept D metres behind the leader, D from 5 to 70 m, on a straight path whose
        speed changes: where the control breaks down with distance, with and without delay
        compensation (and its stale-data brake), against a perfect network and against the
        fixed loss-and-delay model given each link's measured loss and mean delay.
crowd   4, 16 and 64 robots in a grid 2 m apart sharing one channel, each robot's pose on the
        air at 50, 25 or 10 Hz: the channel's offered load, delivery and delay, and the
        formation error, with the same fixed-model comparison.
cost    ns-3's wall time per simulated second for 4, 16 and 64 robots at 50 Hz (the run with
        the channel less the same run on a perfect network).

Writes OUT/radio.md (the tables docs/results.md embeds) and OUT/radio-spread.png,
OUT/radio-crowd.png. Every number is measured on the seeds given (default 401-403: no
parameter of the channel or the controllers was set on them).
"""
import argparse
import concurrent.futures
import json
import math
import os
import subprocess
import sys
import time

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PERIOD = 0.02
# One pose frame on the air at 6 Mbit/s (802.11a OFDM, 4 us symbols of 24 data bits): the
# 308-byte RTPS message in UDP (8), IPv4 (20), LLC/SNAP (8) and the MAC header and FCS (28),
# plus the 16-bit service field and 6 tail bits, after a 20 us preamble and header.
FRAME_BYTES = 308 + 8 + 20 + 8 + 28
AIRTIME_S = 20e-6 + math.ceil((16 + 8 * FRAME_BYTES + 6) / 24.0) * 4e-6


def seeds_of(text):
    a, _, b = text.partition("-")
    return list(range(int(a), int(b or a) + 1))


def base(name, duration, window, followers, speed, shapes_dir, shape):
    return {
        "name": name,
        "description": "radio study (tools/radio_study.py)",
        "duration_s": duration,
        "seed": 1,
        "timing": {"mode": "lockstep", "control_period_s": PERIOD, "physics_substeps": 20},
        "robot_model": os.path.join(ROOT, "config/robots/table1.yaml"),
        "controllers": os.path.join(ROOT, "config/controllers.yaml"),
        "formation": {"shapes_dir": shapes_dir, "initial": shape, "schedule": []},
        "leader": {"id": 0, "path": {"geometry": {"kind": "line", "length_m": 400}, "speed": speed}},
        "followers": followers,
        "metrics": {"window_start_s": window, "settling_threshold_m": 0.1},
    }


class Runner:
    def __init__(self, echelon, out):
        self.echelon, self.out = echelon, out

    def run(self, name, scenario, seed):
        """Runs a scenario in process; returns (metrics, wall seconds)."""
        d = os.path.join(self.out, "runs", name, str(seed))
        os.makedirs(d, exist_ok=True)
        f = os.path.join(d, "scenario.yaml")
        with open(f, "w") as fh:
            yaml.safe_dump(scenario, fh)
        started = time.monotonic()
        subprocess.run([self.echelon, "--log-level", "error", "run", f, "--out", os.path.join(d, "out"),
                        "--in-process", "--seed", str(seed)], check=True)
        wall = time.monotonic() - started
        with open(os.path.join(d, "out", "metrics.json")) as fh:
            return json.load(fh), wall


def follower_rms(m):
    return max(r["rms_error_after_window_m"] for r in m["robots"] if r["role"] == "follower")


def fixed_model(scenario, channel):
    """The same scenario on the sim model's fixed links: each link its measured loss and mean delay."""
    s = json.loads(json.dumps(scenario))
    comp = s["network"].get("compensation")
    links = []
    for l in channel["links"]:
        loss = 1.0 - l["delivery"] if l["delivery"] is not None else 1.0
        delay = l["mean_delay_ms"] or 0.0
        links.append({"from": str(l["from"]), "to": str(l["to"]), "loss": round(min(1.0, max(0.0, loss)), 6),
                      "delay_ms": round(delay, 3)})
    s["network"] = {"links": links}
    if comp:
        s["network"]["compensation"] = comp
    return s


def spread(runner, seeds, jobs, shapes_dir):
    distances = [5, 10, 20, 30, 40, 50, 60, 70, 80]
    speed = [[0, 0], [2, 0.5], [20, 0.5], [22, 1.0], [40, 1.0], [42, 0.3], [60, 0.3]]
    rows = []
    tasks = []
    for d in distances:
        with open(os.path.join(shapes_dir, "behind-%d.yaml" % d), "w") as fh:
            yaml.safe_dump({"name": "behind-%d" % d, "description": "one follower %d m behind" % d,
                            "slots": [{"reference": "leader", "distance_m": d, "angle_deg": 180}]}, fh)
        for comp in (False, True):
            s = base("spread-%d" % d, 60, 20, [{"id": 1, "controller": "fuzzy"}], speed, shapes_dir,
                     "behind-%d" % d)
            s["initial_poses"] = {"random": {"radius_m": 1.0, "min_separation_m": 0.5}}
            # Rayleigh fading: without it the edge of reception is a cliff (some 50 m here).
            s["network"] = {"model": "ns3", "radio": {"nakagami_m": 1.0}}
            if comp:
                s["network"]["compensation"] = {"max_age_s": 0.5}
            for seed in seeds:
                tasks.append((d, comp, seed, s))

    def one(task):
        d, comp, seed, s = task
        tag = "spread-%d-%s" % (d, "comp" if comp else "plain")
        radio, _ = runner.run(tag + "-ns3", s, seed)
        perfect = json.loads(json.dumps(s))
        perfect["network"] = {"compensation": s["network"]["compensation"]} if comp else {}
        ideal, _ = runner.run(tag + "-perfect", perfect, seed)
        fixed, _ = runner.run(tag + "-fixed", fixed_model(s, radio["channel"]), seed)
        ch = radio["channel"]
        delays = [l["mean_delay_ms"] for l in ch["links"] if l["mean_delay_ms"] is not None]
        brakes = sum(r["braking_ticks"] for r in radio["robots"] if r["role"] == "follower")
        return {"d": d, "comp": comp, "seed": seed, "delivery": ch["delivery"] or 0.0,
                "delay": max(delays) if delays else float("nan"), "rms_ns3": follower_rms(radio),
                "rms_perfect": follower_rms(ideal), "rms_fixed": follower_rms(fixed), "brakes": brakes}

    with concurrent.futures.ThreadPoolExecutor(jobs) as pool:
        rows = list(pool.map(one, tasks))
    return distances, rows


def grid_followers(n):
    """n - 1 followers in rows of up to 8 behind the leader, 2 m apart: (id, distance, angle)."""
    out = []
    cols = min(8, n - 1)
    for i in range(n - 1):
        row, col = i // cols + 1, i % cols
        dx, dy = -2.0 * row, 2.0 * (col - (cols - 1) / 2.0)
        out.append((i + 1, math.hypot(dx, dy), math.degrees(math.atan2(dy, dx)), dx, dy))
    return out


def write_grid(shapes_dir, n):
    with open(os.path.join(shapes_dir, "grid-%d.yaml" % n), "w") as fh:
        yaml.safe_dump({"name": "grid-%d" % n, "description": "%d robots 2 m apart" % n,
                        "slots": [{"reference": "leader", "distance_m": round(d, 9), "angle_deg": round(a, 9)}
                                  for _, d, a, _, _ in grid_followers(n)]}, fh)


def crowd(runner, seeds, jobs, shapes_dir):
    sizes, rates = [4, 16, 64], [50, 25, 10]
    tasks = []
    for n in sizes:
        slots = grid_followers(n)
        write_grid(shapes_dir, n)
        followers = [{"id": i, "controller": "fuzzy", "start": {"x_m": dx, "y_m": dy, "heading_deg": 0}}
                     for i, _, _, dx, dy in slots]
        for rate in rates:
            s = base("crowd-%d-%d" % (n, rate), 30, 10, followers, [[0, 0], [2, 0.5], [15, 0.5], [17, 1.0], [30, 1.0]],
                     shapes_dir, "grid-%d" % n)
            s["network"] = {"model": "ns3", "radio": {"pose_rate_hz": rate}, "compensation": {"max_age_s": 0.5}}
            for seed in seeds:
                tasks.append((n, rate, seed, s))

    def one(task):
        n, rate, seed, s = task
        tag = "crowd-%d-%d" % (n, rate)
        radio, _ = runner.run(tag + "-ns3", s, seed)
        # The fixed model sends every tick: only at the control rate is it the same traffic.
        fixed = runner.run(tag + "-fixed", fixed_model(s, radio["channel"]), seed)[0] if rate == 50 else None
        perfect = json.loads(json.dumps(s))
        perfect["network"] = {"compensation": {"max_age_s": 0.5}}
        ideal, _ = runner.run(tag + "-perfect", perfect, seed)
        ch = radio["channel"]
        delays = [l["mean_delay_ms"] for l in ch["links"] if l["mean_delay_ms"] is not None]
        return {"n": n, "rate": rate, "seed": seed, "load": n * rate * AIRTIME_S,
                "delivery": ch["delivery"] or 0.0,
                "delay": sum(delays) / len(delays) if delays else float("nan"),
                "delay_max": max((l["max_delay_ms"] or 0.0) for l in ch["links"]),
                "rms_ns3": follower_rms(radio), "rms_fixed": follower_rms(fixed) if fixed else float("nan"),
                "rms_perfect": follower_rms(ideal)}

    with concurrent.futures.ThreadPoolExecutor(jobs) as pool:
        rows = list(pool.map(one, tasks))
    return sizes, rates, rows


def cost(runner, shapes_dir):
    """ns-3's wall time per simulated second: one at a time, the median of 3."""
    out = []
    for n in (4, 16, 64):
        slots = grid_followers(n)
        write_grid(shapes_dir, n)
        followers = [{"id": i, "controller": "fuzzy", "start": {"x_m": dx, "y_m": dy, "heading_deg": 0}}
                     for i, _, _, dx, dy in slots]
        s = base("cost-%d" % n, 20, 10, followers, [[0, 0], [2, 0.5]], shapes_dir, "grid-%d" % n)
        perfect = json.loads(json.dumps(s))
        s["network"] = {"model": "ns3", "radio": {}}
        walls = {"ns3": [], "perfect": []}
        for rep in range(3):
            for kind, sc in (("ns3", s), ("perfect", perfect)):
                walls[kind].append(runner.run("cost-%d-%s-%d" % (n, kind, rep), sc, 1)[1])
        med = {k: sorted(v)[1] for k, v in walls.items()}
        out.append((n, med["ns3"] / 20.0, med["perfect"] / 20.0, (med["ns3"] - med["perfect"]) / 20.0))
    return out


def finish(fig, ax, xlabel, ylabels, path):
    """Labels both panels (the right one log-scaled, with its legend) and writes the figure."""
    for axis, ylabel in zip(ax, ylabels):
        axis.set_xlabel(xlabel)
        axis.set_ylabel(ylabel)
    ax[1].set_yscale("log")
    ax[1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def mean(xs):
    xs = [x for x in xs if x == x]
    return sum(xs) / len(xs) if xs else float("nan")


def f(x, digits=3):
    return "n/a" if x != x else ("%.*f" % (digits, x))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--seeds", default="401-403")
    ap.add_argument("--part", default="spread,crowd,cost")
    ap.add_argument("--echelon", default=os.path.join(ROOT, "build/services/echelon"))
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    a = ap.parse_args()
    seeds = seeds_of(a.seeds)
    parts = a.part.split(",")
    os.makedirs(a.out, exist_ok=True)
    shapes_dir = os.path.join(a.out, "shapes")
    os.makedirs(shapes_dir, exist_ok=True)
    # The controllers' own formations too (a scenario names one folder of shapes).
    for name in os.listdir(os.path.join(ROOT, "config/formations")):
        with open(os.path.join(ROOT, "config/formations", name)) as src, open(os.path.join(shapes_dir, name), "w") as dst:
            dst.write(src.read())
    runner = Runner(a.echelon, a.out)
    md = []
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if "spread" in parts:
        distances, rows = spread(runner, seeds, a.jobs, shapes_dir)
        md.append("One follower D metres behind the leader (802.11a, 6 Mbit/s, 16 dBm, log-distance "
                  "exponent 3, Rayleigh fading), seeds %s; the worst follower RMS after 20 s, mean over the seeds; "
                  "\"fixed\" is the sim model with each link's measured loss and mean delay:\n" % a.seeds)
        md.append("| D (m) | delivery | compensation | RMS, perfect network (m) | RMS, ns-3 (m) | RMS, fixed model (m) | braking ticks (of 3000) |")
        md.append("| --- | --- | --- | --- | --- | --- | --- |")
        for d in distances:
            for comp in (False, True):
                rs = [r for r in rows if r["d"] == d and r["comp"] == comp]
                md.append("| %d | %s | %s | %s | %s | %s | %s |" % (
                    d, f(mean([r["delivery"] for r in rs])), "on (0.5 s)" if comp else "off",
                    f(mean([r["rms_perfect"] for r in rs])), f(mean([r["rms_ns3"] for r in rs])),
                    f(mean([r["rms_fixed"] for r in rs])), f(mean([r["brakes"] for r in rs]), 0)))
        md.append("")
        fig, ax = plt.subplots(1, 2, figsize=(11, 4))
        for comp, style in ((False, "--"), (True, "-")):
            label = "compensation on" if comp else "compensation off"
            rs = lambda d: [r for r in rows if r["d"] == d and r["comp"] == comp]
            ax[1].plot(distances, [mean([r["rms_ns3"] for r in rs(d)]) for d in distances], "o" + style, label="ns-3, " + label)
            ax[1].plot(distances, [mean([r["rms_fixed"] for r in rs(d)]) for d in distances], "x" + style, label="fixed, " + label)
        ax[0].plot(distances, [mean([r["delivery"] for r in rows if r["d"] == d]) for d in distances], "o-")
        finish(fig, ax, "distance to the leader (m)", ("delivery ratio", "follower RMS error after 20 s (m)"),
               os.path.join(a.out, "radio-spread.png"))

    if "crowd" in parts:
        sizes, rates, rows = crowd(runner, seeds, a.jobs, shapes_dir)
        md.append("Robots in a grid 2 m apart sharing one channel, each pose on the air at the rate "
                  "given (the agents decide at 50 Hz; compensation 0.5 s), seeds %s, means over the "
                  "seeds; the offered load is robots x rate x %.0f us of air per frame; the fixed model "
                  "(every link its measured loss and mean delay) sends every tick, so it is run at 50 Hz "
                  "only:\n" % (a.seeds, AIRTIME_S * 1e6))
        md.append("| robots | pose rate (Hz) | offered load | delivery | mean delay (ms) | largest delay (ms) | RMS, perfect (m) | RMS, ns-3 (m) | RMS, fixed model (m) |")
        md.append("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
        for n in sizes:
            for rate in rates:
                rs = [r for r in rows if r["n"] == n and r["rate"] == rate]
                md.append("| %d | %d | %s | %s | %s | %s | %s | %s | %s |" % (
                    n, rate, f(rs[0]["load"], 2), f(mean([r["delivery"] for r in rs])),
                    f(mean([r["delay"] for r in rs]), 2), f(max(r["delay_max"] for r in rs), 1),
                    f(mean([r["rms_perfect"] for r in rs])), f(mean([r["rms_ns3"] for r in rs])),
                    f(mean([r["rms_fixed"] for r in rs]))))
        md.append("")
        fig, ax = plt.subplots(1, 2, figsize=(11, 4))
        for n in sizes:
            ax[0].plot(rates, [mean([r["delivery"] for r in rows if r["n"] == n and r["rate"] == q]) for q in rates], "o-", label="%d robots" % n)
            ax[1].plot(rates, [mean([r["rms_ns3"] for r in rows if r["n"] == n and r["rate"] == q]) for q in rates], "o-", label="%d robots, ns-3" % n)
            ax[1].plot([50], [mean([r["rms_fixed"] for r in rows if r["n"] == n and r["rate"] == 50])], "kx")
        ax[0].legend(fontsize=7)
        finish(fig, ax, "pose rate (Hz)", ("delivery ratio", "worst follower RMS after 10 s (m)"),
               os.path.join(a.out, "radio-crowd.png"))

    if "cost" in parts:
        md.append("ns-3's cost (in process, 50 Hz, every robot sending every tick; wall seconds per "
                  "simulated second, the median of 3 runs of 20 s on this machine):\n")
        md.append("| robots | with ns-3 | perfect network | ns-3's share |")
        md.append("| --- | --- | --- | --- |")
        for n, with_ns3, perfect, share in cost(runner, shapes_dir):
            md.append("| %d | %s | %s | %s |" % (n, f(with_ns3), f(perfect), f(share)))
        md.append("")

    with open(os.path.join(a.out, "radio.md"), "w") as fh:
        fh.write("\n".join(md))
    print("\n".join(md))


if __name__ == "__main__":
    sys.exit(main())
