"""examples/dask_batch.py writes the same tables as `gaitcmp batch`, on Dask's local scheduler and
on a dask.distributed cluster (an in-process LocalCluster, reached through its address)."""
import importlib.util
import os
import sys

import pytest

from conftest import REPO, run_cli

pytest.importorskip("dask.bag")


@pytest.fixture(scope="module")
def dask_batch():
    spec = importlib.util.spec_from_file_location("dask_batch", REPO / "examples" / "dask_batch.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def same_tables(a, b):
    for name in ("cycles.csv", "trials.csv"):
        assert (a / name).read_bytes() == (b / name).read_bytes(), name


def test_dask_local_scheduler_equals_batch_on_shared_data(shared, gaitcmp_bin, dask_batch, tmp_path):
    run_cli(gaitcmp_bin, "batch", shared / "c3d", "-o", tmp_path / "batch", "--jobs", 2)
    n = dask_batch.run([str(shared / "c3d")], str(tmp_path / "dask"), local="processes", jobs=2)
    assert n > 40
    same_tables(tmp_path / "batch", tmp_path / "dask")
    assert (tmp_path / "batch" / "cycles.csv").read_text().count("\n") > 20


def test_dask_equals_batch_with_files_and_kinematic_events(shared, gaitcmp_bin, dask_batch, tmp_path):
    files = [str(shared / "c3d" / "pig" / f) for f in ("PiG_Motion-FlatFoot-One.c3d", "PiG_Motion3_FF.c3d")]
    files.append(str(shared / "c3d" / "others" / "Empty.c3d"))
    run_cli(gaitcmp_bin, "batch", *files, "-o", tmp_path / "batch", "--events", "kinematic")
    dask_batch.run(files, str(tmp_path / "dask"), source="kinematic", local="threads")
    same_tables(tmp_path / "batch", tmp_path / "dask")


@pytest.mark.filterwarnings("ignore::DeprecationWarning")  # tornado 6.2 in Debian's distributed 2022.12
def test_dask_distributed_client_runs_the_same_script(shared, gaitcmp_bin, dask_batch, tmp_path):
    distributed = pytest.importorskip("distributed")
    folder = shared / "c3d" / "pig"
    run_cli(gaitcmp_bin, "batch", folder, "-o", tmp_path / "batch")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None) as cluster:
        dask_batch.run([str(folder)], str(tmp_path / "dask"), scheduler=cluster.scheduler_address)
    same_tables(tmp_path / "batch", tmp_path / "dask")
