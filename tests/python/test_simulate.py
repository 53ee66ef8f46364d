"""simulate from Python: the large-amplitude pendulum's period and its energy."""

import math

import numpy as np
import pytest

import kanedyn
from conftest import EXAMPLES


def elliptic_k(k):
    # K(k) = pi / (2 AGM(1, sqrt(1 - k^2))): the AGM converges quadratically, 10 rounds is exact.
    a, b = 1.0, math.sqrt(1 - k * k)
    for _ in range(10):
        a, b = (a + b) / 2, math.sqrt(a * b)
    return math.pi / (2 * a)


def test_pendulum_period_and_energy():
    m = kanedyn.load(EXAMPLES / "pendulum.yaml")
    s = m.simulate()
    assert s.t[0] == 0 and s.t[-1] == pytest.approx(10)
    assert s.q.shape == (len(s.t), 1) and s.u.shape == (len(s.t), 1)
    crossings = [e["time"] for e in s.events if e["name"] == "upward"]
    period = 4 * math.sqrt(1 / 9.81) * elliptic_k(math.sin(2.5 / 2))
    # Root finding on a BDF run at rtol = atol = 1e-12: the crossings are good to ~1e-9 s.
    assert np.diff(crossings) == pytest.approx(period, abs=1e-7)
    # Energy conserved to the integrator's tolerance (1e-12 relative, accumulated over ~1e4 steps).
    assert np.max(np.abs(s.energy - s.energy[0])) < 1e-7 * abs(s.energy[0]) + 1e-9
    assert s.residuals.shape == (len(s.t), 2)


def test_duration_override():
    m = kanedyn.load(EXAMPLES / "pendulum.yaml")
    s = m.simulate(duration=1.0)
    assert s.t[-1] == pytest.approx(1.0)
    # The file's output interval (0.01 s) stays: 100 intervals and the start.
    assert len(s.t) == 101
