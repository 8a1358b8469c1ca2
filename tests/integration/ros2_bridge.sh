#!/usr/bin/env bash
# echelon ros2-bridge as a ROS 2 user meets it, checked by another DDS vendor: Cyclone DDS
# (tests/ros2/ros2_reader.c) reads rt/robot_N/odom, rt/tf, rt/clock and rt/formation/markers
# with ROS 2's type names (nav_msgs::msg::dds_::Odometry_, ...) and rclcpp's default QoS while a
# real-time run of the runtime switch goes on, and asks on rt/formation/request for three
# switches: a malformed shape (the bridge refuses it), an unknown one (the manager does) and a
# wedge (accepted; the run's followers switch to it). Every pose received must be the run's own
# (trajectory.csv at the stamp's tick, to the last bit), every transform its odometry's.
# Cyclone is configured with the file docs/ros2.md gives ROS 2 users (deploy/ros2/cyclonedds.xml).
# With `secure`, the fleet and the bridge's fleet side run under DDS Security, and the bridge's
# ROS side is plain on a domain of its own (--ros-domain DOMAIN+100 --ros-plain): ROS 2 nodes
# outside the fleet's PKI read it, and their requests still switch the fleet.
set -euo pipefail
echelon=$1 root=$2 out=$3 domain=$4 reader=$5 mode=${6:-plain}
case "$reader" in missing:*) echo "${reader#missing:}"; exit 1 ;; esac
rm -rf "$out" && mkdir -p "$out/ros2"
# Real time at 4 x: 40 s of sim in 10 s (secure: at 2 x, its tick costs twice the CPU).
factor=4 security=() ros_domain=$domain bridge_ros=()
if [ "$mode" = secure ]; then
  factor=2 ros_domain=$((domain + 100))
  "$root/deploy/security/make-pki.sh" "$out/pki" 0 1 2 3 > /dev/null
  security=(--security "$out/pki") bridge_ros=(--ros-domain "$ros_domain" --ros-plain)
fi
sed -E "s/realtime_factor: [0-9.]+/realtime_factor: $factor/" "$root/tests/data/switch-realtime.yaml" |
  sed "s|\.\./\.\./|$root/|g" > "$out/switch.yaml"
ECHELON=$echelon ROOT=$root OUT=$out DOMAIN=$domain READER=$reader ROS_DOMAIN=$ros_domain \
  SECURITY="${security[*]}" BRIDGE_ROS="${bridge_ros[*]}" "$root/scripts/netns-run" bash -c '
  set -euo pipefail
  source "$ROOT/tests/integration/fleet.sh"
  # (No path in them has a space: the test folders.)
  "$ECHELON" $SECURITY ros2-bridge --domain "$DOMAIN" $BRIDGE_ROS --scenario "$OUT/switch.yaml" 2> "$OUT/bridge.log" &
  bridge=$!
  trap "kill $bridge 2> /dev/null || true" EXIT
  wait_for_line "ros2-bridge: fleet on domain" "$OUT/bridge.log"
  "$ECHELON" $SECURITY run "$OUT/switch.yaml" --out "$OUT/run" --domain "$DOMAIN" 2> "$OUT/run.log" &
  run=$!
  CYCLONEDDS_URI="file://$ROOT/deploy/ros2/cyclonedds.xml" "$READER" "$ROS_DOMAIN" 4 "$OUT/ros2" "not a shape!" no-such-shape wedge
  wait $run
  kill -INT $bridge; rc=0; wait $bridge || rc=$?
  [ $rc = 130 ] || { echo "the bridge exited $rc on SIGINT"; exit 1; }
'
grep -q "planned transition into .wedge." "$out/run.log"
if [ "$mode" = secure ]; then
  grep -q "ROS 2 side (domain $ros_domain) is without DDS Security" "$out/bridge.log"
  grep -q "fleet on domain $domain, ROS 2 on domain $ros_domain" "$out/bridge.log"
