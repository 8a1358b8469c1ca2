#!/usr/bin/env bash
# The pure cores (simulator/, controllers/, formation/, experiment/) include only the standard
# library and Eigen: no Fast DDS, fastcdr, yaml-cpp, spdlog, CLI11, MuJoCo, fuzzylite or ns-3. The
# agent's core (formation/) needs no simulator and no experiment: it sees only measurements.
set -euo pipefail
root=${1:?usage: check_pure_cores.sh PROJECT_ROOT}
cd "$root"
files=$(find simulator controllers formation experiment -name '*.hpp' -o -name '*.cpp' -o -name '*.h' 2>/dev/null)
[ -n "$files" ] || { echo "no sources found under the pure cores"; exit 1; }
pattern='#[[:space:]]*include[[:space:]]*[<"](fastdds|fastrtps|fastcdr|yaml-cpp|spdlog|fmt|CLI|mujoco|fl|ns3)/'
if bad=$(grep -nE "$pattern" $files); then
  echo "middleware, config, logging or reference-engine includes in the pure cores:"
  echo "$bad"
  exit 1
fi
if bad=$(grep -rnE '#[[:space:]]*include[[:space:]]*[<"]echelon/(simulator|experiment)/' formation ||
  grep -nE 'echelon_(simulator|experiment)' formation/CMakeLists.txt); then
  echo "the agent's core (formation/) includes the simulator or the experiment:"
  echo "$bad"
  exit 1
fi
echo "pure cores (simulator, controllers, formation, experiment): $(echo "$files" | wc -w) files, standard library and Eigen only"
