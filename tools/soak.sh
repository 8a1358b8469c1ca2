#!/usr/bin/env bash
# A soak (issue 11; not in CI): ROBOTS robots (20) for MINUTES (30) of real time at 1x over DDS,
# a formation switch every minute (chain <-> echelon, both chains of ROBOTS-1 slots, made here)
# and a robot's agent SIGKILLed every 5 minutes (echelon run starts it again). Every 30 s it
# samples each process's resident memory. Writes OUT/summary.md: RSS growth per service, lost
# ticks and commands, the followers' error minute by minute, every fault the log shows.
#   tools/soak.sh ECHELON OUT [MINUTES] [ROBOTS] [DOMAIN]
# Run it inside a private network namespace: scripts/netns-run tools/soak.sh ...
set -uo pipefail
echelon=$(realpath "$1") out=$2 minutes=${3:-30} robots=${4:-20} domain=${5:-120}
root=$(cd "$(dirname "$0")/.." && pwd)
rm -rf "$out" && mkdir -p "$out/formations"
followers=$((robots - 1))
# Slots on the leader (a chain of 19 amplifies every transient down the line: the paper's
# follower is not string-stable), k x 3 m away at the shape's angle.
shape() {  # shape NAME ANGLE_DEG DESCRIPTION
  { echo "name: $1"; echo "description: $3"; echo "slots:"
    for k in $(seq "$followers"); do echo "  - {reference: leader, distance_m: $((3 * k)), angle_deg: $2}"; done
  } > "$out/formations/$1.yaml"
}
shape chain 180 "single file behind the leader, 3 m apart"
shape echelon 165 "a line behind the leader and to its right, 3 m apart"
{
  echo "name: soak"
  echo "description: $robots robots for $minutes minutes in real time, switches every minute"
  echo "duration_s: $((minutes * 60))"
  echo "seed: 11"
  echo "timing: {mode: realtime, realtime_factor: 1, control_period_s: 0.02, physics_substeps: 20, torque_lifespan_s: 0.1}"
  echo "robot_model: $root/config/robots/table1.yaml"
  echo "controllers: $root/config/controllers.yaml"
  echo "formation: {shapes_dir: $out/formations, initial: chain}"
  echo "leader: {id: 0, path: {geometry: {kind: circle, radius_m: 80.0}, speed: [[0, 0], [5, 0.5]]}}"
  echo "followers:"
  # On the circle behind the leader, 3 m apart, each heading along it (chained random starts
  # curl onto each other: a follower's slot turns with its reference's drawn heading).
  for i in $(seq "$followers"); do
    awk -v i="$i" 'BEGIN { a = -3.0 * i / 80.0; printf "  - {id: %d, controller: fuzzy, start: {x_m: %.4f, y_m: %.4f, heading_deg: %.3f}}\n", i, 80 * sin(a), 80 - 80 * cos(a), a * 180 / 3.14159265358979 }'
  done
  echo "metrics: {window_start_s: 60, settling_threshold_m: 0.1}"
} > "$out/soak.yaml"
"$echelon" --log-level info run "$out/soak.yaml" --out "$out/run" --domain "$domain" \
  --timeout $((minutes * 60 + 300)) 2> "$out/run.log" &
run=$!
echo "t_s,pid,rss_kb,service" > "$out/rss.csv"
start=$(date +%s)
shape_now=chain
next_switch=60 next_kill=300 next_rss=0 victim=5
while kill -0 $run 2>/dev/null; do
  sleep 1
  t=$(( $(date +%s) - start ))
  if [ $t -ge $next_rss ]; then
    ps -eo pid=,rss=,args= | awk -v t=$t -v d="--domain $domain" 'index($0, d) && /echelon/ && !/ run / {
        svc = $0; sub(/.*echelon --log-level [a-z]+ /, "", svc); sub(/ --scenario.*--id /, " ", svc); sub(/ --scenario.*/, "", svc)
        print t "," $1 "," $2 "," svc }' >> "$out/rss.csv"
    next_rss=$((next_rss + 30))
  fi
  if [ $t -ge $next_switch ] && [ $t -lt $((minutes * 60 - 30)) ]; then
    shape_now=$([ $shape_now = chain ] && echo echelon || echo chain)
    "$echelon" formation set $shape_now --domain "$domain" >> "$out/operator.log" 2>&1 &
    next_switch=$((next_switch + 60))
  fi
  if [ $t -ge $next_kill ] && [ $t -lt $((minutes * 60 - 60)) ]; then
    pkill -9 -f "echelon .* robot .* --domain $domain .*--id $victim( |$)" && echo "$t s: killed robot $victim" >> "$out/faults.log"
    victim=$(( victim % followers + 5 )); [ $victim -ge $robots ] && victim=5
    next_kill=$((next_kill + 300))
  fi
done
wait $run; rc=$?
echo "echelon run exited $rc" >> "$out/faults.log"
/usr/bin/python3 - "$out" "$minutes" "$robots" <<'PY'
import csv, json, os, re, sys, collections
d, minutes, robots = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
m = json.load(open(os.path.join(d, "run", "metrics.json")))
rss = collections.defaultdict(list)
for r in csv.DictReader(open(os.path.join(d, "rss.csv"))):
    rss[(r["service"], r["pid"])].append((int(r["t_s"]), int(r["rss_kb"])))
per_min = collections.defaultdict(list)
for r in csv.DictReader(open(os.path.join(d, "run", "trajectory.csv"))):
    if r["robot"] != "0" and r["error"] not in ("", "nan"):
        per_min[int(float(r["t"]) // 60)].append(float(r["error"]))
log = open(os.path.join(d, "run.log")).read()
out = ["# Soak: %d robots, %d minutes of real time" % (robots, minutes), ""]
out.append("- run: ended `%s`, complete %s; recording %s" % (m.get("ended"), m.get("complete"), json.dumps(m.get("recording"))))
out.append("- faults injected: " + "; ".join(l.strip() for l in open(os.path.join(d, "faults.log"))))
for what in ("died", "lost at", "back at", "promoted", "refused", "did not", "went away"):
    out.append("- log lines with '%s': %d" % (what, len(re.findall(re.escape(what), log))))
silent = sum(r.get("silent_ticks") or 0 for r in m["robots"])
braking = sum(r.get("braking_ticks") or 0 for r in m["robots"])
out.append("- robot-ticks without a command (silent): %d; braking: %d" % (silent, braking))
out += ["", "| service (pid) | RSS first (MB) | RSS last (MB) | samples |", "| --- | --- | --- | --- |"]
for (svc, pid), v in sorted(rss.items()):
    out.append("| %s (%s) | %.1f | %.1f | %d |" % (svc, pid, v[0][1] / 1024, v[-1][1] / 1024, len(v)))
out += ["", "| minute | followers' median error (m) | worst (m) |", "| --- | --- | --- |"]
for k in sorted(per_min):
    v = sorted(per_min[k])
    out.append("| %d | %.3f | %.3f |" % (k, v[len(v) // 2], v[-1]))
open(os.path.join(d, "summary.md"), "w").write("\n".join(out) + "\n")
print("\n".join(out[:12]))
PY
exit $rc
