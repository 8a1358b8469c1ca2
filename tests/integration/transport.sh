#!/usr/bin/env bash
# The transport model end to end (network.model: transport): every robot's participant holds
# its peers' RTPS datagrams 50 ms and drops 20 % of them, in the middleware (a ChainingTransport
# over UDP). What the robots measure from the samples' stamps and sequence numbers must match
# what was configured: on every robot-to-robot link, median one-way latency within 5 ms of
# 50 ms (loopback and the listener add well under a millisecond here; the timer thread wakes
# late by a little), loss within 0.07 of 0.2 (about 800 samples a link: 4.4 standard
# deviations). The run must also end cleanly: every process exits 0 (teardown with datagrams
# still held).
set -uo pipefail
echelon=$1 root=$2 out=$3 domain=$4
rm -rf "$out" && mkdir -p "$out"
. "$(dirname "$0")/run_or_explain.sh"
run_or_explain "$out/run.log" "$root/tests/data/transport-circle.yaml" --out "$out/run" --domain "$domain"
python3 - "$out/run/metrics.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
links = m.get("links", [])
robots = {r["robot"] for r in m["robots"]}
assert len(links) == len(robots) * (len(robots) - 1), "expected every robot-to-robot link: %s" % links
bad = []
for l in links:
    print("%d -> %d: %s, configured %.0f ms / %.2f, measured median %.2f ms, p99 %.2f ms, loss %.3f (%d of %d)" % (
        l["from"], l["to"], l["model"], l["configured_delay_ms"], l["configured_loss"],
        l["median_latency_ms"], l["p99_latency_ms"], l["loss"], l["received"], l["expected"]))
    if l["model"] != "transport" or abs(l["median_latency_ms"] - 50.0) > 5.0 or abs(l["loss"] - 0.2) > 0.07:
        bad.append(l)
if bad:
    sys.exit("FAILED: measured differs from configured: %s" % bad)
PY
