"""linearize from Python: the pendulum's sqrt(g/L) and the benchmark bicycle's lean-steer matrices."""

import math

import numpy as np
import pytest

import kanedyn
from conftest import EXAMPLES


def test_pendulum_frequency():
    m = kanedyn.load(EXAMPLES / "pendulum.yaml", set={"q1": 0.0})
    lin = m.linearize()
    # Exact derivatives: +-i sqrt(g/l) to round-off.
    assert np.sort(lin["eigenvalues"].imag) == pytest.approx([-math.sqrt(9.81), math.sqrt(9.81)], abs=1e-12)
    assert lin["K"][0, 0] == pytest.approx(9.81, abs=1e-12)  # m g l with m = l = 1


def test_bicycle_matrices():
    m = kanedyn.load(EXAMPLES / "bicycle.yaml")
    lin = m.linearize()
    assert lin["states"] == ["phi", "delta", "uphi", "udelta"]
    # Meijaard et al. 2007, Eq. (5.3): the paper's 14-digit M; C = v C1 at v = 5.
    assert lin["M"] == pytest.approx(np.array([[80.81722, 2.31941332208709], [2.31941332208709, 0.29784188199686]]),
                                     rel=1e-10)
    assert lin["C"] / 5 == pytest.approx(np.array([[0, 33.86641391492494], [-0.85035641456978, 1.68540397397560]]),
                                         rel=1e-10, abs=1e-12)
    with pytest.raises(kanedyn.KanedynError, match="depends on 'delta'"):
        m.linearize(keep=["phi", "uphi"])  # the lean depends on the steer
