#!/usr/bin/env bash
# Batch throughput (docs/python.md, "Benchmarks"): trials per second of `gaitcmp batch` with 1 and 2
# jobs on the shared data and on N trials generated with `gaitcmp synth` (default 10 000, in
# $TMPDIR, never in the repository), and of examples/dask_batch.py on the same files.
#   python/bench_batch.sh [N]        (GAITCMP_BIN, GAITCMP_SHARED_DATA, BENCH_DIR override the defaults)
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-10000}
# Snapshots of the CLI and the module: the shared build folder may be relinked while this runs.
snap=$(mktemp -d)
trap 'rm -rf "$snap"' EXIT
cp "${GAITCMP_BIN:-build/gaitcmp}" "$snap/gaitcmp"
cp build/python/gaitcmp*.so "$snap/"
bin=$snap/gaitcmp
shared=${GAITCMP_SHARED_DATA:-$(pwd)/../shared/data}
dir=${BENCH_DIR:-${TMPDIR:-/tmp}/gaitcmp-synth-$n}
out=${TMPDIR:-/tmp}/gaitcmp-bench-batch
py=/usr/bin/python3
export PYTHONPATH=$snap${PYTHONPATH:+:$PYTHONPATH}

now() { date +%s.%N; }
rate() { awk -v n="$1" -v s="$2" -v e="$3" 'BEGIN { printf "%.2f s, %.0f trials/s", e - s, n / (e - s) }'; }

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); load average $(cut -d' ' -f1-3 /proc/loadavg)"

if [ -d "$shared/c3d" ]; then
  files=$(find "$shared/c3d" -iname '*.c3d' | wc -l)
  for jobs in 1 2; do
    s=$(now); for _ in 1 2 3 4 5 6 7 8 9 10; do "$bin" batch "$shared/c3d" -o "$out-shared" --jobs $jobs >/dev/null; done; e=$(now)
    echo "shared data ($files files) x 10, batch --jobs $jobs: $(rate $((files * 10)) "$s" "$e")"
  done
fi

if [ ! -f "$dir/.complete" ]; then
  rm -rf "$dir"
  s=$(now)
  # 100 folders of up to 100 trials; every trial its own seed, typical trial-to-trial variation.
  seq 1 "$n" | xargs -P "$(nproc)" -I{} sh -c 'd='"$dir"'/d$(( {} / 100 )); mkdir -p "$d"; '"$bin"' synth -o "$d/t{}.c3d" --seed {} --variation 1 >/dev/null'
  e=$(now)
  touch "$dir/.complete"
  echo "generated $n trials with gaitcmp synth ($(nproc) at a time): $(rate "$n" "$s" "$e") ($(du -sh "$dir" | cut -f1))"
fi

# --events auto takes the trials' own events (synth writes them); kinematic detects them from the
# markers. Rounds interleave 1 and 2 jobs and the fastest of $rounds is kept: the machine is shared,
# and another process can only slow a round down. CPU time (user + sys) is printed beside.
rounds=${ROUNDS:-3}
for events in auto kinematic; do
  for jobs in 1 2; do best[$jobs]=999999; cpu[$jobs]=0; done
  for _ in $(seq "$rounds"); do
    for jobs in 1 2; do
      t=$( { /usr/bin/time -f "%e %U %S" "$bin" batch "$dir" -o "$out-$events-$jobs" --jobs $jobs --events $events >/dev/null; } 2>&1 | tail -1)
      read -r wall user sys <<< "$t"
      if awk -v a="$wall" -v b="${best[$jobs]}" 'BEGIN { exit !(a < b) }'; then
        best[$jobs]=$wall; cpu[$jobs]=$(awk -v u="$user" -v s="$sys" 'BEGIN { print u + s }')
      fi
    done
  done
  for jobs in 1 2; do
    echo "batch --events $events --jobs $jobs, $n synthetic trials: $(rate "$n" 0 "${best[$jobs]}") (best of $rounds; CPU ${cpu[$jobs]} s); $(($(wc -l < "$out-$events-$jobs/cycles.csv") - 1)) cycles"
  done
  awk -v a="${best[1]}" -v b="${best[2]}" 'BEGIN { printf "  speed-up 1 -> 2 jobs: %.2fx\n", a / b }'
  cmp "$out-$events-1/cycles.csv" "$out-$events-2/cycles.csv" && cmp "$out-$events-1/trials.csv" "$out-$events-2/trials.csv" &&
    echo "  jobs 1 and 2: identical tables"
done
s=$(now); $py examples/dask_batch.py "$dir" -o "$out-dask" --jobs "$(nproc)" 2>/dev/null; e=$(now)
echo "examples/dask_batch.py (local processes), $n synthetic trials: $(rate "$n" "$s" "$e")"
echo "load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
cmp "$out-auto-1/cycles.csv" "$out-dask/cycles.csv" && cmp "$out-auto-1/trials.csv" "$out-dask/trials.csv" &&
  echo "  dask and batch: identical cycles.csv and trials.csv"
