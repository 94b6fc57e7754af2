#!/usr/bin/env bash
# The Monte Carlo as a tool (ctest -R montecarlo.tools): results do not depend on the worker count
# or on sharding; shards run on GNU parallel (two local job slots) and merge into the same report;
# a run killed part-way and resumed gives the same bytes as one run through.
# Usage: montecarlo_tools.sh SURGAUTO WORK_DIR
set -euo pipefail
exe=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
args=(--episodes 4 --seed 5 --quiet --no-failures)
strip() { grep -v '"wall_s"\|"jobs"\|"episodes_per_minute"' "$1"; }  # wall time and workers apart

# 1. One run through, two workers; the same with one worker.
"$exe" montecarlo "${args[@]}" --jobs 2 --out "$work/whole" >/dev/null || true
"$exe" montecarlo "${args[@]}" --jobs 1 --out "$work/one" >/dev/null || true
cmp "$work/whole/episodes.jsonl" "$work/one/episodes.jsonl"
diff <(strip "$work/whole/summary.json") <(strip "$work/one/summary.json")

# 2. Two shards on GNU parallel's two job slots, merged.
parallel --halt soon,fail=1 -j2 "$exe" montecarlo "${args[@]}" --jobs 1 --shard {}/2 --out "$work/shard{}" '>/dev/null || true' ::: 0 1
"$exe" montecarlo-merge "$work/shard0" "$work/shard1" --out "$work/merged" >/dev/null || true
cmp "$work/whole/episodes.jsonl" "$work/merged/episodes.jsonl"
diff <(strip "$work/whole/summary.json") <(strip "$work/merged/summary.json")

# 3. Killed once the first episode is on disk, then resumed with the same command.
"$exe" montecarlo "${args[@]}" --jobs 1 --out "$work/killed" >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  [ -s "$work/killed/episodes.jsonl" ] && break
  sleep 0.1
done
kill -KILL "$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
lines=$(wc -l <"$work/killed/episodes.jsonl")
[ "$lines" -ge 1 ] && [ "$lines" -lt 4 ] || { echo "expected a part-way run, found $lines episodes"; exit 1; }
if "$exe" montecarlo "${args[@]}" --jobs 1 --out "$work/killed" >/dev/null 2>&1; then
  echo "a second run without --resume must refuse the directory"; exit 1
fi
"$exe" montecarlo "${args[@]}" --jobs 1 --out "$work/killed" --resume >/dev/null || true
cmp "$work/whole/episodes.jsonl" "$work/killed/episodes.jsonl"
diff <(strip "$work/whole/summary.json") <(strip "$work/killed/summary.json")
echo "montecarlo tools: workers, shards on GNU parallel, merge and resume agree byte for byte"
