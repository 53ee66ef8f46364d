"""examples/python/fourbar.ipynb runs end to end (jupyter nbconvert --execute)."""

import os
import shutil
import subprocess
import sys

import pytest

from conftest import EXAMPLES, ROOT


def test_notebook_executes(tmp_path):
    if shutil.which("jupyter-nbconvert") is None and shutil.which("jupyter") is None:
        pytest.skip("jupyter-nbconvert is not installed (Debian: apt-get install jupyter-nbconvert python3-ipykernel)")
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
