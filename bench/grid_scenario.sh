#!/usr/bin/env bash
# A benchmark fleet of N robots: a star of followers on a grid behind a straight leader, in
# lockstep for SECONDS (default 10 s at 50 Hz). Writes DIR/bench-N.yaml and its shape
# DIR/shapes-N/grid.yaml; prints the scenario's path.
#   bench/grid_scenario.sh N DIR [SECONDS]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
n=$1 dir=$2 seconds=${3:-10}
followers=$((n - 1))
mkdir -p "$dir/shapes-$n"
{
  echo "name: grid"
  echo "description: benchmark grid"
  echo "slots:"
  for i in $(seq 1 $followers); do
    row=$(( (i - 1) / 8 + 1 )) col=$(( (i - 1) % 8 - 4 ))
    python3 -c "import math; x=-3.5*$row; y=3.5*$col; print('  - {reference: leader, distance_m: %.6f, angle_deg: %.6f}' % (math.hypot(x, y), math.degrees(math.atan2(y, x))))"
  done
} > "$dir/shapes-$n/grid.yaml"
{
  echo "name: bench-$n"
  echo "duration_s: $seconds"
  echo "seed: 1"
  echo "timing: {mode: lockstep, control_period_s: 0.02, physics_substeps: 20}"
  echo "robot_model: $root/config/robots/table1.yaml"
  echo "controllers: $root/config/controllers.yaml"
  echo "formation: {shapes_dir: $dir/shapes-$n, initial: grid}"
  echo "leader: {id: 0, path: {geometry: {kind: line, length_m: 100}, speed: [[0, 0], [2, 0.5]]}}"
  echo "followers:"
  for i in $(seq 1 $followers); do echo "  - {id: $i, controller: fuzzy}"; done
  echo "initial_poses: {random: {radius_m: 0.5, min_separation_m: 0.5}}"
} > "$dir/bench-$n.yaml"
echo "$dir/bench-$n.yaml"
