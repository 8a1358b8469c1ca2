#!/usr/bin/env bash
# On the wire, a secure run shows no payload in clear. The short circle in lockstep over UDP
# only (the loopback profile without its shared-memory transport, so that every sample crosses
# the namespace's loopback), captured from the loopback interface with a raw packet socket:
# robot 1's x at every 10th tick from 100 to 300 (known from the run's own trajectory.csv) is
# in the datagrams of the plain run, as 8 bytes of a little-endian double, and in none of the
# secure run's.
set -euo pipefail
echelon=$1 root=$2 out=$3 domain=$4
rm -rf "$out" && mkdir -p "$out"
"$root/deploy/security/make-pki.sh" "$out/pki" 0 1 2 3 > /dev/null
python3 - "$root/deploy/qos/loopback.xml" "$out/udp-only.xml" <<'PY'
import sys
xml = open(sys.argv[1]).read()
shm = "          <transport_id>echelon_shm</transport_id>\n"
assert shm in xml, "the profile's transport list changed: update this test"
open(sys.argv[2], "w").write(xml.replace(shm, ""))
PY
cat > "$out/capture.py" <<'PY'
# Every frame on lo until STOP exists, as (4-byte length, bytes) records in OUT.
import os, socket, struct, sys
out, stop = sys.argv[1], sys.argv[2]
s = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.ntohs(0x0003))
s.setsockopt(socket.SOL_SOCKET, 33, 64 << 20)  # SO_RCVBUFFORCE: the start's burst overflowed the default
s.bind(("lo", 0))
s.settimeout(0.2)
open(out + ".ready", "w").close()
with open(out, "wb") as f:
    while not os.path.exists(stop):
        try:
            frame = s.recv(70000)
        except socket.timeout:
            continue
        f.write(struct.pack("<I", len(frame)) + frame)
PY
ECHELON=$echelon ROOT=$root OUT=$out DOMAIN=$domain "$root/scripts/netns-run" bash -c '
  set -euo pipefail
  for mode in plain secure; do
    security=()
    [ $mode = secure ] && security=(--security "$OUT/pki")
    rm -f "$OUT/stop"
    python3 "$OUT/capture.py" "$OUT/$mode.frames" "$OUT/stop" &
    capture=$!
    for _ in $(seq 100); do [ -e "$OUT/$mode.frames.ready" ] && break; sleep 0.05; done
    "$ECHELON" --log-level warn "${security[@]}" run "$ROOT/tests/data/short-circle.yaml" \
      --out "$OUT/$mode" --domain "$DOMAIN" --qos "$OUT/udp-only.xml"
    touch "$OUT/stop"
    wait $capture
  done
'
cmp "$out/plain/trajectory.csv" "$out/secure/trajectory.csv"
python3 - "$out" <<'PY'
import csv, struct, sys
out = sys.argv[1]
# Robot 1's x at every 10th tick from 100 to 300, as the 8 bytes of a little-endian double.
rows = {int(r["tick"]): r for r in csv.DictReader(open(out + "/plain/trajectory.csv")) if r["robot"] == "1"}
needles = [struct.pack("<d", float(rows[k]["x"])) for k in range(100, 301, 10)]
def frames(path):
    data = open(path, "rb").read()
    at, got = 0, []
    while at < len(data):
        n = struct.unpack_from("<I", data, at)[0]
        got.append(data[at + 4:at + 4 + n])
        at += 4 + n
    return got
seen = {}
for mode in ("plain", "secure"):
    f = frames("%s/%s.frames" % (out, mode))
    hits = sum(any(n in x for n in needles) for x in f)
    seen[mode] = (len(f), hits, sum(len(x) for x in f))
    print("%s: %d frames, %d bytes; robot 1's x of ticks 100-300 (21 values) in %d of them" % (mode, seen[mode][0], seen[mode][2], hits))
assert seen["plain"][1] > 0, "the value is not in the plain run's datagrams: the capture saw no samples"
assert seen["secure"][0] > 1000, "the secure run's capture is nearly empty"
assert seen["secure"][1] == 0, "a payload value travelled in clear in the secure run"
PY
