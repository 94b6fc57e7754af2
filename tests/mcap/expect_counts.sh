#!/usr/bin/env bash
# Prints the check_mcap.mjs options a file exported from SESSION (text, or .zst) must satisfy,
# counted here from the session's own records, not from the export:
#   /tf and /controller one per T record, /perception one per P record, /verdict one per V record;
#   a session with its controller's configuration (a `blob settings` line) is replayed by the export:
#   at least one /scene/potentials and one /scene/plan update;
#   with --world (a live run's file): /scene every 20 ms from 0 to the last tick, /tf also once per
#   such sample, /scene/robot once, and /camera/color, /camera/depth and /camera/calibration once
#   per full perception (a P record whose scene time is its own time).
# Usage: expect_counts.sh SESSION [--world]
set -euo pipefail
session=$1 world=${2:-}
text() { case $1 in *.zst) zstd -dcq "$1" ;; *) cat "$1" ;; esac; }
counts=$(text "$session" | awk '
  $1 == "T" { ++t; last = $2 }
  $1 == "P" { ++p; if ($3 == $4) ++full }
  $1 == "V" { ++v }
  $1 == "blob" && $2 == "settings" { blob = 1 }
  END { printf "%d %d %d %d %d %s\n", t, p, full, v, blob, (t ? last : 0) }')
read -r ticks percepts full verdicts settings last <<<"$counts"
expect="/tf=$ticks,/controller=$ticks,/perception=$percepts,/verdict=$verdicts"
at_least=""
[ "$settings" -eq 1 ] && at_least="/scene/potentials=1,/scene/plan=1"
period=""
if [ "$world" = "--world" ]; then
  samples=$(( last / 20000000 + 1 ))
  expect="/tf=$(( ticks + samples )),/controller=$ticks,/perception=$percepts,/verdict=$verdicts,/scene=$samples,/scene/robot=1"
  expect+=",/camera/color=$full,/camera/depth=$full,/camera/calibration=$full"
  period="--period /scene=20000000"
fi
echo "--expect $expect${at_least:+ --at-least $at_least} $period"
