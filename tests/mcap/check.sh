#!/usr/bin/env bash
# Runs the independent MCAP check (check_mcap.mjs) on a results folder:
#   tests/mcap/check.sh RESULTS_DIR [--parts] [--expect-status TEXT]...
# Its npm packages are pinned in package-lock.json; `scripts/setup.sh test` installs them.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
if [ ! -d "$here/node_modules/@mcap/core" ]; then
  echo "check.sh: $here/node_modules is missing: scripts/setup.sh test installs it (npm ci --prefix tests/mcap)" >&2
  exit 1
fi
exec node "$here/check_mcap.mjs" "$@"
