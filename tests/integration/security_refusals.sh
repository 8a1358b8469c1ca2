#!/usr/bin/env bash
# Who may join a secure fleet, and what a robot may do in it. A real-time run of the runtime
# switch (2 x wall clock) with --security; while it goes:
#   - the operator's identity lists the formations (the control);
#   - a participant with a certificate of another CA, and one without security, find no
#     manager (they match nothing) and see no robot (they receive nothing), where the
#     operator's identity sees all four; the fleet's participants log them as unauthorized;
#   - the operator's identity with permissions that expired, or with a certificate that
#     expired (both signed by the fleet's CAs), is refused when the participant is created;
#   - a robot holding its own valid certificate (tests/security/rogue_robot.cpp) gets its own
#     torque and pose writers, and nothing else: no plan, request, answer or world writer, no
#     writer in another robot's partition (or all of them, or none), no reader of requests; its
#     own torque writer matches the simulator's and the recorder's readers. What it writes with
#     the writers it has, torques with robot 2's id and the words of the recorder, robot 2 and
#     the simulator's end, is dropped by the simulator and the recorder.
# The same robot with a library that does not check its own writers (LD_PRELOAD of
# tests/security/unchecked_access.cpp) gets every writer, and none matches a reader of the fleet:
# the remote side refuses them. A stranger without security named echelon.sim on the domain does not make the launcher take
# the domain for busy. The secure run finishes.
set -euo pipefail
echelon=$1 root=$2 out=$3 domain=$4 rogue=$5 unchecked=$6
rm -rf "$out" && mkdir -p "$out"
"$root/deploy/security/make-pki.sh" "$out/pki" 0 1 2 3 > /dev/null
"$root/deploy/security/make-pki.sh" "$out/foreign" 0 1 2 3 > /dev/null
# The operator's identity again, with permissions that expired yesterday (signed by the same CA).
cp -r "$out/pki" "$out/expired"
python3 "$root/deploy/security/permissions.py" operator "CN=operator,O=echelon" \
  "$(date -u -d '-30 days' +%Y-%m-%dT%H:%M:%S)" "$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)" > "$out/expired/operator/permissions.xml"
openssl smime -sign -text -in "$out/expired/operator/permissions.xml" -out "$out/expired/operator/permissions.p7s" \
  -signer "$out/pki/permissions_ca.pem" -inkey "$out/pki/private/permissions_ca_key.pem"
# And the operator's identity with a certificate that expired (valid in January 2025 only),
# issued by the fleet's own identity CA for the same key and name.
cp -r "$out/pki" "$out/expired-cert"
mkdir -p "$out/ca"
: > "$out/ca/index.txt"
echo 01 > "$out/ca/serial"
cat > "$out/ca/ca.cnf" <<CNF
[ca]
default_ca = fleet
[fleet]
database = $out/ca/index.txt
serial = $out/ca/serial
new_certs_dir = $out/ca
default_md = sha256
policy = any
[any]
commonName = supplied
organizationName = optional
CNF
openssl ca -batch -notext -preserveDN -config "$out/ca/ca.cnf" -cert "$out/pki/identity_ca.pem" \
  -keyfile "$out/pki/private/identity_ca_key.pem" -in "$out/pki/private/operator.csr" \
  -startdate 20250101000000Z -enddate 20250201000000Z -out "$out/expired-cert/operator/cert.pem" 2> /dev/null
