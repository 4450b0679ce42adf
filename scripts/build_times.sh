#!/usr/bin/env bash
# The figures of docs/build-times.md: a fresh clone of this checkout's HEAD,
# timed through the README's two commands' builds and an incremental
# rebuild, and the check that the test build rebuilds neither corral's
# library nor a dependency of the first build. Takes about 8 minutes on 2
# cores.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
git clone -q "$root" "$work/corral"
cd "$work/corral"
export CARGO_TARGET_DIR="$work/corral/target"
timed() {
  local started=$SECONDS
  "$@" > "$work/log" 2>&1
  echo "$((SECONDS - started)) s"
}
echo "first cargo build --release:        $(timed cargo build --release)"
grep Compiling "$work/log" | awk '{print $2}' | sort -u > "$work/first"
library=$(ls target/release/deps/libcorral-*.rlib)
built=$(stat -c %Y "$library")
echo "then cargo test --release --no-run: $(timed cargo test --release --no-run)"
if [ "$(stat -c %Y "$library")" != "$built" ]; then
  echo "the test build compiled corral's library again"
  exit 1
fi
grep Compiling "$work/log" | awk '{print $2}' | sort -u > "$work/second"
echo "then the tests, cargo test --release: $(timed cargo test --release)"
touch src/lib.rs
echo "incremental build after a touch:    $(timed cargo build --release)"
echo "cargo doc --release --no-deps:      $(timed cargo doc --release --no-deps -p corral)"
# fnv and itertools: built for procedural macros (host, unoptimised) by the
# first build and for the tests (optimised) by the second.
again=$(comm -12 "$work/first" "$work/second" | grep -v -x -e corral -e fnv -e itertools || true)
if [ -n "$again" ]; then
  echo "built twice: $again"
  exit 1
fi
echo "no dependency of the first build was built again for the tests"
