"""examples/python/fourbar.ipynb runs end to end (jupyter nbconvert --execute)."""

import importlib.util
import os
import subprocess
import sys

import pytest

from conftest import EXAMPLES, ROOT


def test_notebook_executes(tmp_path):
    # What the command below runs: this interpreter's nbconvert and its ipykernel. Missing, the
    # test skips, which under ctest (KANEDYN_NO_SKIP=1, conftest.py) is a failure.
    if importlib.util.find_spec("nbconvert") is None or importlib.util.find_spec("ipykernel") is None:
        pytest.skip("nbconvert or ipykernel is not installed (Debian: apt-get install jupyter-nbconvert python3-ipykernel)")
    env = dict(os.environ)
    env["KANEDYN_EXAMPLES"] = str(EXAMPLES)
    env["MPLBACKEND"] = "Agg"
    # The kernel must be this interpreter (the one with kanedyn on its path).
    cmd = [sys.executable, "-m", "nbconvert", "--to", "notebook", "--execute",
           "--ExecutePreprocessor.timeout=120", "--output-dir", str(tmp_path),
           str(EXAMPLES / "python" / "fourbar.ipynb")]
    done = subprocess.run(cmd, env=env, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    assert (tmp_path / "fourbar.ipynb").exists()
