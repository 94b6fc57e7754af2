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
args=(--episodes 2 --seed 5 --quiet --no-failures)  # 2 physics episodes (about 6 s each): one per worker and shard
strip() { grep -v '"wall_s"\|"jobs"\|"episodes_per_minute"' "$1"; }  # wall time and workers apart
# montecarlo and montecarlo-merge exit 0 when every episode succeeded and 1 (kExitTaskFailed) when
# the run completed with failed episodes (harness/src/cmd_loop.cpp: cmd_montecarlo, cmd_merge). Both
# are a completed run; anything else (2 usage, 3 input, 4 internal, 130 interrupted, 128+N a signal
# such as 139 for a segfault) fails the test.
completed() {  # completed COMMAND...: runs it (stdout dropped); fails unless it exits 0 or 1
  local status=0
  "$@" >/dev/null || status=$?
  case $status in
    0 | 1) ;;
    *) echo "montecarlo_tools: '$*' exited $status (a completed run exits 0 or 1)" >&2; exit 1 ;;
  esac
}

# 1. One run through, two workers; the same with one worker.
completed "$exe" montecarlo "${args[@]}" --jobs 2 --out "$work/whole"
completed "$exe" montecarlo "${args[@]}" --jobs 1 --out "$work/one"
cmp "$work/whole/episodes.jsonl" "$work/one/episodes.jsonl"
diff <(strip "$work/whole/summary.json") <(strip "$work/one/summary.json")

# 2. Two shards on GNU parallel's two job slots, merged.
# (a job fails, and with it parallel, unless the shard exits 0 or 1: the same rule as completed())
parallel --halt soon,fail=1 -j2 "$exe" montecarlo "${args[@]}" --jobs 1 --shard {}/2 --out "$work/shard{}" \
  '>/dev/null; s=$?; [ $s -le 1 ] || { echo "montecarlo_tools: shard {}/2 exited $s (a completed run exits 0 or 1)" >&2; exit 1; }' ::: 0 1
completed "$exe" montecarlo-merge "$work/shard0" "$work/shard1" --out "$work/merged"
cmp "$work/whole/episodes.jsonl" "$work/merged/episodes.jsonl"
diff <(strip "$work/whole/summary.json") <(strip "$work/merged/summary.json")

# 3. Killed once the first episode is on disk, then resumed with the same command.
"$exe" montecarlo "${args[@]}" --jobs 1 --out "$work/killed" >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  [ -s "$work/killed/episodes.jsonl" ] && break
  sleep 0.1
done
kill -KILL "$pid" 2>/dev/null || true  # it may have finished already: the episode count below says so
status=0
wait "$pid" 2>/dev/null || status=$?
# 137 (128 + SIGKILL) is our kill; 0 or 1 a run that finished first (refused below as not part-way);
# anything else is the run's own failure (a crash before the first episode was written, say).
case $status in
  137 | 0 | 1) ;;
  *) echo "montecarlo_tools: the run to be killed exited $status by itself" >&2; exit 1 ;;
esac
[ -s "$work/killed/episodes.jsonl" ] || { echo "montecarlo_tools: no episode written within 60 s"; exit 1; }
lines=$(wc -l <"$work/killed/episodes.jsonl")
[ "$lines" -eq 1 ] || { echo "expected a part-way run, found $lines episodes"; exit 1; }
# Without --resume the directory is refused as an input error (exit 3, kExitBadInput), nothing else.
status=0
"$exe" montecarlo "${args[@]}" --jobs 1 --out "$work/killed" >/dev/null 2>&1 || status=$?
[ "$status" -eq 3 ] || { echo "a second run without --resume must refuse the directory with exit code 3, got $status"; exit 1; }
completed "$exe" montecarlo "${args[@]}" --jobs 1 --out "$work/killed" --resume
cmp "$work/whole/episodes.jsonl" "$work/killed/episodes.jsonl"
diff <(strip "$work/whole/summary.json") <(strip "$work/killed/summary.json")
echo "montecarlo tools: workers, shards on GNU parallel, merge and resume agree byte for byte"
