#!/usr/bin/env bash
# CTest mcap.run.paper: `surgauto run --mcap` writes OUT/run.mcap beside the session it recorded;
# the independent checker (check_mcap.mjs, @mcap/core) reads it back, and its counts per channel
# equal that session's records (/tf and /controller one per T record, /scene one per P record,
# /verdict one). Exit 77 (a CTest skip) without node or the checker.
# Usage: check_run.sh SURGAUTO CHECKER_DIR SCENARIO WORKDIR
set -euo pipefail
surgauto=$1 checker=$2 scenario=$3 work=$4
if ! command -v node >/dev/null 2>&1; then
  echo "SKIP: node not found (the independent MCAP check needs Node and @mcap/core)"; exit 77
fi
if [ ! -d "$checker/node_modules/@mcap/core" ]; then
  echo "SKIP: @mcap/core not installed in $checker: run scripts/install-mcap-check.sh $(dirname "$checker")"; exit 77
fi
rm -rf "$work"
"$surgauto" run "$scenario" --out "$work" --quiet --mcap
[ -s "$work/run.mcap" ] || { echo "no run.mcap in $work"; exit 1; }
ticks=$(grep -c '^T ' "$work/session.txt" || true)
percepts=$(grep -c '^P ' "$work/session.txt" || true)
echo "run: $ticks ticks, $percepts percepts, $(stat -c %s "$work/run.mcap") bytes of MCAP"
node "$checker/check_mcap.mjs" "$work/run.mcap" --expect "/tf=$ticks,/controller=$ticks,/scene=$percepts,/verdict=1"
