"""`cmake --install` puts the module where Debian's python finds it under the prefix, and it imports
and works from there (outside the build tree)."""
import os
import subprocess
import sys

import pytest


def test_installed_module_imports_and_reads(tmp_path):
    build = os.environ.get("GAITCMP_BUILD_DIR")
    site = os.environ.get("GAITCMP_PYTHON_INSTALL_DIR")
    if not build or not site:
        pytest.skip("GAITCMP_BUILD_DIR / GAITCMP_PYTHON_INSTALL_DIR not set (run through ctest)")
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", build, "--prefix", prefix], check=True, capture_output=True)
    code = ("import gaitcmp, sys; t = gaitcmp.synth(cycles=3); "
            "gaitcmp.write_c3d(t, 'w.c3d'); u = gaitcmp.read_c3d('w.c3d'); "
            "assert (u.points == t.points).all() and gaitcmp.cycles(u)['cycles']; print(gaitcmp.__file__)")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(prefix / site)
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().startswith(str(prefix / site))
