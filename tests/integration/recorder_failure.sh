#!/usr/bin/env bash
# The recorder SIGKILLed mid-run, in lockstep and in real time: `echelon run` starts it again on
# the same folder, it resumes the trajectory it had flushed (a torn last line or tick cut off),
# and the run ends normally. The rows before the death and after the restart are all there, the
# ticks between are listed as a gap, and metrics.json is valid and says the recording is not
# complete.
set -euo pipefail
echelon=$1 root=$2 out=$3 domain=$4
rm -rf "$out" && mkdir -p "$out"
# The real-time case at 2 x rather than the file's 5 x: on a loaded machine the restarted
# recorder's discovery took seconds (a 5 x run could end before it heard anything).
"$echelon" --log-level warn run "$root/tests/data/realtime-circle.yaml" --out "$out/resolved" --in-process
sed -E 's/realtime_factor: [0-9.]+/realtime_factor: 2/' "$out/resolved/scenario.yaml" > "$out/realtime-circle.yaml"
grep -q "realtime_factor: 2" "$out/realtime-circle.yaml"
cp "$root/tests/data/switch.yaml" "$out/switch.yaml"
sed -i "s|\.\./\.\./|$root/|g" "$out/switch.yaml"
for scenario in switch realtime-circle; do
  ECHELON=$echelon ROOT=$root OUT=$out/$scenario DOMAIN=$domain SCENARIO=$scenario "$root/scripts/netns-run" bash -c '
    set -uo pipefail
    source "$ROOT/tests/integration/fleet.sh"
    mkdir -p "$OUT"
    "$ECHELON" --log-level info run "$OUT/../$SCENARIO.yaml" --out "$OUT/run" --domain "$DOMAIN" \
      --mcap 2> "$OUT/run.log" &
    run=$!
    wait_for_line "x real time" "$OUT/run.log" || true
    sleep 1
    pkill -9 -f "echelon .* record .* --domain $DOMAIN( |$)" || { echo "no recorder to kill"; exit 1; }
    wait $run; rc=$?
    [ $rc = 0 ] || { echo "$SCENARIO: echelon run exited $rc"; grep -E "warn|error" "$OUT/run.log" | tail; exit 1; }
    fastdds shm clean > /dev/null 2>&1 || true  # the killed recorder left its segments
  ' || exit 1
  grep -q "the recorder died (status 137): starting it again" "$out/$scenario/run.log"
  grep -q "recorder: resuming" "$out/$scenario/run.log"
  # The MCAP file the killed recorder was writing is made whole and kept (run.1.mcap), the
  # restarted one writes run.mcap: both are complete indexed files an independent reader opens,
  # the first from tick 0, the second to the end, no tick twice, every tick the CSV's.
  grep -q "run.1.mcap recovered" "$out/$scenario/run.log"
  "$root/tests/mcap/check.sh" "$out/$scenario/run" --parts > "$out/$scenario/mcap.json"
  python3 - "$out/$scenario/mcap.json" <<'PY'
import json, sys
files = json.load(open(sys.argv[1]))["files"]
print("mcap:", {k: (v["first_tick"], v["last_tick"], v["chunks"]) for k, v in files.items()})
assert sorted(files) == ["run.1.mcap", "run.mcap"], files
assert files["run.1.mcap"]["first_tick"] == 0 and files["run.1.mcap"]["ticks"] > 50, files
assert files["run.mcap"]["first_tick"] > files["run.1.mcap"]["last_tick"], files
PY
  python3 - "$out/$scenario/run" <<'PY'
import csv, json, os, sys
d = sys.argv[1]
m = json.load(open(os.path.join(d, "metrics.json")))  # valid JSON, or this throws
rows = list(csv.DictReader(open(os.path.join(d, "trajectory.csv"))))
ticks = sorted({int(r["tick"]) for r in rows})
rec = m["recording"]
print("%s: %d rows, ticks %d-%d, %d of %d recorded, gaps %s" % (m["scenario"], len(rows), ticks[0],
      ticks[-1], rec["ticks_recorded"], rec["ticks_expected"], rec["gaps"]))
assert m["ended"] == "finished" and not m["complete"] and not rec["complete"]
assert rec["gap_count"] >= 1
first, last = max(rec["gaps"], key=lambda g: g[1] - g[0])  # the restart's gap
assert ticks[0] == 0 and ticks[-1] == rec["ticks_expected"] - 1, "rows to the end of the run"
assert first > 50, "rows from before the death are kept"
assert not any(first <= t <= last for t in ticks), "nothing inside the gap"
per_tick = {}
for r in rows: per_tick[int(r["tick"])] = per_tick.get(int(r["tick"]), 0) + 1
assert set(per_tick.values()) == {4}, "every recorded tick has all four robots"
PY
done
