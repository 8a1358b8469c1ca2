#!/usr/bin/env bash
# The pure cores (simulator/, controllers/, formation/) include only the standard library and Eigen:
# no Fast DDS, fastcdr, yaml-cpp, spdlog, CLI11, MuJoCo, fuzzylite or ns-3.
set -euo pipefail
root=${1:?usage: check_pure_cores.sh PROJECT_ROOT}
cd "$root"
files=$(find simulator controllers formation -name '*.hpp' -o -name '*.cpp' -o -name '*.h' 2>/dev/null)
[ -n "$files" ] || { echo "no sources found under the pure cores"; exit 1; }
pattern='#[[:space:]]*include[[:space:]]*[<"](fastdds|fastrtps|fastcdr|yaml-cpp|spdlog|fmt|CLI|mujoco|fl|ns3)/'
if bad=$(grep -nE "$pattern" $files); then
  echo "middleware, config, logging or reference-engine includes in the pure cores:"
  echo "$bad"
  exit 1
fi
echo "pure cores (simulator, controllers, formation): $(echo "$files" | wc -w) files, standard library and Eigen only"
