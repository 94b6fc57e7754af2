#!/bin/sh
# dev_asan_exclude.sh SOURCE_DIR BUILD_DIR: ./dev's ASan exclusion (ASAN_EXCLUDE_DEFAULT) must be a
# regular expression CTest reads and that excludes what it names. An unbalanced parenthesis made
# CTest exclude nothing, silently: the ASan stage would have run every closed-loop test.
set -eu
src=$1 build=$2
re=$(sed -n "s/^ASAN_EXCLUDE_DEFAULT='\(.*\)'$/\1/p" "$src/dev")
[ -n "$re" ] || { echo "no ASAN_EXCLUDE_DEFAULT='...' line in $src/dev"; exit 1; }
all=$(ctest --test-dir "$build" -N | sed -n 's/^Total Tests: //p')
kept=$(ctest --test-dir "$build" -N -E "$re" | sed -n 's/^Total Tests: //p')
echo "tests: $all, kept under ASan: $kept"
[ "$kept" -lt "$all" ] || { echo "the exclusion excludes nothing (is the expression well formed?)"; exit 1; }
# What it names is gone, and what it keeps is there.
listed=$(ctest --test-dir "$build" -N -E "$re")
for gone in 'Paper/' 'regression\.' 'compilers\.run\.transfer$' 'physics\.determinism' 'Tasks/ExhaustiveTask\..*fls_peg_transfer'; do
  if printf '%s\n' "$listed" | grep -Eq "Test +#[0-9]+: $gone"; then echo "excluded under ASan but kept: $gone"; exit 1; fi
done
for kept_name in 'compilers\.run\.paper$' 'compilers\.replay\.transfer$' 'Tasks/ExhaustiveTask\..*peg_and_ring'; do
  if ! ctest --test-dir "$build" -N | grep -Eq "Test +#[0-9]+: $kept_name"; then continue; fi  # not built here
  printf '%s\n' "$listed" | grep -Eq "Test +#[0-9]+: $kept_name" || { echo "kept under ASan but excluded: $kept_name"; exit 1; }
done
