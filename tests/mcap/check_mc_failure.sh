#!/usr/bin/env bash
# CTest mcap.montecarlo.failure: a Monte Carlo episode that fails (a 1 s no-progress watchdog under
# a 5 s move to the start: a no_progress stop within the first second) leaves failures/episode-0.mcap
# beside its session, with the world the episode ran again to record (a failure's session must be
# the same bytes the second time); the independent checker (check_mcap.mjs: @mcap/core, and
# @foxglove/schemas with ajv) reads it back, and its counts per channel equal what that session's
# records say (expect_counts.sh --world). Exit 77 (a CTest skip) without node or the checker.
# Usage: check_mc_failure.sh SURGAUTO CHECKER_DIR WORKDIR
set -euo pipefail
surgauto=$1 checker=$2 work=$3
if ! command -v node >/dev/null 2>&1; then
  echo "SKIP: node not found (the independent MCAP check needs Node and @mcap/core)"; exit 77
fi
if [ ! -d "$checker/node_modules/@mcap/core" ]; then
  echo "SKIP: @mcap/core not installed in $checker: run scripts/install-mcap-check.sh $(dirname "$checker")"; exit 77
fi
rm -rf "$work"
status=0
"$surgauto" montecarlo --episodes 1 --seed 5 --quiet --set task.stall_timeout_ns=1000000000 --set motion.start_tau=5 \
  --out "$work" >/dev/null || status=$?
[ "$status" -eq 1 ] || { echo "the run should complete with its episode failed (exit 1), not exit $status"; exit 1; }
grep -q '"kind":"safe stop: no action began' "$work/episodes.jsonl" || { echo "not the no_progress stop:"; cat "$work/episodes.jsonl"; exit 1; }
f=$work/failures/episode-0
[ -s "$f.mcap" ] || { echo "no $f.mcap"; exit 1; }
[ "$(zstd -dcq "$f.session.txt.zst" | grep -c '^T ' || true)" -gt 0 ] || { echo "the failure's session has no tick"; exit 1; }
echo "failure: $(stat -c %s "$f.mcap") bytes of MCAP"
# shellcheck disable=SC2046 # the options are words
node "$checker/check_mcap.mjs" "$f.mcap" $("$(dirname "$0")/expect_counts.sh" "$f.session.txt.zst" --world)
