#!/usr/bin/env bash
# A command SIGKILLed inside scripts/netns-run (a test at its timeout) leaves nothing behind: the
# named namespaces it made for its hosts (scripts/netns-hosts) were in its own mount namespace
# and go with it. An EXIT trap, which a SIGKILL skips, is not what cleans them.
#   netns_cleanup.sh ROOT OUT
set -euo pipefail
root=$1 out=$2
rm -rf "$out" && mkdir -p "$out"
prefix=leak$$-
# A fresh namespace even inside the suite's own (ECHELON_IN_NETNS unset), in a session of its
# own so that the whole of it can be killed at once.
env -u ECHELON_IN_NETNS setsid "$root/scripts/netns-run" bash -c \
  '"$1/scripts/netns-hosts" up "$2" a b > /dev/null && ip netns list > "$3/inside.txt" && sleep 120' \
  sh "$root" "$prefix" "$out" &
leader=$!
for _ in $(seq 100); do [ -s "$out/inside.txt" ] && break; sleep 0.1; done
echo "inside:"; cat "$out/inside.txt"
grep -q "^${prefix}a" "$out/inside.txt"
grep -q "^${prefix}b" "$out/inside.txt"
kill -9 -- -"$leader"
wait "$leader" 2> /dev/null || true
# The kernel frees the namespaces once their last process is gone.
for _ in $(seq 50); do pgrep -s "$leader" > /dev/null || break; sleep 0.1; done
echo "outside:"; ip netns list
if ip netns list | grep -q "^$prefix"; then echo "the killed command's namespaces are still there"; exit 1; fi
if grep -q "/run/netns/$prefix" /proc/mounts; then echo "the killed command's namespace mounts are still there"; exit 1; fi
[ ! -e "/run/netns/${prefix}a" ] || { echo "/run/netns/${prefix}a is still there"; exit 1; }
echo "nothing left"
