#!/usr/bin/env bash
# The fleet's DDS Security material, made with OpenSSL 3 only (docs/security.md):
#   deploy/security/make-pki.sh OUT ROBOT_ID...        e.g. make-pki.sh /tmp/pki 0 1 2 3
# OUT/identity_ca.pem, OUT/permissions_ca.pem   the two CAs' certificates (what everyone trusts)
# OUT/governance.p7s                            the domain's rules, signed by the permissions CA
# OUT/<who>/cert.pem, key.pem, permissions.p7s  one identity per participant: sim, manager,
#                                               recorder, operator, robot_<id> for each id
# OUT/private/                                  the CAs' keys: keep them off the fleet's hosts
# Nothing here is committed; OUT is made fresh (it must not exist, or be empty).
# Keys are EC on the named curve prime256v1; subject names are "CN=<who>,O=echelon" (RFC 2253
# order, as the permissions documents must spell them).
set -euo pipefail
[ $# -ge 1 ] || { echo "usage: $0 OUT ROBOT_ID..." >&2; exit 2; }
out=$1
shift
for id in "$@"; do
  [[ "$id" =~ ^[0-9]{1,9}$ ]] || { echo "$0: robot id '$id' is not a number" >&2; exit 2; }
done
if [ -e "$out" ] && [ -n "$(ls -A "$out")" ]; then echo "$0: $out exists and is not empty" >&2; exit 2; fi
here=$(cd "$(dirname "$0")" && pwd)
days=${ECHELON_PKI_DAYS:-365}
mkdir -p "$out/private"
chmod 700 "$out/private"
out=$(cd "$out" && pwd)

key() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 -pkeyopt ec_param_enc:named_curve -out "$1" 2> /dev/null; chmod 600 "$1"; }
# The permissions CA signs documents itself (governance, permissions): it needs digitalSignature,
# or S/MIME verification fails ("unsuitable certificate purpose") and no participant is created.
for ca in identity permissions; do
  usage=keyCertSign,cRLSign
  [ $ca = permissions ] && usage=$usage,digitalSignature
  key "$out/private/${ca}_ca_key.pem"
  openssl req -x509 -new -key "$out/private/${ca}_ca_key.pem" -sha256 -days "$((days * 2))" \
    -subj "/O=echelon/CN=echelon ${ca} CA" -addext "basicConstraints=critical,CA:TRUE" \
    -addext "keyUsage=critical,$usage" -out "$out/${ca}_ca.pem"
done
sign() {  # an XML document, signed by the permissions CA (S/MIME, clear text)
  openssl smime -sign -text -in "$1" -out "$2" -signer "$out/permissions_ca.pem" \
    -inkey "$out/private/permissions_ca_key.pem"
}
sign "$here/governance.xml" "$out/governance.p7s"

identities=(sim manager recorder operator)
for id in "$@"; do identities+=("robot_$id"); done
not_before=$(date -u +%Y-%m-%dT%H:%M:%S)
not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)
for who in "${identities[@]}"; do
  mkdir -p "$out/$who"
  key "$out/$who/key.pem"
  openssl req -new -key "$out/$who/key.pem" -subj "/O=echelon/CN=$who" -out "$out/private/$who.csr"
  openssl x509 -req -in "$out/private/$who.csr" -CA "$out/identity_ca.pem" \
    -CAkey "$out/private/identity_ca_key.pem" -CAcreateserial -CAserial "$out/private/identity_ca.srl" \
    -sha256 -days "$days" -out "$out/$who/cert.pem" 2> /dev/null
  python3 "$here/permissions.py" "$who" "CN=$who,O=echelon" "$not_before" "$not_after" > "$out/$who/permissions.xml"
  sign "$out/$who/permissions.xml" "$out/$who/permissions.p7s"
done
echo "$out: CAs, governance, and ${#identities[@]} identities (${identities[*]})"
