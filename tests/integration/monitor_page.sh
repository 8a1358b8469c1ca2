#!/usr/bin/env bash
# echelon monitor in a real browser (Debian's headless Chromium, driven by
# tests/monitor/drive_page.mjs): the monitor starts first and waits, a real-time run of the
# runtime switch joins its domain; the page shows the four robots moving, at least 10 updates a
# second; a wedge chosen and clicked on the page is accepted by the manager and comes in force,
# and the followers re-form (every follower within 0.1 m of its wedge slot in the last 6 s of the
# run); a link change clicked on the page is answered by robot 2; bad requests get their
# reasons; another site's requests are refused. Then the finished run replays with a time
# slider. Screenshots in OUT.
set -euo pipefail
echelon=$1 root=$2 out=$3 domain=$4
rm -rf "$out" && mkdir -p "$out"
if [ ! -d "$root/tests/monitor/node_modules/puppeteer-core" ]; then
  echo "tests/monitor/node_modules is missing: scripts/setup.sh test installs it (npm ci --prefix tests/monitor)"; exit 1
fi
command -v chromium > /dev/null || { echo "no chromium: scripts/setup.sh test installs it"; exit 1; }
# In real time at 1 x: the page has 40 s of run to act in.
sed -E 's/realtime_factor: [0-9.]+/realtime_factor: 1/' "$root/tests/data/switch-realtime.yaml" |
  sed "s|\.\./\.\./|$root/|g" > "$out/switch.yaml"
ECHELON=$echelon ROOT=$root OUT=$out DOMAIN=$domain "$root/scripts/netns-run" bash -c '
  set -euo pipefail
  source "$ROOT/tests/integration/fleet.sh"
  "$ECHELON" monitor --domain "$DOMAIN" --listen 127.0.0.1:0 --scenario "$OUT/switch.yaml" \
    > "$OUT/monitor.out" 2> "$OUT/monitor.log" &
  monitor=$!
  trap "kill $monitor 2> /dev/null || true" EXIT
  wait_for_line "http://" "$OUT/monitor.out"
  url=$(grep -o "http://[^ ]*" "$OUT/monitor.out")
  "$ECHELON" run "$OUT/switch.yaml" --out "$OUT/run" --domain "$DOMAIN" 2> "$OUT/run.log" &
  run=$!
  node "$ROOT/tests/monitor/drive_page.mjs" live "$url" "$OUT" 4 | tee "$OUT/live.json"
  # Another site cannot drive it: a Host that is not loopback (DNS rebinding) is answered 403,
  # and so is a control request whose page is of another origin.
  python3 - "$url" <<PY
import http.client, json, sys, urllib.parse
u = urllib.parse.urlparse(sys.argv[1])
def ask(method, path, headers, body=None):
    c = http.client.HTTPConnection(u.hostname, u.port, timeout=10)
    c.request(method, path, body=body, headers=headers)
    r = c.getresponse()
    return r.status, r.read().decode()
rebound = ask("GET", "/api/info", {"Host": "rebound.example:%d" % u.port})
other = ask("POST", "/api/formation", {"Content-Type": "application/json", "Origin": "http://other.example"},
            json.dumps({"shape": "column"}))
print("rebound host:", rebound, "other origin:", other)
assert rebound[0] == 403 and "rebound.example" in rebound[1], rebound
assert other[0] == 403 and "other.example" in other[1], other
# A page of another site cannot read the API or hold event streams open (<img src=/api/events>),
# and no more than 4 pages hold a stream (each holds one of the workers of the server).
cross = ask("GET", "/api/events", {"Sec-Fetch-Site": "cross-site"})
assert cross[0] == 403 and "cross-site" in cross[1], cross
streams = []
for _ in range(4):
    c = http.client.HTTPConnection(u.hostname, u.port, timeout=10)
    c.request("GET", "/api/events")
    r = c.getresponse()
    assert r.status == 200, r.status
    streams.append((c, r))
fifth = ask("GET", "/api/events", {})
assert fifth[0] == 503 and "pages are open" in fifth[1], fifth
for c, r in streams:
    c.close()
print("cross-site events:", cross[0], "a fifth page:", fifth[0])
PY
  wait $run
  kill -INT $monitor; rc=0; wait $monitor || rc=$?
  [ $rc = 130 ] || { echo "the monitor exited $rc on SIGINT"; exit 1; }
  # The finished run, replayed.
  "$ECHELON" monitor --replay "$OUT/run" --listen 127.0.0.1:0 > "$OUT/replay.out" 2> "$OUT/replay.log" &
  monitor=$!
  wait_for_line "http://" "$OUT/replay.out"
  node "$ROOT/tests/monitor/drive_page.mjs" replay "$(grep -o "http://[^ ]*" "$OUT/replay.out")" "$OUT" |
    tee "$OUT/replay.json"
  kill -INT $monitor; wait $monitor || true
'
grep -q "planned transition into .wedge." "$out/run.log"
python3 - "$out/run/trajectory.csv" "$out/live.json" <<'PY'
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
end = max(float(r["t"]) for r in rows)
worst = {}
for r in rows:
    if r["robot"] != "0" and float(r["t"]) >= end - 6:
        worst[r["robot"]] = max(worst.get(r["robot"], 0.0), float(r["error"]))
live = json.load(open(sys.argv[2]))
print("page: %.1f updates/s; followers' worst error in the last 6 s: %s" % (live["updates_per_s"], worst))
assert len(worst) == 3 and all(e < 0.1 for e in worst.values()), worst
PY
test -s "$out/monitor-live.png" && test -s "$out/monitor-replay.png"
