#!/usr/bin/env bash
# A run spread over three hosts (echelon run --hosts): network namespaces this test makes
# inside its private one (scripts/netns-hosts), joined by a bridge. Host a runs the simulator,
# the manager, the recorder (and the discovery server), host b robots 0-1, host c robots 2-3;
# every participant is on UDP over its host's address only, no shared memory.
#  hosts.sh ECHELON ROOT OUT DOMAIN lockstep|realtime
#  1. (lockstep) Lockstep across the hosts, discovering by initial peers, through a discovery
#     server, and by initial peers with DDS Security (echelon --security),
#     gives the single-host run's trajectory.csv byte for byte, and the data did cross the
#     hosts' links.
#  2. (realtime) Real time through the discovery server, which is SIGKILLed 2 s in: the launcher starts
#     it again (once the clients' lease of it has run out), an operator on host b that joins
#     after that finds the manager through the new server and switches the formation, and the
#     followers hold the new formation.
set -euo pipefail
echelon=$1 root=$2 out=$3 domain=$4 mode=$5
rm -rf "$out" && mkdir -p "$out"
# The real-time circle, 60 s (30 s of wall time): room for a switch after the server's restart
# and for the followers to settle on it.
"$echelon" --log-level warn run "$root/tests/data/realtime-circle.yaml" --out "$out/resolved" --in-process
sed "s/^duration_s: .*/duration_s: 60/" "$out/resolved/scenario.yaml" > "$out/realtime-circle.yaml"
ECHELON=$echelon ROOT=$root OUT=$out DOMAIN=$domain MODE=$mode "$root/scripts/netns-run" bash -c '
  set -euo pipefail
  source "$ROOT/tests/integration/fleet.sh"
  ns=echelon$$-   # named namespaces are seen machine-wide: a name of this run only
  trap "\"$ROOT/scripts/netns-hosts\" down \"$ns\" a b c" EXIT  # (set first: a partial up is undone too)
  "$ROOT/scripts/netns-hosts" up "$ns" a b c
  hosts() {  # hosts DISCOVERY SERVICES-OF-A [MORE-OF-B]
    printf "discovery: %s\nhosts:\n" "$1"
    printf "  a: {address: 10.77.0.1, services: [%s], exec: [ip, netns, exec, %sa]}\n" "$2" "$ns"
    printf "  b: {address: 10.77.0.2, robots: [0, 1], %sexec: [ip, netns, exec, %sb]}\n" "${3:-}" "$ns"
    printf "  c: {address: 10.77.0.3, robots: [2, 3], exec: [ip, netns, exec, %sc]}\n" "$ns"
  }
  hosts peers "sim, manager, recorder" > "$OUT/peers.yaml"
  # (With a server, host b runs its two robots as agents of one process.)
  hosts server "sim, manager, recorder, discovery_server" "robots_per_process: 2, " > "$OUT/server.yaml"
  rx() { ip -n "$ns$1" -s -j link show eth0 | python3 -c "import json,sys; print(json.load(sys.stdin)[0][\"stats64\"][\"rx\"][\"bytes\"])"; }

  if [ "$MODE" = lockstep ]; then
  b0=$(rx b)
  "$ECHELON" --log-level warn run "$ROOT/tests/data/short-circle.yaml" --hosts "$OUT/peers.yaml" \
    --out "$OUT/peers" --domain "$DOMAIN"
  b1=$(rx b)
  "$ECHELON" --log-level info run "$ROOT/tests/data/short-circle.yaml" --hosts "$OUT/server.yaml" \
    --out "$OUT/server" --domain "$DOMAIN" 2> "$OUT/server.log"
  grep -q "robots 0,1 on host b" "$OUT/server.log" || { echo "host b did not run its robots in one process"; exit 1; }
  "$ROOT/deploy/security/make-pki.sh" "$OUT/pki" 0 1 2 3 > /dev/null
  "$ECHELON" --log-level warn --security "$OUT/pki" run "$ROOT/tests/data/short-circle.yaml" \
    --hosts "$OUT/peers.yaml" --out "$OUT/secure" --domain "$DOMAIN" 2> "$OUT/secure.log"
  if grep unauthorized "$OUT/secure.log"; then echo "a participant of the secure run was refused"; exit 1; fi
  "$ECHELON" --log-level warn run "$ROOT/tests/data/short-circle.yaml" --out "$OUT/single" --domain "$DOMAIN"
  cmp "$OUT/peers/trajectory.csv" "$OUT/single/trajectory.csv"
  cmp "$OUT/server/trajectory.csv" "$OUT/single/trajectory.csv"
  cmp "$OUT/secure/trajectory.csv" "$OUT/single/trajectory.csv"
  echo "lockstep over three hosts (peers, server, peers with DDS Security) = one host: $(wc -l < "$OUT/single/trajectory.csv") lines"
  # 401 ticks of four robots: host b received the world of every tick and the poses of robots 2 and 3.
  echo "host b received $((b1 - b0)) bytes during the peers run"
  [ $((b1 - b0)) -gt 1000000 ] || { echo "too little crossed to host b"; exit 1; }
  grep -q "<address>10.77.0.2</address>" "$OUT/peers/hosts/b.xml"
  if grep -n "SHM\|127.0.0.1" "$OUT/peers/hosts/b.xml"; then echo "the profile of host b names loopback or shared memory"; exit 1; fi
  exit 0
  fi

  "$ECHELON" --log-level info run "$OUT/realtime-circle.yaml" --hosts "$OUT/server.yaml" \
    --out "$OUT/realtime" --domain "$DOMAIN" 2> "$OUT/realtime.log" &
  run=$!
  wait_for_line "x real time" "$OUT/realtime.log"
  sleep 2
  server=$(sed -n "s/.*discovery server on host a .*, pid \([0-9]*\)$/\1/p" "$OUT/realtime.log")
  kill -9 "$server"
  wait_for_line "the discovery server starts again" "$OUT/realtime.log"
  sleep 1
  ip netns exec "${ns}b" "$ECHELON" formation set line --domain "$DOMAIN" \
    --qos "$OUT/realtime/hosts/b.xml" | tee "$OUT/switch.txt"
  wait $run
  grep -q "accepted: formation .line. from t = " "$OUT/switch.txt"
'
[ "$mode" = realtime ] || exit 0
grep "the discovery server died" "$out/realtime.log"
python3 - "$out/realtime" "$out/realtime.log" <<'PY'
import csv, json, os, re, sys
d = sys.argv[1]
switch = float(re.search(r"formation 'line' from t = ([0-9.]+)", open(os.path.join(os.path.dirname(d), "switch.txt")).read()).group(1))
rows = list(csv.DictReader(open(os.path.join(d, "trajectory.csv"))))
print("switch to line at t = %.2f s, run to t = %.2f s" % (switch, max(float(r["t"]) for r in rows)))
worst = {}
for r in rows:
    if r["robot"] != "0" and float(r["t"]) >= 56.0:
        worst[r["robot"]] = max(worst.get(r["robot"], 0.0), float(r["error"]))
for robot, e in sorted(worst.items()):
    print("robot %s: worst error over the last 4 s %.3f m" % (robot, e))
assert worst and all(e < 0.1 for e in worst.values()), worst
m = json.load(open(os.path.join(d, "metrics.json")))
assert m["mode"] == "dds-realtime", m["mode"]
PY
