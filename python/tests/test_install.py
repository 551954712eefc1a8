"""`cmake --install` puts a working package below the install prefix: installs the python
component of this build tree into a temporary prefix and imports it from there with a fresh
/usr/bin/python3 (not the build tree's copy)."""

import os
import pathlib
import shutil
import subprocess
import sys

import pytest

BUILD_DIR = os.environ.get("LIESPLINE_BUILD_DIR")


@pytest.mark.skipif(not BUILD_DIR or not shutil.which("cmake"),
                    reason="LIESPLINE_BUILD_DIR (set by CTest) or cmake is missing")
def test_cmake_install_gives_an_importable_package(tmp_path):
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", BUILD_DIR, "--component", "python", "--prefix", str(prefix)],
                   check=True, capture_output=True)
    cache = pathlib.Path(BUILD_DIR, "CMakeCache.txt").read_text()
    install_dir = next(line.split("=", 1)[1] for line in cache.splitlines()
                       if line.startswith("LIESPLINE_PYTHON_INSTALL_DIR:"))
    site = prefix / install_dir if not os.path.isabs(install_dir) else pathlib.Path(install_dir)
    package = site / "liespline"
    files = sorted(p.name for p in package.iterdir())
    assert "__init__.py" in files and "_core.pyi" in files and "py.typed" in files
    assert any(name.startswith("_core.cpython-") and name.endswith(".so") for name in files)
    script = ("import liespline, numpy as np; "
              "s = liespline.RnSpline(np.arange(8.0).reshape(4, 2), order=3, t0_ns=0, dt_ns=10); "
              "print(liespline.__file__); print(s.evaluate(15)['value'].tolist())")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(site)
    result = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True, check=True,
                            cwd=tmp_path)
    where, value = result.stdout.splitlines()
    assert pathlib.Path(where).resolve().is_relative_to(package.resolve())
    # Order 3 at u = 0.5 of segment 1 (points 1..3): 0.125 * (2, 3) + 0.75 * (4, 5) + 0.125 * (6, 7).
    assert [float(x) for x in value.strip("[]").split(",")] == pytest.approx([4.0, 5.0], abs=1e-15)
