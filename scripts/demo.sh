#!/usr/bin/env bash
# README command 1: builds gaitcmp, writes two synthetic recordings of one "subject" (different seeds,
# a small trial-to-trial variation), compares them into demo-out/ and prints the report's path.
# When the shared data is present (../shared/data, or $GAITCMP_SHARED_DATA), it also compares two
# real Plug-in Gait recordings of two different subjects (PiG_Motion-FlatFoot-Full, 47.5 kg, vs -One,
# 66.5 kg) into demo-out/real/. It builds only the library and the command-line tool (no tests, no
# benchmarks, no Python module), in build-demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/deps.sh build
BUILD_DIR=build-demo ./scripts/build.sh -DGAITCMP_QUICK_BUILD=ON -DGAITCMP_BUILD_TESTS=OFF -DGAITCMP_BUILD_BENCH=OFF -DGAITCMP_PYTHON=OFF \
  --target gaitcmp_cli
bin=build-demo/gaitcmp
out=demo-out
inputs=build-demo/inputs
rm -rf "$out"
mkdir -p "$inputs"

echo "== two synthetic recordings of one subject =="
"$bin" synth -o "$inputs/subject-trial1.c3d" --seed 1 --variation 0.5
"$bin" synth -o "$inputs/subject-trial2.c3d" --seed 2 --variation 0.5
echo "== gaitcmp compare (the paper's method: middle cycle of each side, time scaling) =="
"$bin" compare "$inputs/subject-trial1.c3d" "$inputs/subject-trial2.c3d" -o "$out"

shared=${GAITCMP_SHARED_DATA:-../shared/data}
real_a=$shared/c3d/pig/PiG_Motion-FlatFoot-Full.c3d
real_b=$shared/c3d/pig/PiG_Motion-FlatFoot-One.c3d
if [ -f "$real_a" ] && [ -f "$real_b" ]; then
  echo "== two real recordings of two subjects (shared data) =="
  # The files' own warnings (duplicated subject parameters) are not the demo's subject.
  "$bin" compare "$real_a" "$real_b" -o "$out/real" 2> >(grep -v "appears twice" >&2)
  echo "real-data report: $(pwd)/$out/real/report.html"
fi
echo "report: $(pwd)/$out/report.html"
