#!/usr/bin/env bash
# CTest mcap.run.paper: `surgauto run --mcap` writes OUT/run.mcap beside the session it recorded;
# the independent checker (check_mcap.mjs: @mcap/core, and @foxglove/schemas with ajv) reads it
# back, and its counts per channel equal what that session's records say (expect_counts.sh
# --world: the robot, the true scene every 20 ms, an image per full perception). Recording the
# world must not change the run: with GOLDEN, the session must be that golden session's bytes.
# Exit 77 (a CTest skip) without node or the checker.
# Usage: check_run.sh SURGAUTO CHECKER_DIR SCENARIO WORKDIR [GOLDEN_SESSION.zst]
set -euo pipefail
surgauto=$1 checker=$2 scenario=$3 work=$4 golden=${5:-}
if ! command -v node >/dev/null 2>&1; then
  echo "SKIP: node not found (the independent MCAP check needs Node and @mcap/core)"; exit 77
fi
if [ ! -d "$checker/node_modules/@mcap/core" ]; then
  echo "SKIP: @mcap/core not installed in $checker: run scripts/install-mcap-check.sh $(dirname "$checker")"; exit 77
fi
rm -rf "$work"
"$surgauto" run "$scenario" --out "$work" --quiet --mcap
[ -s "$work/run.mcap" ] || { echo "no run.mcap in $work"; exit 1; }
if [ -n "$golden" ]; then
  zstd -dcq "$golden" | cmp - "$work/session.txt" || { echo "the session run with --mcap differs from $golden"; exit 1; }
  echo "the session recorded with --mcap is the golden one, byte for byte"
fi
echo "run: $(stat -c %s "$work/run.mcap") bytes of MCAP"
# shellcheck disable=SC2046 # the options are words
node "$checker/check_mcap.mjs" "$work/run.mcap" $("$(dirname "$0")/expect_counts.sh" "$work/session.txt" --world)
