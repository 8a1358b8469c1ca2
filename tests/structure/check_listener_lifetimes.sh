#!/usr/bin/env bash
# A listener must outlive the participant whose readers call it: Fast DDS runs listeners until
# the participant is deleted, and locals are destroyed in reverse order, so an Inbox declared
# after its function's Participant dies first. A late unmatch then writes into a dead frame
# (seen under ASan: the recorder's word inbox, on SIGHUP). This flags any such declaration.
set -euo pipefail
root=$1
bad=0
while IFS= read -r f; do
  # Per function (a line starting with a type and ending in '{' at column 0 starts one).
  out=$(awk '
    /^[A-Za-z].*\) *(const *)?\{ *$/ { participant = 0 }
    /^  dds::Participant [a-z_]+[({]/ { participant = NR }
    /^  (dds::)?Inbox<[^>]+> [a-z_]+;/ || /^  [A-Z][A-Za-z:]*(Board|Loop|Poses) [a-z_]+\(/ {
      if (participant) printf "%s:%d: a listener declared after the participant of line %d\n", FILENAME, NR, participant
    }' "$f")
  if [ -n "$out" ]; then echo "$out"; bad=1; fi
done < <(find "$root/services" -name '*.cpp')
[ $bad = 0 ] && echo "every listener is declared before its participant"
exit $bad
