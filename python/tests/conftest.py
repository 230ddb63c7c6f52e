"""Shared fixtures of the gaitcmp Python tests (docs/python.md, "Tests").

The module comes from PYTHONPATH (build/python, set by ctest), the CLI from GAITCMP_BIN, the shared
C3D files from GAITCMP_SHARED_DATA (else the build's default, else ../shared/data beside the repo).
Tests that need the shared files are skipped with a message when they are absent.
"""
import json
import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(os.environ.get("GAITCMP_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


def _shared_dir():
    for candidate in (os.environ.get("GAITCMP_SHARED_DATA"), os.environ.get("GAITCMP_SHARED_DATA_DEFAULT"),
                      str(REPO / ".." / "shared" / "data")):
        if candidate and (pathlib.Path(candidate) / "c3d").is_dir():
            return pathlib.Path(candidate)
    return None


SHARED = _shared_dir()


@pytest.fixture(scope="session")
def shared():
    if SHARED is None:
        pytest.skip("shared C3D data not found (set GAITCMP_SHARED_DATA to the folder holding c3d/)")
    return SHARED


@pytest.fixture(scope="session")
def gaitcmp_bin():
    path = os.environ.get("GAITCMP_BIN", str(REPO / "build" / "gaitcmp"))
    if not os.access(path, os.X_OK):
        pytest.skip(f"gaitcmp CLI not found at {path} (set GAITCMP_BIN)")
    return path


def run_cli(binary, *args, check=True, cwd=None):
    """Runs the CLI (in cwd, if given); returns the CompletedProcess (text)."""
    proc = subprocess.run([binary, *map(str, args)], capture_output=True, text=True, cwd=cwd)
    if check and proc.returncode != 0:
        raise AssertionError(f"gaitcmp {' '.join(map(str, args))} failed ({proc.returncode}): {proc.stderr}")
    return proc


def cli_json(binary, *args):
    return json.loads(run_cli(binary, *args).stdout)


@pytest.fixture
def command_line_terms():
    """The module's messages worded as the CLI words them, for the length of one test."""
    import gaitcmp
    gaitcmp._set_message_terms("command_line")
    yield
    gaitcmp._set_message_terms("python")
