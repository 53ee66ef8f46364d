"""The file's limits (docs/reliability.md) hold through Python too: a duration passed to
Model.simulate meets the same check (dynamics::simulate, model::run_length_problem) as the file's
duration read by the loader, with the same words."""

import math
import subprocess

import pytest

import kanedyn
from conftest import CLI, EXAMPLES

PENDULUM = EXAMPLES / "pendulum.yaml"  # output: 0.01 s


def test_simulate_duration_meets_the_files_sample_limit(tmp_path):
    m = kanedyn.load(PENDULUM)
    # 1e9 s at 0.01 s per sample is 1e11 samples, beyond 10^7: refused before any allocation.
    with pytest.raises(kanedyn.KanedynError) as info:
        m.simulate(duration=1e9)
    assert "duration / output = 1e+11 samples exceeds the limit of 10^7" in info.value.message
    # The same file with that duration written in it: the loader's words.
    f = tmp_path / "long.yaml"
    f.write_text(PENDULUM.read_text().replace("duration: 10", "duration: 1e9"))
    done = subprocess.run([CLI, "simulate", str(f)], capture_output=True, text=True, timeout=60)
    assert done.returncode == 1
    assert "duration / output = 1e+11 samples exceeds the limit of 10^7" in done.stderr


@pytest.mark.parametrize("duration", [0.0, -1.0, math.inf, math.nan])
def test_simulate_duration_must_be_positive_and_finite(duration):
    m = kanedyn.load(PENDULUM)
    with pytest.raises(kanedyn.KanedynError, match="duration must be positive and finite"):
        m.simulate(duration=duration)
