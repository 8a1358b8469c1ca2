#!/usr/bin/env bash
# Does the sim-time link model predict the wire? The circle column (30 s at 1 x, RMS from 20 s)
# swept twice over the same cells and seeds with compensation: `echelon sweep --model sim` (in
# process, the sim-time link model) and `echelon sweep --model transport` (each cell over DDS
# in real time, the robots' participants delaying and dropping their peers' RTPS datagrams).
# Same seeds, same starts. Writes OUT/sim/ and OUT/transport/ (sweep.csv each) and prints the
# mean formation RMS per cell and model, and what the robots measured on the wire.
#   tools/sim_vs_transport.sh OUT_DIR [SEEDS] [DELAYS_MS] [LOSSES]
#   (defaults 1-3, 50,100 and 0.1,0.2; each transport cell takes about 32 s of wall time)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:?usage: sim_vs_transport.sh OUT_DIR [SEEDS] [DELAYS_MS] [LOSSES]}
seeds=${2:-1-3} delays=${3:-50,100} losses=${4:-0.1,0.2}
echelon=${ECHELON:-$root/build/services/echelon}
mkdir -p "$out"
# The scenario's own link is replaced by each cell's.
/usr/bin/python3 "$root/tools/transport_scenario.py" "$root" 0 0 > "$out/scenario.yaml"
grid=(--delay-ms "$delays" --loss "$losses" --seeds "$seeds" --compensation on --no-plots)
"$echelon" --log-level warn sweep "$out/scenario.yaml" --model sim --out "$out/sim" "${grid[@]}"
"$root/scripts/netns-run" "$echelon" --log-level warn sweep "$out/scenario.yaml" --model transport \
  --out "$out/transport" "${grid[@]}"
/usr/bin/python3 - "$out" <<'PY'
import csv, os, sys
from collections import defaultdict
out = sys.argv[1]
def cells(model):
    c = defaultdict(list)
    for r in csv.DictReader(open(os.path.join(out, model, "sweep.csv"))):
        c[(float(r["delay_ms"]), float(r["loss"]))].append(r)
    return c
sim, wire = cells("sim"), cells("transport")
mean = lambda rs, k: sum(float(r[k]) for r in rs) / len(rs)
for key in sorted(sim):
    s, t = mean(sim[key], "formation_rms_after_m"), mean(wire[key], "formation_rms_after_m")
    print("%g ms / %g loss, %d seeds: transport %.4f m, sim %.4f m, transport / sim = %.2f "
          "(the wire measured %.1f ms, %.1f %% lost)" % (key[0], key[1], len(sim[key]), t, s, t / s,
          mean(wire[key], "measured_latency_ms"), 100 * mean(wire[key], "measured_loss")))
PY