fi
grep -q "request 1 (not a shape!): refused (shape:" "$out/bridge.log"
/usr/bin/python3 - "$out" <<'PY'
import csv, math, sys
out = sys.argv[1]
period = 0.02
run = {}
for r in csv.DictReader(open(out + "/run/trajectory.csv")):
    run[(int(r["tick"]), int(r["robot"]))] = r
def tsv(name):
    return [line.rstrip("\n").split("\t") for line in open(out + "/ros2/" + name) if line.strip()]
def tick_of(sec, nsec):
    t = int(sec) + int(nsec) * 1e-9
    k = round(t / period)
    assert abs(k * period - t) < 1e-9, ("a stamp between ticks", sec, nsec)
    return k

# Odometry: frames, the pose and twist of the run's own row at the stamp's tick, exactly.
odom = {}
for f in tsv("odom.tsv"):
    rid = int(f[0])
    sec, nsec, frame, child = f[1], f[2], f[3], f[4]
    x, y, z, qx, qy, qz, qw, vx, vy, wz, cov = map(float, f[5:])
    assert frame == "world" and child == "robot_%d/base_link" % rid, f
    k = tick_of(sec, nsec)
    row = run[(k, rid)]
    assert (x, y, vx, wz) == (float(row["x"]), float(row["y"]), float(row["speed"]), float(row["yaw_rate"])), (f, row)
    phi = float(row["phi"])
    assert abs(qz - math.sin(phi / 2)) < 1e-12 and abs(qw - math.cos(phi / 2)) < 1e-12 and qx == qy == z == vy == 0, f
    assert cov == 0, f
    odom[(k, child)] = (x, y, qz, qw)
ticks = sorted({k for k, _ in odom})
assert len(ticks) >= 25, len(ticks)
# Transforms: every robot's in each message, each equal to its odometry of that tick.
tf = tsv("tf.tsv")
assert tf and all(f[2] == "world" for f in tf)
matched = 0
for f in tf:
    key = (tick_of(f[0], f[1]), f[3])
    if key in odom:
        assert tuple(map(float, f[4:8])) == odom[key], (f, odom[key])
        matched += 1
assert matched >= 100, matched
# The clock: sim time, never backwards.
clock = [int(s) + int(n) * 1e-9 for s, n in tsv("clock.tsv")]
assert len(clock) >= 25 and all(b >= a for a, b in zip(clock, clock[1:])), clock[:5]
# Markers, the last array: each robot's outline (the scenario's 2 x 1.5 m) and label in its own
# frame, frame-locked; a desired position per follower; a line from each follower to its reference.
markers = tsv("markers.tsv")
last = [m for m in markers if m[0] == markers[-1][0]]
by = {}
for m in last:
    by.setdefault(m[1], []).append(m)
outlines = {m[5]: m for m in by["outline"]}
assert sorted(outlines) == ["robot_%d/base_link" % i for i in range(4)], outlines
assert all(m[3] == "1" and m[6] == "1" and float(m[8]) == 2.0 and float(m[9]) == 1.5 for m in outlines.values())
labels = sorted(m[12] for m in by["label"])
assert labels == ["robot 0 (leader)", "robot 1 (follows 0)", "robot 2 (follows 0)", "robot 3 (follows 0)"], labels
assert len([m for m in by["desired"] if m[5] == "world"]) >= 3, by.get("desired")
links = by["links"][0]
assert links[3] == "5" and links[7] == "6", links
# The answers: refused by the bridge, refused by the manager, accepted.
status = {int(f[0]): f for f in tsv("status.tsv")}
assert status[1][1] == "0" and status[1][3].startswith("shape:"), status[1]
assert status[2][1] == "0" and "no-such-shape" in status[2][3], status[2]
assert status[3][1] == "1" and int(status[3][2]) > 0, status[3]
print("cyclone read %d ticks of odometry (%d-%d), %d transforms, %d clock samples, %d marker arrays; "
      "answers: %s" % (len(ticks), ticks[0], ticks[-1], matched, len(clock), len({m[0] for m in markers}),
                       {k: (v[1], v[3][:60]) for k, v in status.items()}))
PY
