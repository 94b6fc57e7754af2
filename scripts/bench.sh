#!/usr/bin/env bash
# Runs every benchmark program (called by ./dev bench) and keeps their reports.
# Usage: scripts/bench.sh BUILD_DIR OUT_DIR [extra Google Benchmark flags]
set -euo pipefail
build=$1
out=$2
shift 2
mkdir -p "$out"
for b in "$build"/tests/bench_*; do
  [ -x "$b" ] || continue
  name=$(basename "$b")
  echo "== $name"
  "$b" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
    --benchmark_out="$out/$name.json" --benchmark_out_format=json "$@" | tee "$out/$name.txt"
done
