#!/usr/bin/env bash
# A scenario in containers (echelon deploy compose, docker-compose v1 against a Docker engine
# this test starts inside its private network namespace and stops at the end; the image from
# deploy/image/build.sh).
#   containers.sh ECHELON ROOT OUT DOMAIN IMAGE_TAR lockstep|realtime
#  lockstep: the short circle, one container per service, on the host's network and IPC
#    (loopback and shared memory) and on a network of their own (an address each, UDP only,
#    discovery through a discovery server container; and the same with DDS Security, each
#    container holding its own identity only), gives the plain multi-process run's
#    trajectory.csv byte for byte.
#  realtime: the line-to-wedge switch at 2x on the host network; `docker-compose stop` of robot
#    3's container 4 s after the first tick: the simulator takes it for lost and the supervisor re-plans without
#    it, the run goes to its end, and followers 1 and 2 hold the formation.
set -euo pipefail
echelon=$1 root=$2 out=$3 domain=$4 image=$5 mode=$6
rm -rf "$out" && mkdir -p "$out"
[ -f "$image" ] || { echo "no image $image: deploy/image/build.sh $echelon $(dirname "$image") (scripts/setup.sh test does)"; exit 1; }
[ "$(cat "${image%.tar}.binary.sha256" 2>/dev/null)" = "$(sha256sum < "$echelon" | cut -d" " -f1)" ] ||
  { echo "the image holds another echelon than $echelon: deploy/image/build.sh $echelon $(dirname "$image")"; exit 1; }
ECHELON=$echelon ROOT=$root OUT=$out DOMAIN=$domain IMAGE=$image MODE=$mode "$root/scripts/netns-run" bash -c '
  set -euo pipefail
  source "$ROOT/scripts/engine.sh"
  source "$ROOT/tests/integration/fleet.sh"
  start_engine "$OUT" "$IMAGE" echelon:test
  trap "cd \"$OUT\"; stop_engine" EXIT
  compose() { docker-compose --ansi never -f "$1/docker-compose.yml" -p "$(basename "$1")" "${@:2}"; }
  up() {  # up FOLDER: the run, to its end; prints the start-up time (up to the first tick)
    local begin=$(date +%s.%N)
    compose "$1" up -d 2> "$1.up.log" || { cat "$1.up.log"; return 1; }
    local sim=$(compose "$1" ps -q sim)
    for _ in $(seq 600); do /usr/bin/docker logs "$sim" 2>&1 | grep -q "robots up" && break; sleep 0.1; done
    echo "$(basename "$1"): first tick $(python3 -c "import time; print(round(time.time() - $begin, 2))") s after docker-compose up"
    /usr/bin/docker wait "$(compose "$1" ps -q recorder)" "$sim" > "$1.status"
    compose "$1" logs --no-color > "$1.log" 2>&1
    [ "$(sort -u "$1.status")" = 0 ] || { echo "recorder or simulator failed: $(cat "$1.status")"; tail -30 "$1.log"; return 1; }
    compose "$1" down > /dev/null 2>&1
  }
  if [ "$MODE" = lockstep ]; then
    "$ECHELON" --log-level warn deploy compose "$ROOT/tests/data/short-circle.yaml" --out "$OUT/host" \
      --image echelon:test --domain "$DOMAIN"
    "$ECHELON" --log-level warn deploy compose "$ROOT/tests/data/short-circle.yaml" --out "$OUT/bridge" \
      --image echelon:test --domain "$DOMAIN" --network bridge --discovery server
    "$ROOT/deploy/security/make-pki.sh" "$OUT/pki" 0 1 2 3 > /dev/null
    "$ECHELON" --log-level warn deploy compose "$ROOT/tests/data/short-circle.yaml" --out "$OUT/secure" \
      --image echelon:test --domain "$DOMAIN" --network bridge --security "$OUT/pki"
    up "$OUT/host"
    up "$OUT/bridge"
    up "$OUT/secure"
    "$ECHELON" --log-level warn run "$OUT/host/scenario.yaml" --out "$OUT/plain" --domain "$DOMAIN"
    cmp "$OUT/host/results/trajectory.csv" "$OUT/plain/trajectory.csv"
    cmp "$OUT/bridge/results/trajectory.csv" "$OUT/plain/trajectory.csv"
    cmp "$OUT/secure/results/trajectory.csv" "$OUT/plain/trajectory.csv"
    echo "containers (host network; own network with a discovery server; own network with DDS Security) = processes: $(wc -l < "$OUT/plain/trajectory.csv") lines"
    # A secure container holds its own key and no other: robot 2 mounts robot_2 alone.
    grep -q "pki/robot_2:/echelon/security/robot_2:ro" "$OUT/secure/docker-compose.yml"
    [ "$(grep -c "/security/robot_2:ro" "$OUT/secure/docker-compose.yml")" = 1 ]
    if grep unauthorized "$OUT/secure.log"; then echo "a participant of the secure containers was refused"; exit 1; fi
    grep -q "ipc: host" "$OUT/host/docker-compose.yml"
    grep -q "ipv4_address: 10.78.0." "$OUT/bridge/docker-compose.yml"
  else
    "$ECHELON" --log-level warn run "$ROOT/tests/data/switch.yaml" --out "$OUT/resolved" --in-process
    sed -E "s/realtime_factor: [0-9.]+/realtime_factor: 2/" "$OUT/resolved/scenario.yaml" > "$OUT/switch-2x.yaml"
    "$ECHELON" --log-level warn deploy compose "$OUT/switch-2x.yaml" --out "$OUT/realtime" \
      --image echelon:test --domain "$DOMAIN"
    ( for _ in $(seq 600); do grep -q "first tick" "$OUT/up.txt" 2>/dev/null && break; sleep 0.1; done
      sleep 4; compose "$OUT/realtime" stop robot-3 > "$OUT/stop.log" 2>&1 ) &
    stopper=$!
    up "$OUT/realtime" | tee "$OUT/up.txt"
    wait $stopper  # (not every job: the engine is one)
  fi
'
[ "$mode" = realtime ] || exit 0
log=$out/realtime.log
grep -E "robot 3 (left|sent no torque)" "$log"
grep -E "robot 3 lost at t = " "$log"
grep -E "re-planned at t = .* followers 1, 2 " "$log"
python3 - "$out/realtime/results/trajectory.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
ticks = {int(r["tick"]) for r in rows}
assert max(ticks) == 2000, max(ticks)  # the run went to its end (40 s at 50 Hz)
dead = [r for r in rows if r["robot"] == "3" and r["status"] == "255"]
assert dead and float(dead[0]["t"]) < 30.0, "robot 3 never stopped answering"
others = [r for r in rows if r["robot"] in ("1", "2") and float(r["t"]) > 30.0]
assert all(r["status"] == "0" for r in others)
worst = max(float(r["error"]) for r in others)
print("robot 3's container stopped at t = %s s; robots 1 and 2 after 30 s: worst error %.3f m" % (dead[0]["t"], worst))
assert worst < 0.1, worst
PY
