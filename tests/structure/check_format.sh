#!/usr/bin/env bash
# Every C++ file of the project is as clang-format (.clang-format) writes it: run
# `git ls-files '*.cpp' '*.hpp' '*.h' | xargs clang-format -i` before committing.
set -euo pipefail
cd "$1"
mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h')
[ ${#files[@]} -gt 100 ] || { echo "only ${#files[@]} C++ files found: not the project's tree?"; exit 1; }
bad=()
for f in "${files[@]}"; do clang-format --dry-run --Werror "$f" > /dev/null 2>&1 || bad+=("$f"); done
if [ ${#bad[@]} -gt 0 ]; then
  echo "not formatted (clang-format -i them): ${bad[*]}"
  clang-format --dry-run "${bad[0]}" 2>&1 | head -20
  exit 1
fi
echo "${#files[@]} files formatted"
