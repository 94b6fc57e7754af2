#!/usr/bin/env bash
# CTest mcap.export.<name>: exports a recorded session (and its outputs) as MCAP, then reads it
# back with the independent checker (check_mcap.mjs: @mcap/core, and @foxglove/schemas with ajv) and
# compares the message counts per channel with the session's own records, counted from its text
# (expect_counts.sh) Exit 77 (a CTest skip) without node or
# without the checker installed (scripts/install-mcap-check.sh BUILD_DIR).
# Usage: check_export.sh SURGAUTO CHECKER_DIR SESSION OUTPUTS WORKDIR
set -euo pipefail
surgauto=$1 checker=$2 session=$3 outputs=$4 work=$5
if ! command -v node >/dev/null 2>&1; then
  echo "SKIP: node not found (the independent MCAP check needs Node and @mcap/core)"; exit 77
fi
if [ ! -d "$checker/node_modules/@mcap/core" ]; then
  echo "SKIP: @mcap/core not installed in $checker: run scripts/install-mcap-check.sh $(dirname "$checker")"; exit 77
fi
mkdir -p "$work"
out=$work/$(basename "$session" .session.txt.zst).mcap
t0=$(date +%s%N)
"$surgauto" export "$session" --outputs "$outputs" --mcap "$out"
t1=$(date +%s%N)
echo "export took $(( (t1 - t0) / 1000000 )) ms, $(stat -c %s "$out") bytes"
# shellcheck disable=SC2046 # the options are words
node "$checker/check_mcap.mjs" "$out" $("$(dirname "$0")/expect_counts.sh" "$session")
