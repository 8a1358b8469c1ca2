#!/usr/bin/env bash
# How the recorder ends a real-time recording (tests/tools/scripted_sim.cpp stands in for the
# simulator and writes the world of ticks 0-196 of 200, standing robots, then goes):
#   - having said that it ran to the end: the run is finished, and the 4 ticks it never
#     received are counted as dropped on the way (best effort under load: the last world
#     samples of a real-time run, which once made a finished run "simulator lost");
#   - without a word, as a simulator that died: after --sim-grace the run is "simulator lost".
set -euo pipefail
echelon=$1 root=$2 out=$3 domain=$4 sim=$5
rm -rf "$out" && mkdir -p "$out"
# 4 s at 50 Hz: ticks 0-200.
sed -e "s|\.\./\.\./|$root/|g" -e "s|^duration_s: .*|duration_s: 4|" "$root/tests/data/realtime-circle.yaml" > "$out/rt.yaml"
ECHELON=$echelon OUT=$out DOMAIN=$domain SIM=$sim "$root/scripts/netns-run" bash -c '
  set -euo pipefail
  for how in finished silent; do
    "$ECHELON" manager --scenario "$OUT/rt.yaml" --domain "$DOMAIN" --sim-grace 2 2> "$OUT/$how-manager.log" &
    manager=$!
    rc=0
    "$ECHELON" record --scenario "$OUT/rt.yaml" --domain "$DOMAIN" --sim-grace 2 --out "$OUT/$how" 2> "$OUT/$how-recorder.log" &
    recorder=$!
    "$SIM" "$OUT/rt.yaml" "$DOMAIN" 196 "$how"
    wait $recorder || rc=$?
    echo "recorder: exit $rc" >> "$OUT/$how-recorder.log"
    wait $manager || true
  done
'
grep -h "dropped on the way\|went away\|exit" "$out/finished-recorder.log" "$out/silent-recorder.log"
python3 - "$out" <<'PY'
import csv, json, sys
out = sys.argv[1]
for how, ended in (("finished", "finished"), ("silent", "simulator lost")):
    m = json.load(open("%s/%s/metrics.json" % (out, how)))
    ticks = sorted({int(r["tick"]) for r in csv.DictReader(open("%s/%s/trajectory.csv" % (out, how)))})
    print("%s: ended %s, ticks %d-%d" % (how, m["ended"], ticks[0], ticks[-1]))
    assert m["ended"] == ended, (how, m["ended"])
    assert ticks == list(range(197)), (how, "the ticks written are not 0-196")
PY
grep -q "the world samples of its last 4 tick(s) were dropped on the way" "$out/finished-recorder.log"
grep -q "recorder: exit 0" "$out/finished-recorder.log"
grep -q "the simulator went away at tick 197 of 200" "$out/silent-recorder.log"
