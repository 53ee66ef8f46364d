"""examples/python scripts run and write their figures."""

import os
import subprocess
import sys

import pytest

from conftest import EXAMPLES


@pytest.mark.parametrize("script", ["fourbar_design.py", "pendulum_plot.py"])
def test_example_runs(tmp_path, script):
    figure = tmp_path / "figure.png"
    env = dict(os.environ, KANEDYN_EXAMPLES=str(EXAMPLES), MPLBACKEND="Agg")
    done = subprocess.run([sys.executable, str(EXAMPLES / "python" / script), str(figure)], env=env,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-3000:]
    assert figure.stat().st_size > 0
