#!/usr/bin/env bash
# Over DDS against the fleet size (issue 16, docs/benchmarks.md "Against the fleet size"): for
# each N, the benchmark grid of bench/grid_scenario.sh (N robots, SECONDS of sim in lockstep)
# run once with `echelon run`, K robots' agents to a process. Prints one row per N: the time
# from launch until every robot is up (discovery), the control loop's median and p99, the
# lockstep speed, the robots' summed peak resident memory and per robot, their CPU; and
# appends it to OUT/scale-dds.csv. Every service waits up to 120 s for the others
# (--startup-timeout; 30 s is not enough for 64 robots on two cores). Enters a private network
# namespace itself.
#   tools/scale_dds.sh OUT SECONDS K N...      e.g. tools/scale_dds.sh /tmp/sd 4 1 4 16 32
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:?usage: scale_dds.sh OUT SECONDS K N...} seconds=${2:?sim seconds} k=${3:?agents per process}
shift 3
if [ "${ECHELON_IN_NETNS:-}" != 1 ]; then exec "$root/scripts/netns-run" "$0" "$out" "$seconds" "$k" "$@"; fi
echelon=${ECHELON:-$root/build/services/echelon}
mkdir -p "$out"
csv=$out/scale-dds.csv
[ -f "$csv" ] || echo "robots,per_process,seconds,up_s,loop_median_us,loop_p99_us,speed,robots_mb,per_robot_mb,robots_cpu_s" > "$csv"
echo "| robots | agents per process | up after (s) | loop median (us) | loop p99 (us) | x real time | robots' memory (MB) | per robot (MB) | robots' CPU (s) |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"
to_s() { local t=${1//[][]/}; awk -v t="$t" 'BEGIN { split(t, a, ":"); print a[1] * 3600 + a[2] * 60 + a[3] }'; }
for n in "$@"; do
  scenario=$("$root/bench/grid_scenario.sh" "$n" "$out/scenario-$n" "$seconds")
  log=$out/run-$n-k$k.log
  start=$(date +%H:%M:%S.%3N)
  "$echelon" --log-level info run "$scenario" --out "$out/run-$n-k$k" --domain 96 \
    --robots-per-process "$k" --startup-timeout 120 > "$log" 2>&1 || { echo "| $n | $k | failed: $log |"; continue; }
  # From the launch (its first 1.5 s probe the domain) until the simulator has every robot;
  # across midnight a day later.
  up=$(grep -m1 "robots up" "$log" | cut -c1-14 || true)
  up_s=$(awk -v a="$(to_s "$start")" -v b="$(to_s "$up")" \
    'BEGIN { d = b - a; if (d < 0) d += 86400; printf "%.1f", d }')
  # The loop's summary (none for a run of ten ticks or fewer) and the last "done" (a
  # restarted simulator says it again); the speed from the times it prints.
  loop=$(sed -n 's/.*control loop.*median \([0-9.]*\) us, p99 \([0-9.]*\) us.*/\1 \2/p' "$log" | tail -1)
  median=${loop% *} p99=${loop#* }
  speed=$(sed -n 's/.*done: \([0-9.]*\) s simulated in \([0-9.]*\) s.*/\1 \2/p' "$log" | tail -1 |
    awk '{printf "%.3g\n", '"$seconds"' / $2}')
  # Each robot process's last "robot(s) ...: peak resident memory M MB, CPU S s" (a restarted
  # one says it twice).
  read -r mb cpu < <(grep "peak resident" "$log" | grep -E "\] robots? " |
    sed 's/.*\] \(robots\{0,1\} [^:]*\): peak resident memory \([0-9.]*\) MB, CPU \([0-9.]*\) s.*/\1|\2 \3/' |
    awk -F'|' '{last[$1] = $2} END {for (w in last) {split(last[w], v, " "); m += v[1]; c += v[2]}
      printf "%.0f %.1f\n", m, c}')
  per=$(awk -v m="$mb" -v n="$n" 'BEGIN { printf "%.1f", m / n }')
  echo "| $n | $k | $up_s | $median | $p99 | $speed | $mb | $per | $cpu |"
  echo "$n,$k,$seconds,$up_s,$median,$p99,$speed,$mb,$per,$cpu" >> "$csv"
done
