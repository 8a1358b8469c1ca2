#!/usr/bin/env bash
# Discovery: the time until every participant of a fleet has matched every pose endpoint, and
# the datagrams and bytes sent meanwhile, for 4, 16, 32 and 64 robot-like participants (one
# process each, bench/bench_discovery.cpp): simple discovery with initial peers (what the host
# profiles use where there is no multicast), simple discovery over multicast (a LAN), and a Fast
# DDS discovery server; each run in a fresh private network namespace, UDP on loopback only
# (its MULTICAST flag set for the multicast mode).
#   bench/discovery.sh REPEATS BUILD_DIR OUT_DIR [SIZES...]
# prints a markdown table of medians over REPEATS and writes OUT_DIR/discovery.csv and
# OUT_DIR/discovery.png.
set -euo pipefail
repeats=${1:-3} build=${2:-build} out=${3:-/tmp/discovery}
shift 3 || true
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(4 16 32 64)
root=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out"
echo "participants,mode,repeat,all_matched_ms,median_matched_ms,datagrams,bytes" > "$out/discovery.csv"
for n in "${sizes[@]}"; do
  for mode in simple multicast server; do
    for r in $(seq "$repeats"); do
      # (loopback's MULTICAST flag for the multicast mode only: with it, initial peers announce
      # to the group as well, and 64 such participants did not finish in 3 minutes)
      flag=off; [ "$mode" = multicast ] && flag=on
      line=$("$root/scripts/netns-run" sh -c 'ip link set lo multicast "$0" && exec "$@"' "$flag" \
        "$build/bench/bench_discovery" "$root/deploy/qos/loopback.xml" 91 "$n" "$mode" "$out/profiles-$mode")
      set -- $line
      echo "$1,$2,$r,$3,$4,$5,$6" >> "$out/discovery.csv"
    done
  done
done
/usr/bin/python3 - "$out" <<'PY'
import csv, os, statistics, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
out = sys.argv[1]
rows = list(csv.DictReader(open(os.path.join(out, "discovery.csv"))))
sizes = sorted({int(r["participants"]) for r in rows})
med = lambda n, m, k: statistics.median(float(r[k]) for r in rows if int(r["participants"]) == n and r["mode"] == m)
modes = ("simple", "multicast", "server")
print("| participants | discovery | every one matched everyone (ms) | the median one (ms) | datagrams sent | MB sent |")
print("| --- | --- | --- | --- | --- | --- |")
for n in sizes:
    for m in modes:
        print("| %d | %s | %.0f | %.0f | %.0f | %.2f |" % (
            n, {"simple": "initial peers", "multicast": "multicast", "server": "discovery server"}[m],
            med(n, m, "all_matched_ms"), med(n, m, "median_matched_ms"), med(n, m, "datagrams"),
            med(n, m, "bytes") / 1e6))
fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
for m, style, label in (("simple", "o-", "initial peers"), ("multicast", "^-", "multicast"), ("server", "s-", "discovery server")):
    a.plot(sizes, [med(n, m, "all_matched_ms") / 1000 for n in sizes], style, label=label)
    b.plot(sizes, [med(n, m, "bytes") / 1e6 for n in sizes], style, label=label)
b.set_yscale("log")
a.set_xlabel("participants"); a.set_ylabel("until every one matched everyone (s)"); a.legend(); a.grid(alpha=0.3)
b.set_xlabel("participants"); b.set_ylabel("sent until then (MB)"); b.legend(); b.grid(alpha=0.3)
fig.suptitle("Discovery of robot-like participants, one process each (medians of %d)" % (len(rows) // (len(modes) * len(sizes))))
fig.tight_layout()
fig.savefig(os.path.join(out, "discovery.png"), dpi=110)
PY
