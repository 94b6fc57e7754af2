#!/usr/bin/env bash
# Runs the libFuzzer targets of a fuzz build (-DSURGAUTO_FUZZ=ON with clang) for SECONDS each.
#   scripts/fuzz.sh BUILD_DIR SECONDS [TARGET...]     (default: every target the build declares)
# Each target's seeds come from fixtures/ (read-only); new inputs go to BUILD_DIR/fuzz/corpus-<name>,
# crashes to BUILD_DIR/fuzz/artifacts-<name>/. Exits non-zero on the first target that fails.
# Sanitizer options are prefixed SURGAUTO_ in the environment: SURGAUTO_FUZZ_ARGS adds libFuzzer
# flags (e.g. "-jobs=2").
set -euo pipefail
build=${1:?usage: scripts/fuzz.sh BUILD_DIR SECONDS [TARGET...]}
seconds=${2:?usage: scripts/fuzz.sh BUILD_DIR SECONDS [TARGET...]}
shift 2
build=$(cd "$build" && pwd)
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for f in "$build"/fuzz/*.target; do
    [ -e "$f" ] && targets+=("$(basename "$f" .target)")
  done
fi
[ ${#targets[@]} -gt 0 ] || { echo "fuzz.sh: no fuzz targets in $build (configure with -DSURGAUTO_FUZZ=ON)" >&2; exit 1; }

for name in "${targets[@]}"; do
  manifest="$build/fuzz/$name.target"
  [ -f "$manifest" ] || { echo "fuzz.sh: $name: no $manifest" >&2; exit 1; }
  exe=$(sed -n 's/^exe=//p' "$manifest")
  dict=$(sed -n 's/^dict=//p' "$manifest")
  read -r -a corpus <<<"$(sed -n 's/^corpus=//p' "$manifest")"
  [ -x "$exe" ] || { echo "fuzz.sh: $name: $exe is not built" >&2; exit 1; }
  help=$("$exe" -help=1 2>&1 || true)
  if ! grep -q "To run fuzzing" <<<"$help"; then
    echo "fuzz.sh: $name was built without libFuzzer (configure with clang and -DSURGAUTO_FUZZ=ON)" >&2
    exit 1
  fi
  work="$build/fuzz/corpus-$name"
  artifacts="$build/fuzz/artifacts-$name/"
  mkdir -p "$work" "$artifacts"
  seed_dirs=()
  for c in "${corpus[@]}"; do  # libFuzzer reads directories: single seed files go into the work corpus
    if [ -d "$c" ]; then seed_dirs+=("$c"); else cp "$c" "$work/"; fi
  done
  args=(-max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$artifacts")
  [ -n "$dict" ] && args+=(-dict="$dict")
  # shellcheck disable=SC2206
  args+=(${SURGAUTO_FUZZ_ARGS:-})
  echo "fuzz.sh: $name for ${seconds}s"
  if ! "$exe" "${args[@]}" "$work" "${seed_dirs[@]}" >"$build/fuzz/$name.log" 2>&1; then
    tail -40 "$build/fuzz/$name.log" >&2
    echo "fuzz.sh: $name FAILED (log: $build/fuzz/$name.log, inputs: $artifacts)" >&2
    exit 1
  fi
  grep -E "^stat::number_of_executed_units|^Done" "$build/fuzz/$name.log" | sed "s/^/fuzz.sh: $name: /" || true
done
echo "fuzz.sh: ${#targets[@]} target(s) ran ${seconds}s each without a failure"
echo "fuzz: ${#targets[@]} passed, 0 failed"
