#!/usr/bin/env bash
# The short fuzz run of the test suite (./dev test): a clang libFuzzer build of only core and the
# knowledge adapter in build-fuzz (other adapters and benchmarks off; the harness stays configured
# because other areas' tests refer to its target, but it is not built), then every fuzz
# target for FUZZ_SMOKE_SECONDS (default 10) each. Fails on any crash, sanitizer report or
# invariant violation. Needs clang and libclang-rt (scripts/install-deps.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${FUZZ_SMOKE_BUILD_DIR:-build-fuzz}
SECONDS_EACH=${FUZZ_SMOKE_SECONDS:-10}
JOBS=${JOBS:-2}
targets=(fuzz_rules fuzz_ontology)
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
CC=clang CXX=clang++ cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DSURGAUTO_FUZZ=ON \
  -DCMAKE_C_FLAGS_RELEASE=-O0 -DCMAKE_CXX_FLAGS_RELEASE=-O0 \
  -DSURGAUTO_WITH_KNOWLEDGE=ON -DSURGAUTO_WITH_ROBOT=OFF -DSURGAUTO_WITH_CAMERA=OFF \
  -DSURGAUTO_BUILD_BENCHMARKS=OFF \
  -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" >"$BUILD.configure.log" 2>&1 ||
  { cat "$BUILD.configure.log"; exit 1; }
cmake --build "$BUILD" -j "$JOBS" --target "${targets[@]}" >"$BUILD/fuzz-smoke-build.log" 2>&1 ||
  { tail -40 "$BUILD/fuzz-smoke-build.log"; exit 1; }
scripts/fuzz.sh "$BUILD" "$SECONDS_EACH" "${targets[@]}"
