#!/usr/bin/env bash
# Runs the benchmarks and prints what they measured, the throughput, the ratios to the plain read,
# peak memory of a whole-file read (from /usr/bin/time -v), and the machine they ran on.
# Usage: bench/run.sh [--quick]
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/deps.sh test
BUILD_DIR=build ./scripts/build.sh >/dev/null
command -v /usr/bin/time >/dev/null || { echo "bench/run.sh: /usr/bin/time missing (apt-get install time)"; exit 1; }
min=2.0
[ "${1:-}" = "--quick" ] && min=0.3

echo "== machine =="
echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //') x $(nproc)"
echo "memory: $(awk '/MemTotal/ {printf "%.1f GiB", $2/1048576}' /proc/meminfo); kernel $(uname -r); THP $(cat /sys/kernel/mm/transparent_hugepage/enabled 2>/dev/null || echo n/a)"
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"

json=$(mktemp)
for b in build/bench/bench_*; do
  [ -x "$b" ] || continue
  echo "== $(basename "$b") =="
  "$b" --benchmark_min_time="$min" --benchmark_format=json --benchmark_out="$json.$(basename "$b")" --benchmark_out_format=json >/dev/null 2>&1 || true
  python3 - "$json.$(basename "$b")" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
rows = {b["name"]: b for b in d["benchmarks"] if b.get("run_type", "iteration") == "iteration"}
ctx = d.get("context", {})
if ctx.get("measures"): print("measures:", ctx["measures"])
for name, b in rows.items():
    rate = b.get("bytes_per_second")
    extra = []
    if rate: extra.append(f"{rate/1e6:9.1f} MB/s")
    std = {"name", "run_name", "run_type", "repetitions", "repetition_index", "threads", "iterations", "real_time",
           "cpu_time", "time_unit", "bytes_per_second", "family_index", "per_family_instance_index", "aggregate_name", "label"}
    for k, v in b.items():
        if k not in std and isinstance(v, (int, float)):
            extra.append(f"{k}={v/1e6:.3f}M" if v >= 1e5 else f"{k}={v:.3f}")
    print(f"  {name:55s} {b['real_time']:10.3f} {b['time_unit']}  " + "  ".join(extra))
# Ratios of read to the plain read of the same bytes (the floor).
for case in sorted({n.split('/')[1] for n in rows if n.count('/') >= 1}):
    plain = next((b for n, b in rows.items() if n.startswith("plain_read/" + case)), None)
    if not plain: continue
    for kind in ("read_file", "read_file_cold", "decode_only"):
        b = next((b for n, b in rows.items() if n.startswith(kind + "/" + case + "/") or n == kind + "/" + case), None)
        if b: print(f"  ratio {kind}/plain_read for {case}: {b['real_time']/plain['real_time']:.2f}x")
PY
done

big=/tmp/gaitcmp-bench-200x100000.c3d
if [ -f "$big" ]; then
  echo "== peak memory of 'gaitcmp inspect' on the 200 x 100000 file =="
  out=$(/usr/bin/time -v build/gaitcmp inspect "$big" 2>&1 >/dev/null)
  rss_kb=$(echo "$out" | awk -F: '/Maximum resident set size/ {gsub(/ /,"",$2); print $2}')
  size=$(stat -c %s "$big")
  # Decoded size: 12 B coordinates + 1 B validity + 4 B residual + 1 B camera mask per sample, 4 B per analog sample.
  decoded=$(( 200*100000*18 + 16*10*100000*4 ))
  python3 -c "
rss=$rss_kb*1024; S=$size; D=$decoded
print(f'  file S = {S/1e6:.1f} MB, decoded D = {D/1e6:.1f} MB, peak RSS = {rss/1e6:.1f} MB')
print(f'  budget 1.2 x D + S = {(1.2*D+S)/1e6:.1f} MB -> {\"within\" if rss <= 1.2*D+S else \"OVER\"} budget ({rss/(1.2*D+S):.2f} of it)')"
fi
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
