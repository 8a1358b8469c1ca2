#!/usr/bin/env bash
# The issue's goals for the paper's experiments, over 20 seeds on the in-process runner (which
# a lockstep DDS run equals byte for byte).
#   experiment_goals.sh ECHELON ROOT OUT SCENARIO
# circle-column (Figs. 22-23): every follower within 0.10 m of its desired pose by 20 s and its
#   RMS error from 20 s below 0.05 m, in every seed (random starts within 3 m of the slots).
# circle-column-planned (the same with the approach from the random starts planned, beyond the
#   paper): the same goals, and no two outlines ever touch, the approach included (the paper's
#   pursuit touches in 6 seeds of 20). Some starts leave a plan only at a clearance below the
#   0.3 m safety distance (seeds 1-20: 0.238 m), so that distance is not asserted here.
# noisy-leader (Fig. 28, noise 5 cm / 0.02 rad / 0.05 m/s per tick): error and torques stay
#   bounded: RMS from 20 s below 0.30 m, largest error from 20 s below 0.80 m, torques within
#   the 5 N m actuator limit, never a braking tick (no invalid or stale command).
# noisy-leader-filtered (the same noise, received data through the followers' alpha-beta
#   filter): the filter must keep its gain: RMS from 20 s below 0.08 m (0.05 m reached).
# line-to-column (Fig. 27, planned transition): every follower within 0.10 m of its column slot
#   within 15 s of the switch at 20 s (settled by 35 s: the error never exceeds 0.10 m again),
#   and outlines at least the 0.3 m safety distance apart from the switch on.
# line-to-column-push (the same with robot 1 shoved for 2 s in mid-transition, beyond the
#   paper): the same goal, met by replanning when a follower strays from its path (without the
#   replan it settles 17.8 s after the switch).
set -euo pipefail
echelon=$1 root=$2 out=$3 scenario=$4
rm -rf "$out" && mkdir -p "$out"
for seed in $(seq 1 20); do
  "$echelon" --log-level warn run "$root/scenarios/$scenario.yaml" --out "$out/$seed" \
    --in-process --seed "$seed"
done
python3 - "$out" "$scenario" <<'PY'
import json, os, sys
out, scenario = sys.argv[1], sys.argv[2]
worst = {"settle": 0.0, "rms": 0.0, "max": 0.0, "torque": 0.0, "clearance": float("inf")}
for seed in range(1, 21):
    m = json.load(open(os.path.join(out, str(seed), "metrics.json")))
    worst["clearance"] = min(worst["clearance"], m["clearance"]["smallest_m"])
    for r in m["robots"]:
        if r["role"] != "follower":
            continue
        worst["settle"] = max(worst["settle"], r["settling_time_s"])
        worst["rms"] = max(worst["rms"], r["rms_error_after_window_m"])
        worst["max"] = max(worst["max"], r["max_error_after_window_m"])
        worst["torque"] = max(worst["torque"], r["max_torque_nm"])
        if scenario in ("circle-column", "circle-column-planned"):
            assert r["settling_time_s"] < 20.0, (seed, r)
            assert r["rms_error_after_window_m"] < 0.05, (seed, r)
        elif scenario == "noisy-leader":
            assert r["rms_error_after_window_m"] < 0.30, (seed, r)
            assert r["max_error_after_window_m"] < 0.80, (seed, r)
            assert r["max_torque_nm"] <= 5.0, (seed, r)
            assert r["braking_ticks"] == 0, (seed, r)
        elif scenario == "noisy-leader-filtered":
            assert r["rms_error_after_window_m"] < 0.08, (seed, r)
            assert r["max_torque_nm"] <= 5.0 and r["braking_ticks"] == 0, (seed, r)
        elif scenario in ("line-to-column", "line-to-column-push"):
            assert r["settling_time_s"] < 35.0, (seed, r)
            assert r["final_error_m"] < 0.1, (seed, r)
        else:
            sys.exit("no goals for " + scenario)
    if scenario == "circle-column-planned":
        assert m["contact"]["smallest_clearance_m"] > 0.0, (seed, m["contact"])
    if scenario in ("line-to-column", "line-to-column-push"):
        c = m["clearance"]
        assert c["from_s"] == 20.0 and c["safety_m"] == 0.3 and c["smallest_m"] > 0.3, (seed, c)
print("%s, 20 seeds: worst settling %.2f s, RMS after window %.4f m, max after window %.3f m, "
      "max torque %.2f N m, clearance %.3f m" % (scenario, worst["settle"], worst["rms"],
      worst["max"], worst["torque"], worst["clearance"]))
PY
