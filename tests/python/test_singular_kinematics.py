"""Singular kinematical equations: examples/rigid_body_ground.yaml's body-123 angles at gimbal lock.
Away from it, the impulse equals the closed form of a single rigid-body impact (an independent
Newton-Euler computation, below); at it every door refuses the state, naming the speeds and the
coordinates, where the impulse was 4.0595 for the exact 4.677865."""

import math

import numpy as np
import pytest

import kanedyn
from conftest import EXAMPLES

MODEL = EXAMPLES / "rigid_body_ground.yaml"


def rotation(a1, a2, a3):
    def r1(a):
        c, s = math.cos(a), math.sin(a)
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])

    def r2(a):
        c, s = math.cos(a), math.sin(a)
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])

    def r3(a):
        c, s = math.cos(a), math.sin(a)
        return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])

    return r1(a1) @ r2(a2) @ r3(a3)


def closed_form_impulse(a2):
    """lambda = -(1 + e) v_n / (d v_n / d lambda) for the corner K of a free body (the file's values)."""
    m, e = 2.0, 0.8
    inertia = np.array([[0.30, -0.05, -0.02], [-0.05, 0.40, 0.03], [-0.02, 0.03, 0.50]])
    r_B = np.array([0.3, -0.2, -0.25])
    v_N, w_B, n_N = np.array([0.5, -0.3, -2.0]), np.array([1.0, -2.0, 0.5]), np.array([0.0, 0.0, 1.0])
    n_B = rotation(0.3, a2, 0.7).T @ n_N

    def normal_speed(v, w):
        return n_N @ v + n_B @ np.cross(w, r_B)

    dv, dw = n_N / m, np.linalg.solve(inertia, np.cross(r_B, n_B))
    return -(1 + e) * normal_speed(v_N, w_B) / normal_speed(dv, dw)


@pytest.mark.parametrize("a2", [-0.4, 1.2, math.pi / 2 - 1e-3, math.pi / 2 + 1e-2])
def test_impulse_equals_the_closed_form_away_from_the_lock(a2):
    m = kanedyn.load(MODEL, set={"a2": a2})
    (impulse,) = m.impulse().impulses
    # Quantities through W lose about eps / cos(a2) (1e-13 at 1e-3 from the lock); 1e-10 relative
    # is far above that and far below the 13 % the lock itself produced.
    assert impulse == pytest.approx(closed_form_impulse(a2), rel=1e-10)
    assert closed_form_impulse(math.pi / 2) == pytest.approx(4.677865, abs=5e-7)  # the exact value


def test_the_lock_is_refused_by_every_door():
    with pytest.raises(kanedyn.KanedynError) as loaded:
        kanedyn.load(MODEL, set={"a2": math.pi / 2})
    m = kanedyn.load(MODEL)
    with pytest.raises(kanedyn.KanedynError) as made:
        m.state(q={"a2": math.pi / 2})
    with pytest.raises(kanedyn.KanedynError) as kinematics:
        m.mass_matrix(q={"a2": math.pi / 2})
    for info in (loaded, made, kinematics):
        message = info.value.message
        assert message.startswith("at this state the speeds u4 u5 u6 do not determine the rates of a1 = 0.3 a2 = 1.5708")
        assert "gimbal lock" in message
        assert info.value.line == 18  # u4's definition