sed "s|\.\./\.\./|$root/|g" "$root/tests/data/switch-realtime.yaml" > "$out/switch.yaml"
ECHELON=$echelon ROOT=$root OUT=$out DOMAIN=$domain ROGUE=$rogue UNCHECKED=$unchecked "$root/scripts/netns-run" bash -c '
  set -euo pipefail
  source "$ROOT/tests/integration/fleet.sh"
  # A stranger without security that calls itself the simulator, on the domain before the run:
  # the launcher probes the domain for another run, and must not take it for one (only a
  # participant that authenticates counts).
  "$ECHELON" sim --scenario "$OUT/switch.yaml" --domain "$DOMAIN" --startup-timeout 120 2> "$OUT/stranger.log" &
  stranger=$!
  trap "kill $stranger 2> /dev/null || true" EXIT
  sleep 1
  "$ECHELON" --security "$OUT/pki" run "$OUT/switch.yaml" --out "$OUT/run" --domain "$DOMAIN" > "$OUT/run.out" 2> "$OUT/run.log" &
  run=$!
  # A secure fleet takes longer to start (every pair of participants authenticates).
  for _ in $(seq 300); do grep -q "robots up" "$OUT/run.log" && break; sleep 0.1; done
  # The rogue first: it needs the simulator and the recorder there to match its own writer.
  ECHELON_SECURITY="$OUT/pki" "$ROGUE" "$DOMAIN" 1 2 > "$OUT/rogue.txt" 2> "$OUT/rogue.log"
  # Again, with a library that does not check its own writers (a patched one): the fleet alone
  # must refuse them.
  LD_PRELOAD="$UNCHECKED" ECHELON_SECURITY="$OUT/pki" "$ROGUE" "$DOMAIN" 1 2 unchecked \
    > "$OUT/rogue-unchecked.txt" 2> "$OUT/rogue-unchecked.log"
  "$ECHELON" --security "$OUT/pki" formation list --domain "$DOMAIN" --timeout 5 > "$OUT/own.txt"
  rc=0; "$ECHELON" --security "$OUT/foreign" formation list --domain "$DOMAIN" --timeout 3 \
    > "$OUT/foreign.txt" 2>&1 || rc=$?
  echo "foreign CA: exit $rc" >> "$OUT/foreign.txt"
  rc=0; "$ECHELON" formation list --domain "$DOMAIN" --timeout 3 > "$OUT/unsecured.txt" 2>&1 || rc=$?
  echo "no security: exit $rc" >> "$OUT/unsecured.txt"
  # What they receive: the robots as the status table shows them (the world and the torques).
  "$ECHELON" --security "$OUT/pki" status --domain "$DOMAIN" --timeout 3 > "$OUT/own-status.txt"
  "$ECHELON" --security "$OUT/foreign" status --domain "$DOMAIN" --timeout 3 > "$OUT/foreign-status.txt" 2>&1 || true
  "$ECHELON" status --domain "$DOMAIN" --timeout 3 > "$OUT/unsecured-status.txt" 2>&1 || true
  rc=0; "$ECHELON" --security "$OUT/expired" formation list --domain "$DOMAIN" --timeout 3 > "$OUT/expired.txt" 2>&1 || rc=$?
  echo "expired permissions: exit $rc" >> "$OUT/expired.txt"
  rc=0; "$ECHELON" --security "$OUT/expired-cert" formation list --domain "$DOMAIN" --timeout 3 > "$OUT/expired-cert.txt" 2>&1 || rc=$?
  echo "expired certificate: exit $rc" >> "$OUT/expired-cert.txt"
  wait $run
