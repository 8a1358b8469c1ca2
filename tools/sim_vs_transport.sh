#!/usr/bin/env bash
# Does the sim-time link model predict the wire? The circle column (30 s, RMS from 20 s) in real
# time over DDS with the transport model (the robots' participants delay and drop their peers'
# RTPS datagrams), against the same resolved scenario (same starts) in process with the sim
# model, for a few delay/loss cells and seeds, with delay compensation. Writes
# OUT/sim-vs-transport.csv and prints the mean formation RMS per cell and model.
#   tools/sim_vs_transport.sh OUT_DIR [SEEDS]        (default 3; each run takes 30 s of wall time)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:?usage: sim_vs_transport.sh OUT_DIR [SEEDS]}
seeds=${2:-3}
echelon=${ECHELON:-$root/build/services/echelon}
mkdir -p "$out"
rms() {  # formation RMS after the window: the followers' RMS combined
  /usr/bin/python3 -c 'import json, math, sys
f = [r["rms_error_after_window_m"] for r in json.load(open(sys.argv[1]))["robots"] if r["role"] == "follower"]
print("%.6g" % math.sqrt(sum(x * x for x in f) / len(f)))' "$1"
}
echo "delay_ms,loss,seed,transport_rms_m,sim_rms_m" > "$out/sim-vs-transport.csv"
for cell in "50 0.1" "100 0.2"; do
  set -- $cell
  delay=$1 loss=$2
  for seed in $(seq 1 "$seeds"); do
    dir=$out/$delay-$loss-$seed
    mkdir -p "$dir"
    # The committed scenario, 30 s in real time at 1x, with the cell on the wire.
    /usr/bin/python3 "$root/tools/transport_scenario.py" "$root" "$delay" "$loss" > "$dir/scenario.yaml"
    "$root/scripts/netns-run" "$echelon" --log-level warn run "$dir/scenario.yaml" --out "$dir/transport" --seed "$seed"
    sed -e 's/model: transport/model: sim/' -e 's/mode: realtime/mode: lockstep/' \
      "$dir/transport/scenario.yaml" > "$dir/sim.yaml"
    "$echelon" --log-level warn run "$dir/sim.yaml" --out "$dir/sim" --in-process
    echo "$delay,$loss,$seed,$(rms "$dir/transport/metrics.json"),$(rms "$dir/sim/metrics.json")" >> "$out/sim-vs-transport.csv"
  done
done
/usr/bin/python3 - "$out/sim-vs-transport.csv" <<'PY'
import csv, sys
from collections import defaultdict
cells = defaultdict(list)
for r in csv.DictReader(open(sys.argv[1])):
    cells[(r["delay_ms"], r["loss"])].append((float(r["transport_rms_m"]), float(r["sim_rms_m"])))
for (d, p), v in cells.items():
    t = sum(x for x, _ in v) / len(v)
    s = sum(y for _, y in v) / len(v)
    print("%s ms / %s loss, %d seeds: transport %.4f m, sim %.4f m, transport / sim = %.2f" % (d, p, len(v), t, s, t / s))
PY
