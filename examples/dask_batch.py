#!/usr/bin/python3
"""`gaitcmp batch` through the Python module, as a dask.bag over files (docs/python.md, "Dask").

    dask_batch.py DIR|FILES... -o OUT [--events auto|file|kinematic] [--method coordinate|velocity]
                  [--scheduler ADDRESS | --local processes|threads|sync] [--jobs N]

writes OUT/cycles.csv and OUT/trials.csv, the same tables, byte for byte, as
`gaitcmp batch DIR -o OUT` (without --angles). The per-trial work is gaitcmp.read_c3d and
gaitcmp.cycles, and the cells are written by gaitcmp.csv_text / csv_number, the CLI's own writers.

Local run (default): Dask's local process pool. On a cluster: start `dask scheduler` on one machine
and `dask worker tcp://SCHEDULER:8786` on each of the others (each able to `import gaitcmp` and to
read the files at the same paths), then pass `--scheduler tcp://SCHEDULER:8786` (or set
GAITCMP_DASK_SCHEDULER): dask.distributed.Client(address) becomes the scheduler of bag.compute(),
and nothing else in the script changes.
"""
import argparse
import math
import os
import sys
import tempfile

import dask.bag as db

import gaitcmp

TRIALS_HEADER = ("file,status,error,point_rate_hz,frames,markers,analog_channels,events_source,"
                 "cycles_left,cycles_right,read_warnings,angles,warnings\n")
CYCLES_HEADER = ("file,side,cycle,start_frame,end_frame,foot_off_frame,duration_s,stance_pct,"
                 "cadence_steps_per_min,stride_length_mm,speed_m_s,double_support_pct\n")
NUMBER_FIELDS = ("duration_s", "stance_pct", "cadence_steps_per_min", "stride_length_mm", "speed_m_s",
                 "double_support_pct")


def find_files(inputs):
    """(path, name) of every C3D file, as `gaitcmp batch` lists them: folders searched recursively for
    .c3d in any case, other arguments taken as files; `name` is relative to the folder when a single
    folder is given. Sorted by name (UTF-8 byte order, as the C++ sort), without duplicates."""
    relative = len(inputs) == 1 and os.path.isdir(inputs[0])
    files = {}
    for arg in inputs:
        if not os.path.isdir(arg):
            files.setdefault(arg, arg)
            continue
        for root, dirs, names in os.walk(arg):
            dirs.sort()
            for n in names:
                path = os.path.join(root, n)
                if n.lower().endswith(".c3d") and os.path.isfile(path):
                    name = os.path.relpath(path, arg).replace(os.sep, "/") if relative else path
                    files.setdefault(name, path)
    return [(files[n], n) for n in sorted(files, key=lambda s: s.encode("utf-8", "surrogateescape"))]


def number(v):
    return gaitcmp.csv_number(math.nan if v is None else v)


def process(item, source="auto", method=None):
    """One file's rows: {'trial': trials.csv row, 'cycles': [cycles.csv rows]}. Never raises."""
    path, name = item
    cell = gaitcmp.csv_text(name)
    try:
        trial = gaitcmp.read_c3d(path)
    except Exception as e:  # noqa: BLE001 - a bad file is a row, as in gaitcmp batch
        return {"trial": f"{cell},unreadable,{gaitcmp.csv_text(str(e))},,,,,,,,,,\n", "cycles": []}
    status, error, rows, counts, warnings = "ok", "", [], {"Left": 0, "Right": 0}, ""
    try:
        doc = gaitcmp.cycles(trial, source=source, method=method)
        events_source = doc["events_source"]
        for c in doc["cycles"]:
            if not c["complete"]:
                continue
            counts[c["side"]] += 1
            off = "" if c["foot_off_frame"] is None else str(c["foot_off_frame"])
            rows.append(",".join([cell, c["side"], str(c["number"]), str(c["start_frame"]), str(c["end_frame"]), off]
                                 + [number(c[k]) for k in NUMBER_FIELDS]) + "\n")
        # The events' then the cycles', as gaitcmp batch: the reading warnings that open the
        # document are counted in read_warnings instead.
        warnings = " | ".join(doc["warnings"][len(trial.warnings):])
    except Exception as e:  # noqa: BLE001
        status, error = "no cycles", str(e)
        try:  # where the events came from, and their warnings, when the failure was in the cycles
            ev = gaitcmp.events(trial, source=source, method=method)
            events_source, warnings = ev["source"], " | ".join(ev["warnings"][len(trial.warnings):])
        except Exception:  # noqa: BLE001
            events_source = ""
    row = ",".join([cell, status, gaitcmp.csv_text(error), number(trial.point_rate), str(trial.frames),
                    str(len(trial.point_labels)), str(len(trial.analog_labels)), gaitcmp.csv_text(events_source),
                    str(counts["Left"]), str(counts["Right"]), str(len(trial.warnings)), "",
                    gaitcmp.csv_text(warnings)]) + "\n"
    return {"trial": row, "cycles": rows}


def write_atomic(path, text):
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(path), prefix=f".{os.path.basename(path)}.tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def run(inputs, out, source="auto", method=None, scheduler=None, local="processes", jobs=None):
    files = find_files(inputs)
    client = None
    if scheduler:
        from dask.distributed import Client  # python3-distributed
        client = Client(scheduler)  # from here on, compute() runs on the cluster
    try:
        bag = db.from_sequence(files, npartitions=max(1, min(len(files), 4 * (jobs or os.cpu_count() or 1))))
        work = bag.map(process, source=source, method=method)
        kwargs = {} if client else {"scheduler": local, "num_workers": jobs}
        results = work.compute(**kwargs) if files else []
    finally:
        if client:
            client.close()
    os.makedirs(out, exist_ok=True)
    write_atomic(os.path.join(out, "cycles.csv"), CYCLES_HEADER + "".join(r for res in results for r in res["cycles"]))
    write_atomic(os.path.join(out, "trials.csv"), TRIALS_HEADER + "".join(res["trial"] for res in results))
    return len(files)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("inputs", nargs="+", help="folders (searched recursively) and/or C3D files")
    p.add_argument("-o", "--output", required=True, help="output folder (cycles.csv, trials.csv)")
    p.add_argument("--events", default="auto", choices=["auto", "file", "kinematic"])
    p.add_argument("--method", default=None, choices=["coordinate", "velocity"],
                   help="the kinematic detector (default coordinate); not with --events file, as gaitcmp batch")
    p.add_argument("--scheduler", default=os.environ.get("GAITCMP_DASK_SCHEDULER"),
                   help="dask.distributed scheduler address, e.g. tcp://host:8786 (default: local)")
    p.add_argument("--local", default="processes", choices=["processes", "threads", "sync"],
                   help="local scheduler when no --scheduler is given")
    p.add_argument("-j", "--jobs", type=int, default=None, help="local workers (default: all cores)")
    a = p.parse_args(argv)
    n = run(a.inputs, a.output, a.events, a.method, a.scheduler, a.local, a.jobs)
    print(f"{n} files -> {a.output}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
