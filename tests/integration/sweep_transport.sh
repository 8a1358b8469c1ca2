#!/usr/bin/env bash
# echelon sweep --model transport: two cells of the real-time circle column over DDS, each an
# `echelon run` on the impaired wire. Checks that every cell ran with what it says (its
# scenario, and the latency and loss the robots measured on their links), and that the sweep
# measured each cell from its recorded trajectory as the run's own metrics did.
set -euo pipefail
echelon=$1 root=$2 out=$3 domain=$4
rm -rf "$out" && mkdir -p "$out"
"$root/scripts/netns-run" "$echelon" --log-level info sweep "$root/tests/data/transport-circle.yaml" \
  --model transport --out "$out/sweep" --delay-ms 0,100 --loss 0.2 --seeds 5 --compensation on \
  --domain "$domain" --no-plots 2> "$out/progress.txt" || {
  echo "FAILED: the sweep exited $?"; tail -20 "$out/progress.txt"
  for l in "$out"/sweep/cells/*/log.txt; do echo "--- $l"; grep -E "warn|error" "$l" | tail -10; done
  exit 1
}
python3 - "$out/sweep" <<'PY'
import csv, json, math, os, sys
out = sys.argv[1]
rows = list(csv.DictReader(open(os.path.join(out, "sweep.csv"))))
assert len(rows) == 2, len(rows)  # two delays x one loss x one seed x compensation on
for r in rows:
    d = float(r["delay_ms"])
    cell = os.path.join(out, "cells", "d%g_l0.2_s5_c1" % d)
    run = open(os.path.join(cell, "scenario.yaml")).read()
    assert "model: transport" in run and "mode: realtime" in run, cell
    m = json.load(open(os.path.join(cell, "metrics.json")))
    assert m["mode"] == "dds-realtime", m["mode"]
    f = [x["rms_error_after_window_m"] for x in m["robots"] if x["role"] == "follower"]
    run_rms = math.sqrt(sum(x * x for x in f) / len(f))
    swept = float(r["formation_rms_after_m"])
    latency, loss = float(r["measured_latency_ms"]), float(r["measured_loss"])
    print("%g ms / 20 %%: formation RMS %.4f m (the run's own metrics: %.4f m); measured %.1f ms, "
          "%.1f %% lost" % (d, swept, run_rms, latency, 100 * loss))
    assert abs(swept - run_rms) <= 1e-6 * max(run_rms, 1e-9), (swept, run_rms)
    assert math.isfinite(swept) and swept < 0.2, swept
    assert d <= latency <= d + 25, (d, latency)   # the wire's delay plus the loopback's
    assert 0.12 <= loss <= 0.30, loss              # 20 % of the datagrams over ~15 s of poses
PY
