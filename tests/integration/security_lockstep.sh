#!/usr/bin/env bash
# DDS Security changes nothing of what a run computes: the short circle in lockstep with every
# participant authenticated, access-controlled and encrypted (echelon --security, a folder
# deploy/security/make-pki.sh made) gives the same trajectory.csv, byte for byte, as the run
# without it; and no participant of the secure run was refused.
set -euo pipefail
echelon=$1 root=$2 out=$3 domain=$4
rm -rf "$out" && mkdir -p "$out"
"$root/deploy/security/make-pki.sh" "$out/pki" 0 1 2 3
"$root/scripts/netns-run" "$echelon" --security "$out/pki" run "$root/tests/data/short-circle.yaml" \
  --out "$out/secure" --domain "$domain" 2> "$out/secure.log"
"$root/scripts/netns-run" "$echelon" --log-level warn run "$root/tests/data/short-circle.yaml" \
  --out "$out/plain" --domain "$domain"
cmp "$out/secure/trajectory.csv" "$out/plain/trajectory.csv"
if grep -q "unauthorized" "$out/secure.log"; then echo "a participant of the secure run was refused:"; grep unauthorized "$out/secure.log"; exit 1; fi
grep "control loop over DDS" "$out/secure.log" || true
echo "identical: $(wc -l < "$out/secure/trajectory.csv") lines"
