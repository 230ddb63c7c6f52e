#!/usr/bin/env bash
# Configures and builds into build/ (or $BUILD_DIR). Builds are serialised with a lock because the
# machine has two cores: two concurrent builds would only slow each other down.
# Usage: build.sh [cmake -D options...] [--target T...]  (the -D options apply at the first configure)
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${BUILD_DIR:-build}
exec 9>/tmp/gaitcmp-build.lock
flock 9
config=() build=()
while [ $# -gt 0 ]; do
  case "$1" in
    --target) build+=("$1" "$2"); shift 2 ;;
    *) config+=("$1"); shift ;;
  esac
done
[ -f "$dir/CMakeCache.txt" ] || cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release "${config[@]}" >/dev/null
cmake --build "$dir" -j2 "${build[@]}"
