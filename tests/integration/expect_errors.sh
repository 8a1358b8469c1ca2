#!/usr/bin/env bash
# Runs a command that must fail with exit status 2 and print every given message, each once
# (a problem reported twice is a defect too).
#   expect_errors.sh "MESSAGE" ... -- COMMAND ARGS...
set -uo pipefail
expected=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do expected+=("$1"); shift; done
shift
output=$("$@" 2>&1); status=$?
[ "$status" -eq 2 ] || { echo "exit status $status, expected 2"; echo "$output"; exit 1; }
for e in "${expected[@]}"; do
  n=$(grep -cF -- "$e" <<<"$output")
  [ "$n" -ge 1 ] || { echo "missing: $e"; echo "$output"; exit 1; }
  [ "$n" -eq 1 ] || { echo "printed $n times: $e"; echo "$output"; exit 1; }
done
echo "all ${#expected[@]} messages present"
