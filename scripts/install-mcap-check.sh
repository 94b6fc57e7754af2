#!/usr/bin/env bash
# Installs the independent MCAP checker (tests/mcap: @mcap/core, fzstd, @foxglove/schemas and ajv from npm, the exact
# versions of tests/mcap/package-lock.json) into BUILD_DIR/mcap-check, where the CTest mcap.export.*
# finds it. Idempotent: nothing to do when the installed lock file is the same. Without npm, or
# when the registry cannot be reached, it says so and exits 0: those tests then report a skip.
# Usage: scripts/install-mcap-check.sh BUILD_DIR
set -euo pipefail
[ $# -eq 1 ] || { echo "usage: $0 BUILD_DIR" >&2; exit 2; }
src=$(cd "$(dirname "$0")/../tests/mcap" && pwd)
mkdir -p "$1/mcap-check"
dest=$(cd "$1/mcap-check" && pwd)
if ! command -v npm >/dev/null 2>&1 || ! command -v node >/dev/null 2>&1; then
  echo "install-mcap-check: npm or node not found: the MCAP checks (ctest -R mcap.export) will be skipped" >&2
  exit 0
fi
cp "$src/check_mcap.mjs" "$dest/"
if [ -d "$dest/node_modules/@mcap/core" ] && cmp -s "$src/package-lock.json" "$dest/package-lock.json"; then
  exit 0
fi
cp "$src/package.json" "$src/package-lock.json" "$dest/"
if ! (cd "$dest" && npm ci --no-audit --no-fund --loglevel=error >"$dest/npm.log" 2>&1); then
  echo "install-mcap-check: npm ci failed (see $dest/npm.log): the MCAP checks will be skipped" >&2
  rm -rf "$dest/node_modules"
  exit 0
fi
echo "install-mcap-check: @mcap/core installed in $dest" >&2
