#!/usr/bin/env bash
# Runs a command that must fail with exit status 2 and print every given message.
#   expect_errors.sh "MESSAGE" ... -- COMMAND ARGS...
set -uo pipefail
expected=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do expected+=("$1"); shift; done
shift
output=$("$@" 2>&1); status=$?
[ "$status" -eq 2 ] || { echo "exit status $status, expected 2"; echo "$output"; exit 1; }
for e in "${expected[@]}"; do
  grep -qF -- "$e" <<<"$output" || { echo "missing: $e"; echo "$output"; exit 1; }
done
echo "all ${#expected[@]} messages present"
