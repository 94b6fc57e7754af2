#!/usr/bin/env bash
# CTest mcap.export.bad_input: `surgauto export` on a session cut inside a tick record, on a file
# that is not a session, on a missing file, on outputs cut inside a line and on another run's outputs exits 3 with
# one line naming the file (and the line).
# Usage: check_bad_input.sh SURGAUTO SESSION OUTPUTS WORKDIR
set -uo pipefail
surgauto=$1 session=$2 outputs=$3 work=$4
mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
expect() {  # expect NAME PATTERN COMMAND...: exit code 3 and stderr matching PATTERN
  local name=$1 pattern=$2
  shift 2
  "$@" 2>"$work/$name.err" >/dev/null
  local rc=$?
  [ $rc -eq 3 ] || fail "$name: exit code $rc, expected 3 ($(cat "$work/$name.err"))"
  grep -Eq "$pattern" "$work/$name.err" || fail "$name: the message '$(cat "$work/$name.err")' does not match '$pattern'"
  echo "$name: $(cat "$work/$name.err")"
}
# The session up to its fifth tick record, and that record cut short.
n=$(($(zstd -dcq "$session" | grep -n -m1 "^T " | cut -d: -f1) + 4))
zstd -dcq "$session" | head -n $((n - 1)) >"$work/cut.session.txt"
zstd -dcq "$session" | sed -n "${n}p" | cut -c1-40 >>"$work/cut.session.txt"
expect truncated_session "cut\.session\.txt:$n(:[0-9]+)?: .*record ends early" \
  "$surgauto" export "$work/cut.session.txt" --mcap "$work/cut.mcap"
printf 'not a session\n' >"$work/not.session.txt"
expect not_a_session "not\.session\.txt:1:1: not a surgauto session" "$surgauto" export "$work/not.session.txt" --mcap "$work/not.mcap"
expect missing_session "missing\.session\.txt" "$surgauto" export "$work/missing.session.txt" --mcap "$work/missing.mcap"
zstd -dcq "$outputs" | head -n 10 >"$work/cut.outputs.txt"
zstd -dcq "$outputs" | sed -n 11p | cut -c1-30 >>"$work/cut.outputs.txt"
expect truncated_outputs "cut\.outputs\.txt:11: .*fields" \
  "$surgauto" export "$session" --outputs "$work/cut.outputs.txt" --mcap "$work/cut2.mcap"
# Another run's outputs: not one line per tick of this session.
other=${outputs/paper./drop.}
expect other_outputs "drop\.outputs\.txt\.zst: has [0-9]+ output lines, the session [0-9]+ ticks" \
  "$surgauto" export "$session" --outputs "$other" --mcap "$work/other.mcap"
[ ! -e "$work/other.mcap" ] || fail "other_outputs: a half-written $work/other.mcap was left"
