#!/usr/bin/env bash
# The short fuzz runs alone: every libFuzzer target's CTest test <name>.fuzz_smoke in the clang
# sanitizer build of ./dev test (BUILD_DIR-clang, default build-clang), which must be built.
# ./dev test runs them with the rest of that build's suite; this is for running them by hand.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${FUZZ_SMOKE_BUILD_DIR:-${BUILD_DIR:-build}-clang}
[ -f "$BUILD/CTestTestfile.cmake" ] || { echo "fuzz-smoke.sh: no clang build in $BUILD (run ./dev test first)" >&2; exit 1; }
ctest --test-dir "$BUILD" -j "${JOBS:-2}" --output-on-failure -L fuzz_smoke "$@"
