#!/usr/bin/env bash
# Builds a libFuzzer target with clang and runs it from the shared-file seed corpus.
# Usage: scripts/fuzz.sh [SECONDS] [TARGET]   (default 600 s, fuzz_read_c3d; fuzz_trial_pipeline runs
# the file on through force plates, events, cycles, angles and the model). Crashes land in
# build-fuzz/artifacts/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
target=${2:-fuzz_read_c3d}
# A unit slower than this is a hang. The pipeline looks markers up by role among up to 65535 labels,
# which under ASan at -O1 takes up to ~25 s on a 1.5 kB file declaring that many points (0.5 s in Release).
timeout=10
[ "$target" = fuzz_trial_pipeline ] && timeout=60
shared=${GAITCMP_SHARED_DATA:-$(pwd)/../shared/data}
./scripts/deps.sh build
[ -f build-fuzz/CMakeCache.txt ] || cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DGAITCMP_BUILD_FUZZ=ON -DGAITCMP_BUILD_TESTS=OFF -DGAITCMP_BUILD_BENCH=OFF >/dev/null
exec 9>/tmp/gaitcmp-build.lock
flock 9
cmake --build build-fuzz --target "$target" -j2
flock -u 9
mkdir -p build-fuzz/corpus build-fuzz/artifacts
while read -r f; do
  case "$f" in ''|'#'*) continue ;; esac
  [ -f "$shared/c3d/$f" ] && cp "$shared/c3d/$f" "build-fuzz/corpus/$(echo "$f" | tr '/' '_')"
done < fuzz/seeds.txt
cp fuzz/regressions/*.bin build-fuzz/corpus/ 2>/dev/null || true
mkdir -p "build-fuzz/corpus-$target"
./build-fuzz/fuzz/"$target" "build-fuzz/corpus-$target" build-fuzz/corpus -max_total_time="$seconds" -max_len=2000000 -rss_limit_mb=4096 \
  -timeout="$timeout" -artifact_prefix=build-fuzz/artifacts/ -print_final_stats=1
