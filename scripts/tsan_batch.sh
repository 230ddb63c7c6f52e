#!/usr/bin/env bash
# ThreadSanitizer check of `gaitcmp batch`, the one multi-threaded command: a TSan build of the CLI
# runs batch on 8 threads over synthetic trials (and the shared C3D files when present, broken ones
# included), stopping at the first data race; its tables must equal, byte for byte, those of the
# Release CLI on one thread.
# Usage: tsan_batch.sh RELEASE_GAITCMP [SHARED_C3D_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
release=$1
shared_c3d=${2:-}
BUILD_DIR=build-tsan ./scripts/build.sh -DGAITCMP_WERROR=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DGAITCMP_SANITIZE=thread -DGAITCMP_PYTHON=OFF -DGAITCMP_BUILD_BENCH=OFF -DGAITCMP_BUILD_TESTS=OFF \
  --target gaitcmp_cli
work=$(mktemp -d "${TMPDIR:-/tmp}/gaitcmp-tsan-XXXXXX")
trap 'rm -rf "$work"' EXIT
mkdir "$work/in"
for i in $(seq 1 40); do
  "$release" synth -o "$work/in/walk$i.c3d" --seed "$i" --variation 1 --cycles 3 >/dev/null
done
inputs=("$work/in")
[ -n "$shared_c3d" ] && [ -d "$shared_c3d" ] && inputs+=("$shared_c3d")
TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 \
  build-tsan/gaitcmp batch "${inputs[@]}" -o "$work/threads" -j 8 --events kinematic --angles
"$release" batch "${inputs[@]}" -o "$work/one" -j 1 --events kinematic --angles >/dev/null
diff -r "$work/one" "$work/threads" >/dev/null || { echo "tsan_batch: 8 threads and 1 thread differ" >&2; exit 1; }
echo "tsan_batch: no data race; 8 threads write the same tables as 1"
