#!/usr/bin/env bash
# Configures and builds into build/ (or $BUILD_DIR). Builds are serialised with a lock because the
# machine has two cores: two concurrent builds would only slow each other down.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${BUILD_DIR:-build}
exec 9>/tmp/gaitcmp-build.lock
flock 9
[ -f "$dir/CMakeCache.txt" ] || cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$dir" -j2
