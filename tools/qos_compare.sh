#!/usr/bin/env bash
# Which QoS for the real-time pose topic under a lossy, delayed wire? The circle column (30 s at
# 1 x real time, RMS from 20 s, delay compensation on) over DDS with the transport model at
# DELAY ms and LOSS on every robot-to-robot link, with the pose profile as shipped (best effort,
# keep last 1) and with variants made from deploy/qos/loopback.xml: reliable keep last 1,
# reliable keep all (heartbeat 20 ms both). Writes OUT/qos-compare.csv and prints the mean
# formation RMS and the measured pose latency and loss per variant.
#   tools/qos_compare.sh OUT_DIR [SEEDS] [DELAY_MS] [LOSS]      (default 2, 100, 0.2)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:?usage: qos_compare.sh OUT_DIR [SEEDS] [DELAY_MS] [LOSS]}
seeds=${2:-2} delay=${3:-100} loss=${4:-0.2}
echelon=${ECHELON:-$root/build/services/echelon}
mkdir -p "$out"
# The profile variants: only echelon.pose.realtime changes.
/usr/bin/python3 - "$root/deploy/qos/loopback.xml" "$out" <<'PY'
import re, sys
xml, out = sys.argv[1], sys.argv[2]
s = open(xml).read()
def variant(name, reliability, history):
    def fix(m):
        block = m.group(0)
        block = re.sub(r"<reliability><kind>BEST_EFFORT</kind></reliability>",
                       "<reliability><kind>%s</kind></reliability>" % reliability, block)
        block = re.sub(r"<historyQos><kind>KEEP_LAST</kind><depth>\d+</depth></historyQos>", history, block)
        if reliability == "RELIABLE" and "<data_writer" in block:
            block = block.replace("</qos>", "</qos>\n      <times><heartbeatPeriod><nanosec>20000000</nanosec></heartbeatPeriod></times>", 1)
        return block
    v = re.sub(r'<data_(writer|reader) profile_name="echelon\.pose\.realtime">.*?</data_(writer|reader)>', fix, s, flags=re.S)
    open("%s/%s.xml" % (out, name), "w").write(v)
variant("reliable-keep-last-1", "RELIABLE", "<historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>")
variant("reliable-keep-all", "RELIABLE", "<historyQos><kind>KEEP_ALL</kind></historyQos>")
PY
cp "$root/deploy/qos/loopback.xml" "$out/best-effort-keep-last-1.xml"
/usr/bin/python3 "$root/tools/transport_scenario.py" "$root" "$delay" "$loss" > "$out/scenario.yaml"
echo "qos,seed,rms_m,median_latency_ms,p99_latency_ms,loss" > "$out/qos-compare.csv"
for seed in $(seq 1 "$seeds"); do
  for q in best-effort-keep-last-1 reliable-keep-last-1 reliable-keep-all; do
    "$root/scripts/netns-run" "$echelon" --log-level warn run "$out/scenario.yaml" \
      --out "$out/$q-$seed" --seed "$seed" --qos "$out/$q.xml"
    /usr/bin/python3 - "$out/$q-$seed/metrics.json" "$q" "$seed" >> "$out/qos-compare.csv" <<'PY'
import json, math, statistics, sys
m = json.load(open(sys.argv[1]))
f = [r["rms_error_after_window_m"] for r in m["robots"] if r["role"] == "follower"]
links = m.get("links", [])
print("%s,%s,%.6g,%.4g,%.4g,%.4g" % (sys.argv[2], sys.argv[3], math.sqrt(sum(x * x for x in f) / len(f)),
      statistics.median(l["median_latency_ms"] for l in links), max(l["p99_latency_ms"] for l in links),
      statistics.mean(l["loss"] for l in links)))
PY
  done
done
/usr/bin/python3 - "$out/qos-compare.csv" <<'PY'
import csv, sys
from collections import defaultdict
v = defaultdict(list)
for r in csv.DictReader(open(sys.argv[1])):
    v[r["qos"]].append(r)
for q, rs in v.items():
    mean = lambda k: sum(float(r[k]) for r in rs) / len(rs)
    print("%-24s RMS %.4f m, pose latency median %.1f ms (worst p99 %.1f ms), loss as received %.3f (%d seeds)" % (
        q, mean("rms_m"), mean("median_latency_ms"), max(float(r["p99_latency_ms"]) for r in rs), mean("loss"), len(rs)))
PY