'
grep -hv "^\s*$" "$out/own.txt" "$out/foreign.txt" "$out/unsecured.txt" | grep -v "SECURITY\|Function" || true
grep -h "exit\|cannot create" "$out/expired.txt" "$out/expired-cert.txt"
grep -q "^accepted: .*wedge" "$out/own.txt"
grep -q "no formation manager" "$out/foreign.txt" && grep -q "exit 1" "$out/foreign.txt"
grep -q "no formation manager" "$out/unsecured.txt" && grep -q "exit 1" "$out/unsecured.txt"
grep -q "cannot create the participant echelon.operator" "$out/expired.txt" && grep -q "exit 1" "$out/expired.txt"
grep -q "cannot create the participant echelon.operator" "$out/expired-cert.txt" && grep -q "exit 1" "$out/expired-cert.txt"
openssl x509 -in "$out/expired-cert/operator/cert.pem" -noout -subject -enddate -nameopt RFC2253
grep -q "follower" "$out/own-status.txt"
grep -q "no robots on domain" "$out/foreign-status.txt"
grep -q "no robots on domain" "$out/unsecured-status.txt"
grep -q "unauthorized participant" "$out/run.log"
expected="own torque writer CREATED
own pose writer CREATED
plan writer refused
formation request writer refused
formation answer writer refused
world writer refused
torque writer of robot 2 refused
pose writer of robot 2 refused
torque writer in every robot's partition refused
torque writer outside any partition refused
formation request reader refused
own ready word writer CREATED
ready word writer of the recorder refused
ready word writer outside any partition refused
own torque writer matched 2 readers"
# (Fast DDS writes its own log to stdout: its lines are not the tool's.)
# Its forged torques (robot 2's id, from its own partition) were dropped, not applied.
grep -q "forged torques of robot 2 written" "$out/rogue.txt"
# Both readers of torques drop them: the simulator's and the recorder's.
[ "$(grep -cE "dds: dropped a sample for robot 2 from writer .* \(in robot_1\)" "$out/run.log")" -ge 2 ] ||
  { echo "the forged torques were not dropped by both the simulator and the recorder"; grep "dropped a sample" "$out/run.log"; exit 1; }
# Its forged words (the recorder's, robot 2's, the simulator's end, from its own partition) were
# dropped by both their readers: the simulator's and the recorder's.
grep -q "forged words written" "$out/rogue.txt"
[ "$(grep -cE "dds: dropped the word .* from writer .* \(in robot_1\)" "$out/run.log")" -ge 2 ] ||
  { echo "the forged words were not dropped by both the simulator and the recorder"; grep "dropped the word" "$out/run.log"; exit 1; }
# Each reader logs a forging writer once; the simulator counts every sample dropped: the 50
# torques and the 3 words.
grep -E "[0-9]+ sample\(s\) speaking for another participant" "$out/run.log"
forged=$(grep -oE "[0-9]+ sample\(s\) speaking for another participant" "$out/run.log" | grep -oE "^[0-9]+")
[ "$forged" -ge 53 ] || { echo "the simulator dropped $forged forged samples, not the 53 written"; exit 1; }
got=$(grep -E "(CREATED|refused|matched [0-9]+ readers)$" "$out/rogue.txt")
[ "$got" = "$expected" ] || { echo "the rogue robot was let do more (or less) than expected"; diff <(echo "$expected") <(echo "$got"); exit 1; }
# The patched rogue got every writer from its own library, and none of them matched a reader of
# the fleet's: their access control refused each (Fast DDS logs "Error checking create remote
# writer" on their side).
grep -E "(CREATED|refused|matched [0-9]+ readers)$" "$out/rogue-unchecked.txt"
if grep -q "refused$" "$out/rogue-unchecked.txt"; then echo "the preloaded library did not take effect"; exit 1; fi
grep -q "^own torque writer matched 2 readers$" "$out/rogue-unchecked.txt"
[ "$(grep -c "^unchecked .* matched 0 readers$" "$out/rogue-unchecked.txt")" = 10 ] ||
  { echo "a writer the rogue was not granted matched a reader of the fleet"; exit 1; }
echo "the fleet refused the patched rogue's writers $(grep -c "Error checking create remote writer" "$out/run.out") times"
grep -q "Error checking create remote writer" "$out/run.out"
python3 - "$out/run" <<'PY'
import csv, json, sys
run = sys.argv[1]
m = json.load(open(run + "/metrics.json"))
rows = list(csv.DictReader(open(run + "/trajectory.csv")))
ticks = {int(r["tick"]) for r in rows}
print("the secure run ended %s with %d ticks" % (m["ended"], len(ticks)))
assert m["ended"] == "finished", m["ended"]
# Real time: world samples are best effort, and under load a few are dropped on the way (the
# last ones too: the run is finished all the same, by the simulator's word).
assert len(ticks) >= 0.98 * 2001 and min(ticks) == 0, "ticks missing: %d of 2001" % len(ticks)
PY
