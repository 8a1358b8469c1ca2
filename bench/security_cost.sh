#!/usr/bin/env bash
# What DDS Security costs (docs/benchmarks.md): grid fleets of 4 and 16 robots in lockstep
# (bench/grid_scenario.sh), in three modes alternated in one invocation inside a private
# network namespace: plain (the default profile: shared memory for data), udp (the same profile
# without shared memory: what a secure run uses, docs/security.md) and secure (--security, a PKI
# made here with deploy/security/). Per mode, medians over the
# rounds: the control tick, the run's wall time, the start-up (from the launcher's first line
# to the simulator's "robots up": process start, discovery and, secure, every pair's
# authentication handshake), and the peak memory and CPU time (user + system) of a robot process
# (the median robot's) and of the simulator, the manager and the recorder.
#   bench/security_cost.sh [ROUNDS (default 3)] [BUILD_DIR (default build)] [ROBOTS... (4 16)]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
rounds=${1:-3}; shift || true
build=$(cd "${1:-$root/build}" && pwd); shift || true
sizes=${*:-4 16}
if [ "${ECHELON_IN_NETNS:-}" != 1 ]; then exec "$root/scripts/netns-run" "$0" "$rounds" "$build" $sizes; fi
echelon=$build/services/echelon
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
domain=92
python3 - "$root/deploy/qos/loopback.xml" "$work/udp-only.xml" <<'PY'
import sys
xml = open(sys.argv[1]).read()
shm = "          <transport_id>echelon_shm</transport_id>\n"
assert shm in xml
open(sys.argv[2], "w").write(xml.replace(shm, ""))
PY
for n in $sizes; do
  scenario=$("$root/bench/grid_scenario.sh" "$n" "$work")
  "$root/deploy/security/make-pki.sh" "$work/pki-$n" $(seq 0 $((n - 1))) > /dev/null
  for r in $(seq "$rounds"); do
    for mode in plain udp secure; do
      security=() qos=()
      [ $mode = secure ] && security=(--security "$work/pki-$n")
      [ $mode = udp ] && qos=(--qos "$work/udp-only.xml")
      "$echelon" "${security[@]}" run "$scenario" --out "$work/run" --domain $domain "${qos[@]}" > "$work/log" 2>&1
      python3 - "$work/log" "$n" "$mode" >> "$work/figures" <<'PY'
import re, sys
from datetime import datetime
log, n, mode = sys.argv[1:4]
text = open(log).read()
stamp = lambda line: datetime.strptime(re.search(r"\[(\d\d:\d\d:\d\d\.\d+)\]", line).group(1), "%H:%M:%S.%f")
lines = text.splitlines()
first = next(l for l in lines if "over DDS on domain" in l)
up = next(l for l in lines if "robots up" in l)
tick = re.search(r"control loop over DDS.*median ([0-9.]+) us", text).group(1)
wall = re.search(r"done: .* in ([0-9.]+) s", text).group(1)
rss = sorted(float(x) for x in re.findall(r"robot \d+: peak resident memory ([0-9.]+) MB", text))
cpu = sorted(float(x) for x in re.findall(r"robot \d+: peak resident memory [0-9.]+ MB, CPU ([0-9.]+) s", text))
# The services' own: memory and CPU of the simulator, the manager and the recorder.
svc = []
for who in ("simulator", "manager", "recorder"):
    mem, sec = re.search(who + r": peak resident memory ([0-9.]+) MB, CPU ([0-9.]+) s", text).groups()
    svc += [mem, sec]
print(n, mode, tick, wall, (stamp(up) - stamp(first)).total_seconds(), rss[len(rss) // 2], cpu[len(cpu) // 2], *svc)
PY
    done
  done
done
python3 - "$work/figures" <<'PY'
import statistics, sys
rows = [l.split() for l in open(sys.argv[1])]
for n in sorted({int(r[0]) for r in rows}):
    got = {}
    for mode in ("plain", "udp", "secure"):
        rs = [r for r in rows if int(r[0]) == n and r[1] == mode]
        got[mode] = [statistics.median(float(r[i]) for r in rs) for i in range(2, 13)]
        tick, wall, start, rss, cpu, sim_mb, sim_s, man_mb, man_s, rec_mb, rec_s = got[mode]
        print("%2d robots %-6s tick %7.0f us   wall %6.2f s   start-up %5.2f s   robot %5.1f MB, CPU %5.2f s   "
              "simulator %5.1f MB, %5.2f s   manager %5.1f MB, %5.2f s   recorder %5.1f MB, %5.2f s   (%d runs)" %
              (n, mode, tick, wall, start, rss, cpu, sim_mb, sim_s, man_mb, man_s, rec_mb, rec_s, len(rs)))
    for base in ("plain", "udp"):
        p, s = got[base], got["secure"]
        print("%2d robots secure/%s: tick x%.2f, wall x%.2f, start-up %+.2f s, robot memory %+.1f MB, robot CPU x%.2f" %
              (n, base, s[0] / p[0], s[1] / p[1], s[2] - p[2], s[3] - p[3], s[4] / p[4]))
PY
