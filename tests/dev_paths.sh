#!/usr/bin/env bash
# ./dev's build directories (ctest -R dev.paths): BUILD_DIR absolute is taken as it is, relative
# from the checkout, wherever ./dev is started; no mode joins the checkout to BUILD_DIR again.
# Usage: dev_paths.sh CHECKOUT
set -euo pipefail
checkout=$(cd "${1:?usage: dev_paths.sh CHECKOUT}" && pwd)
fail() { echo "dev_paths: $*" >&2; exit 1; }
expect() {  # expect BUILD_DIR_VALUE WANT: ./dev paths from / with that BUILD_DIR gives WANT
  local got
  if [ -n "$1" ]; then got=$(cd / && BUILD_DIR=$1 "$checkout/dev" paths); else got=$(cd / && env -u BUILD_DIR "$checkout/dev" paths); fi
  local want
  want=$(printf 'build %s\nclang %s\ntsan %s\nsurgauto %s' "$2" "$2-clang" "$2-tsan" "$2/harness/surgauto")
  [ "$got" = "$want" ] || fail "BUILD_DIR='$1': got
$got
want
$want"
}
expect "" "$checkout/build"
expect "/some/dir" "/some/dir"
expect "/tmp/with space/b" "/tmp/with space/b"
expect "rel/b" "$checkout/rel/b"
expect "../sibling" "$checkout/../sibling"
# Every use of a build directory in ./dev goes through the resolved variables.
if grep -n -E '\$here/\$\{?(BUILD_DIR|CLANG_DIR|TSAN_DIR)' "$checkout/dev"; then
  fail "./dev joins the checkout to a build directory that is already absolute"
fi
echo "dev paths: absolute and relative BUILD_DIR resolve alike"
