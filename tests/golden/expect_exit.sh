#!/usr/bin/env bash
# Runs a command and passes only if it exits with CODE and its output (stdout and stderr) matches
# the extended regular expression PATTERN: what CTest's PASS_REGULAR_EXPRESSION cannot say (it
# ignores the exit code).
# Usage: expect_exit.sh CODE PATTERN COMMAND [ARG...]
set -uo pipefail
want=${1:?usage: expect_exit.sh CODE PATTERN COMMAND [ARG...]}
pattern=${2:?usage: expect_exit.sh CODE PATTERN COMMAND [ARG...]}
shift 2
out=$("$@" 2>&1)
status=$?
printf '%s\n' "$out"
[ "$status" -eq "$want" ] || { echo "expect_exit.sh: exit code $status, expected $want" >&2; exit 1; }
grep -E -q -- "$pattern" <<<"$out" || { echo "expect_exit.sh: the output does not match: $pattern" >&2; exit 1; }
