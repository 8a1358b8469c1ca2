#!/bin/bash
# docs/scenario-keys.md is what `echelon keys` prints: the keys the parameter structs declare.
# Usage: check_scenario_keys.sh ECHELON SOURCE_DIR
set -euo pipefail
echelon=$1 root=$2
if ! diff -u "$root/docs/scenario-keys.md" <("$echelon" keys); then
  echo "docs/scenario-keys.md is stale: $echelon keys > docs/scenario-keys.md" >&2
  exit 1
fi
