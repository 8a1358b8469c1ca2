#!/usr/bin/env bash
# Every C++ file of the project is as clang-format (.clang-format) writes it: run
# `git ls-files '*.cpp' '*.hpp' '*.h' | xargs clang-format -i` before committing.
set -euo pipefail
cd "$1"
mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h')
[ ${#files[@]} -gt 100 ] || { echo "only ${#files[@]} C++ files found: not the project's tree?"; exit 1; }
# One clang-format for every file; each difference is reported as FILE:LINE:COL: error: ...
if ! report=$(clang-format --dry-run --Werror "${files[@]}" 2>&1); then
  echo "not formatted (clang-format -i them):"
  grep -o '^[^:]*:[0-9]*:[0-9]*: error' <<< "$report" | cut -d: -f1 | sort -u
  head -20 <<< "$report"
  exit 1
fi
echo "${#files[@]} files formatted"
