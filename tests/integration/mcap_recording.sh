#!/usr/bin/env bash
# echelon run --mcap: the README's scenario over DDS in lockstep, recorded to run.mcap. An
# independent reader (tests/mcap/check.sh: Foxglove's MCAP reader and decoders) finds in it
# every tick of trajectory.csv, the same doubles, Foxglove's scene and transforms valid against
# Foxglove's schemas. The check fails when the two disagree by one bit; a file cut mid-write is
# refused until `echelon mcap recover` mends it; tools/plot_run.py reads the same rows from the
# MCAP file as from the CSV.
set -euo pipefail
echelon=$1 root=$2 out=$3 domain=$4
rm -rf "$out" && mkdir -p "$out"
"$root/scripts/netns-run" "$echelon" --log-level warn run "$root/scenarios/circle-column-planned.yaml" \
  --out "$out/run" --domain "$domain" --mcap
"$root/tests/mcap/check.sh" "$out/run" > "$out/mcap.json"
python3 - "$out/mcap.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
f = s["files"]["run.mcap"]
print("run.mcap: %d bytes, %d messages in %d chunks, ticks %d-%d; trajectory.csv %d bytes"
      % (f["bytes"], f["messages"], f["chunks"], f["first_tick"], f["last_tick"], s["csv_bytes"]))
assert f["first_tick"] == 0 and f["last_tick"] == 3000, f
assert f["counts"]["echelon/wheel_torque"] == 4 * 3001 and f["counts"]["echelon/robot_pose"] == 4 * 3001, f
PY

# The Foxglove layout (deploy/foxglove) names only topics and fields the recording has.
python3 - "$root/deploy/foxglove/echelon-layout.json" "$out/mcap.json" "$out/run/trajectory.csv" <<'PY'
import json, re, sys
layout = json.load(open(sys.argv[1]))
counts = json.load(open(sys.argv[2]))["files"]["run.mcap"]["counts"]
columns = open(sys.argv[3]).readline().strip().split(",")
refs = []
for panel in layout["configById"].values():
    refs += [p["value"] for p in panel.get("paths", [])] + [panel.get("topicPath")] * ("topicPath" in panel)
    refs += list(panel.get("topics", {}))
for ref in refs:
    topic = re.match(r"[^.{\[]+", ref).group(0)
    assert topic in counts, "the layout names %s, not in the recording" % topic
    if topic == "/echelon/trajectory":
        assert ref.rsplit(".", 1)[1] in columns, ref
print("layout: %d references, all in the recording" % len(refs))
PY

# One bit of one robot's x at tick 100 changed in the CSV: the check names it.
cp -r "$out/run" "$out/altered"
python3 - "$out/altered/trajectory.csv" <<'PY'
import math, sys
lines = open(sys.argv[1]).read().splitlines()
for i, line in enumerate(lines):
    c = line.split(",")
    if c[0] == "100" and c[2] == "1":
        c[3] = repr(math.nextafter(float(c[3]), math.inf))
        lines[i] = ",".join(c)
open(sys.argv[1], "w").write("\n".join(lines) + "\n")
PY
if "$root/tests/mcap/check.sh" "$out/altered" > /dev/null 2> "$out/altered.err"; then
  echo "the check passed a CSV that differs from the recording"; exit 1
fi
grep "world tick 100 robot 1" "$out/altered.err"

# Cut at 60 % (mid-chunk, as a SIGKILL leaves it): refused, then recovered to the whole chunks
# before the cut, which the reader opens; recovering again changes nothing.
cp -r "$out/run" "$out/cut"
size=$(stat -c %s "$out/run/run.mcap")
truncate -s $((size * 6 / 10)) "$out/cut/run.mcap"
if "$root/tests/mcap/check.sh" "$out/cut" --parts > /dev/null 2> "$out/cut.err"; then
  echo "the check passed a file with no footer"; exit 1
fi
"$echelon" mcap recover "$out/cut/run.mcap" 2>&1 | tee "$out/recover.log"
grep -q "torn bytes dropped" "$out/recover.log"
"$root/tests/mcap/check.sh" "$out/cut" --parts > "$out/cut.json"
python3 - "$out/cut.json" <<'PY'
import json, sys
f = json.load(open(sys.argv[1]))["files"]["run.mcap"]
print("recovered: ticks %d-%d in %d chunks" % (f["first_tick"], f["last_tick"], f["chunks"]))
assert f["first_tick"] == 0 and 1000 < f["last_tick"] < 3000, f
PY
"$echelon" mcap recover "$out/cut/run.mcap" 2>&1 | grep -q "already complete"
if "$echelon" mcap recover "$out/run/trajectory.csv" 2> "$out/not.err"; then
  echo "a CSV was taken for an MCAP file"; exit 1
fi
grep -q "trajectory.csv: not an MCAP file" "$out/not.err"

# The plots' loader: the same rows, the same doubles, from either file.
/usr/bin/python3 - "$root/tools" "$out/run" <<'PY'
import sys
sys.path.insert(0, sys.argv[1])
from plot_run import load
a, b = load(sys.argv[2], "csv"), load(sys.argv[2], "mcap")
assert a.keys() == b.keys() and all(a[r] == b[r] for r in a), "MCAP rows differ from the CSV's"
print("plot_run: %d robots, %d rows each, equal from CSV and MCAP" % (len(a), len(a[0]["t"])))
PY
rm "$out/cut/trajectory.csv"
"$root/tools/plot_run.py" "$out/cut"  # no CSV: it reads run.mcap
test -s "$out/cut/paths.png" && test -s "$out/cut/errors.png"
