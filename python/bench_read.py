#!/usr/bin/python3
"""gaitcmp.read_c3d from Python against the C++ benchmark of the same read (docs/python.md, "Benchmarks").

    PYTHONPATH=build/python /usr/bin/python3 python/bench_read.py [--bench build/bench/bench_read_c3d] [--large]

Runs `bench_read_c3d --benchmark_filter=read_file/<file>` (Google Benchmark: whole read_c3d(path), warm
allocator) and times gaitcmp.read_c3d(path) the same way from Python (the result dropped at once, so
each read reuses the memory freed by the previous one, as in the C++ loop), plus the numpy views
(points, valid, analogs), which must cost nothing. The overhead compares the fastest C++ round with
the fastest Python round of either variant. C++ and Python run in interleaved rounds and the
fastest round of each is kept (the machine is shared: other processes only ever slow a round down),
both pinned to the same CPU (--cpu).
Prints MB/s, ms per read and the overhead of Python over C++; the target is at most 10 %. --large adds the generated 384 MB file the C++
benchmark writes to the temp folder.
"""
import argparse
import json
import os
import pathlib
import subprocess
import sys
import tempfile
import time

import gaitcmp

REPO = pathlib.Path(__file__).resolve().parents[1]


def shared_pig():
    root = os.environ.get("GAITCMP_SHARED_DATA") or str(REPO / ".." / "shared" / "data")
    return pathlib.Path(root) / "c3d" / "pig" / "PiG_Motion-FlatFoot-Full.c3d"


def cpp_ms(bench, name, seconds):
    """The C++ benchmark's real and CPU time per read over >= `seconds`, in ms."""
    out = subprocess.run([bench, f"--benchmark_filter=^read_file/{name}(/|$)", "--benchmark_format=json",
                          f"--benchmark_min_time={seconds}"], capture_output=True, text=True, check=True).stdout
    b = json.loads(out)["benchmarks"][0]
    scale = {"ms": 1.0, "us": 1e-3, "ns": 1e-6, "s": 1e3}[b.get("time_unit", "ns")]
    return b["real_time"] * scale, b["cpu_time"] * scale


def python_ms(path, seconds, views):
    """Real and CPU time per read over >= `seconds`, in ms."""
    path = str(path)
    gaitcmp.read_c3d(path)  # warm the page cache and the allocator, as the C++ benchmark's warm-up does
    n, start, cpu_start = 0, time.perf_counter(), time.process_time()
    while True:
        if views:
            t = gaitcmp.read_c3d(path)
            t.points, t.valid, t.analogs  # noqa: B018 - views, no copy
            del t
        else:
            gaitcmp.read_c3d(path)
        n += 1
        elapsed = time.perf_counter() - start
        if elapsed >= seconds:
            return elapsed / n * 1e3, (time.process_time() - cpu_start) / n * 1e3


def best(a, b):
    return (min(a[0], b[0]), min(a[1], b[1]))


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--bench", default=os.environ.get("GAITCMP_BENCH_READ", str(REPO / "build" / "bench" / "bench_read_c3d")))
    p.add_argument("--large", action="store_true", help="also the generated 200 markers x 100 000 frames file")
    p.add_argument("--repetitions", type=int, default=5)
    p.add_argument("--cpu", type=int, default=(os.cpu_count() or 1) - 1,
                   help="run both sides on this CPU (the C++ benchmark inherits the affinity); -1: not pinned")
    a = p.parse_args()
    if a.cpu >= 0:
        # On a shared 2-core machine a process that migrates between cores (or shares one with a
        # compiler) loses more than the binding costs: both sides run pinned to the same core.
        os.sched_setaffinity(0, {a.cpu})
    cases = [("pig_full", shared_pig(), 0.5)]
    if a.large:
        cases.append(("large_200x100000", pathlib.Path(tempfile.gettempdir()) / "gaitcmp-bench-200x100000.c3d", 3.0))
    print(f"pinned to CPU {a.cpu}" if a.cpu >= 0 else "not pinned")
    print(f"{'file':<18} {'MB':>7} {'C++ ms':>13} {'Python ms':>13} {'+views ms':>13} {'overhead':>15}")
    print(f"{'':<18} {'':>7} {'real / CPU':>13} {'real / CPU':>13} {'real / CPU':>13} {'real / CPU':>15}")
    worst = 0.0
    for name, path, seconds in cases:
        # Interleaved rounds, the fastest of each side kept: the machine is shared, and another process
        # can only make a round slower, never faster. CPU time is the steadier figure under load.
        inf = (float("inf"), float("inf"))
        cpp = py = pyv = inf
        for _ in range(a.repetitions):
            cpp = best(cpp, cpp_ms(a.bench, name, seconds))  # the C++ benchmark writes the large file when missing
            if not path.exists():
                print(f"{name}: {path} missing", file=sys.stderr)
                return 2
            py = best(py, python_ms(path, seconds, views=False))
            pyv = best(pyv, python_ms(path, seconds, views=True))
        mb = path.stat().st_size / 1e6
        # Both Python variants do the whole read (the views add ~1 us), so the fastest Python round of
        # either bounds the cost of a read from Python, as the fastest C++ round does for C++.
        over_real = (min(py[0], pyv[0]) / cpp[0] - 1) * 100
        over_cpu = (min(py[1], pyv[1]) / cpp[1] - 1) * 100
        worst = max(worst, over_cpu)
        ratio = min(py[1], pyv[1]) / cpp[1]
        print(f"{name:<18} {mb:>7.2f} {cpp[0]:>6.3f} /{cpp[1]:>6.3f} {py[0]:>6.3f} /{py[1]:>6.3f} "
              f"{pyv[0]:>6.3f} /{pyv[1]:>6.3f} {over_real:>6.1f}% / {over_cpu:>5.1f}%  (CPU ratio {ratio:.3f})")
    print(f"worst CPU-time overhead of Python over C++: {worst:.1f}% (target <= 10%): {'met' if worst <= 10 else 'NOT met'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
