#!/usr/bin/env bash
# The README's live session, as a user types it in two shells: `scripts/netns-run --name NS`
# starts scenarios/live.yaml (real time, ten minutes) in a named network namespace; a second
# shell joins it (`--join NS`), finds the run with `echelon status`, switches the formation to a
# wedge, slows the links into robot 2, sees both in `echelon status`; Ctrl-C (SIGINT) stops the
# run, whose results are valid and say it was interrupted. The namespace is the test's own and
# is deleted at the end.
#   live_session.sh ECHELON ROOT OUT DOMAIN
set -uo pipefail
echelon=$1 root=$2 out=$3 domain=$4
ns=echelon-live-$$
netns() { "$root/scripts/netns-run" "$@"; }
rm -rf "$out" && mkdir -p "$out"
run=
cleanup() {
  [ -n "$run" ] && kill "$run" 2> /dev/null
  wait 2> /dev/null
  netns --delete "$ns" 2> /dev/null
}
trap cleanup EXIT
fail() { echo "FAILED: $*"; tail -20 "$out/run.log"; exit 1; }

# Shell 1 (netns-run execs down to echelon, so $! is the run itself, which takes SIGINT as
# Ctrl-C although a background job of this shell).
"$root/scripts/netns-run" --name "$ns" "$echelon" run "$root/scenarios/live.yaml" --out "$out/run" \
  --domain "$domain" > "$out/run.log" 2>&1 &
run=$!
# Shell 2: wait for the fleet (the run listens for another run on the domain, starts its
# services and waits for their readers before it ticks).
source "$root/tests/integration/fleet.sh"
wait_for_line "robots up" "$out/run.log" || fail "the run did not start"
joined() { netns --join "$ns" "$echelon" "$@" --domain "$domain"; }
joined status --timeout 5 > "$out/status0.txt" 2>&1 || fail "status found no run"
cat "$out/status0.txt"
grep -q "leader" "$out/status0.txt" || fail "status shows no leader"
# Let the approach from the random starts settle, then switch and impair.
sleep 20
joined formation set wedge > "$out/switch.txt" 2>&1
cat "$out/switch.txt"
grep -q "accepted: formation .wedge. from t = " "$out/switch.txt" || fail "the switch was not accepted"
joined net set --to 2 --delay-ms 150 --loss 0.3 > "$out/net.txt" 2>&1
cat "$out/net.txt"
grep -q "robot 2: accepted: 3 link(s) into robot 2 now 150.0 ms" "$out/net.txt" || fail "robot 2 did not take the new links"
sleep 20
# `status` prints the link reports that came within its 1.5 s of samples (each robot sends one
# a second, best effort, from a reader that may match late): a user looks again, and so does
# this test.
for _ in 1 2 3 4 5; do
  joined status --timeout 5 > "$out/status1.txt" 2>&1
  grep -Eq "^ *0->2 " "$out/status1.txt" && grep -Eq "^ *0->1 " "$out/status1.txt" && break
done
cat "$out/status1.txt"
grep -Eq "^ *0->2 +transport +150.0 ms" "$out/status1.txt" || fail "status does not show the slower links into robot 2"
grep -Eq "^ *0->1 +transport +10.0 ms" "$out/status1.txt" || fail "the links into robot 1 changed"
# Ctrl-C in shell 1.
kill -INT "$run"
wait "$run"
status=$?
run=
echo "run exit $status"
[ "$status" = 130 ] || fail "the interrupted run exited $status, not 130"
grep -c "planned transition into .wedge." "$out/run.log" | grep -qx 3 || fail "not every follower planned the switch"
/usr/bin/python3 - "$out/run" <<'PY' || fail "the results of the interrupted run"
import csv, json, os, sys
run = sys.argv[1]
m = json.load(open(os.path.join(run, "metrics.json")))
print("ended:", m["ended"], "complete:", m["complete"], "ticks recorded:", m["recording"]["ticks_recorded"])
assert m["ended"] == "interrupted" and not m["complete"], m["ended"]
# About 45 s of a ten-minute run, at 50 ticks a second, none missing.
rec = m["recording"]
assert 1500 < rec["ticks_recorded"] < 5000 and rec["gap_count"] == 0, rec
# Every follower on its wedge slot in the last 5 s (the switch came about 20 s before the stop):
# robot 2 too, whose reference is now 150 ms old and loses 30 %.
rows = list(csv.DictReader(open(os.path.join(run, "trajectory.csv"))))
end = max(float(r["t"]) for r in rows)
worst = {}
for r in rows:
    if r["robot"] != "0" and float(r["t"]) >= end - 5.0:
        worst[r["robot"]] = max(worst.get(r["robot"], 0.0), float(r["error"]))
print("worst error in the last 5 s (t = %.1f s):" % end, worst)
assert len(worst) == 3 and all(e < 0.1 for e in worst.values()), worst
PY
