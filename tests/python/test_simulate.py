"""simulate from Python: the large-amplitude pendulum's period and its energy, the bouncing ball's
impacts against their closed form."""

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
    period = 4 * math.sqrt(1 / 9.81) * elliptic_k(math.sin(2.5 / 2))
    # Released at rest from q1 = 2.5 the bob first passes the bottom moving left (q1 falling) at
    # T/4; it passes it moving right, the `upward` event, at 3T/4 + kT: three times in 10 s.
    expected = [(0.75 + k) * period for k in range(3)]
    assert expected[-1] < 10 < expected[-1] + period
    upward = [e for e in s.events if e["name"] == "upward"]
    assert [e["kind"] for e in s.events] == ["crossing"] * 3 and len(upward) == 3
    # Root finding on a BDF run at rtol = atol = 1e-12: the crossings are good to ~1e-9 s.
    np.testing.assert_allclose([e["time"] for e in upward], expected, rtol=0, atol=1e-7)
    for e in upward:
        assert abs(e["q"][0]) < 1e-9 and e["u_before"][0] > 0  # at the bottom, moving right
    # Energy conserved to the integrator's tolerance (1e-12 relative, accumulated over ~1e4 steps).
    assert np.max(np.abs(s.energy - s.energy[0])) < 1e-7 * abs(s.energy[0]) + 1e-9
    assert s.residuals.shape == (len(s.t), 2)


def test_bouncing_ball_impacts_follow_the_closed_form():
    # examples/bouncing_ball.yaml: dropped from h = 1 m, e = 0.8, g = 9.81, rest_speed 0.01 m/s.
    h, e, g, rest_speed = 1.0, 0.8, 9.81, 0.01
    s = kanedyn.load(EXAMPLES / "bouncing_ball.yaml").simulate()
    impacts = [ev for ev in s.events if ev["kind"] == "impact"]
    # The first impact at t0 = sqrt(2 h / g) with v0 = sqrt(2 g h); the ball leaves impact k at
    # e^k v0 (Newton's law) and flies 2 e^k v0 / g to impact k + 1 (no energy lost in flight).
    # Bouncing stops at the first impact whose rebound e^k v0 falls below the rest speed.
    t0, v0 = math.sqrt(2 * h / g), math.sqrt(2 * g * h)
    bounces = math.ceil(math.log(rest_speed / v0) / math.log(e))  # first k with e^k v0 < rest_speed
    assert e ** bounces * v0 < rest_speed <= e ** (bounces - 1) * v0
    # Impacts 0 .. bounces - 2 rebound; impact bounces - 1, arriving at e^(bounces - 1) v0, is the rest.
    assert len(impacts) == bounces - 1 == 27 and all(ev["name"] == "floor" for ev in impacts)
    times = [t0 + sum(2 * e ** j * v0 / g for j in range(1, k + 1)) for k in range(bounces)]
    # BDF at rtol 1e-10, atol 1e-12: each flight's root to ~1e-10 s (the position error over the
    # speed), accumulating over the 27 flights: 1e-8 s (2.3e-9 measured at the last).
    np.testing.assert_allclose([ev["time"] for ev in impacts], times[:-1], rtol=0, atol=1e-8)
    for k, ev in enumerate(impacts):
        # Arriving at e^k v0 downwards: energy kept in flight to rtol 1e-10 of v0 per flight, so
        # 1e-8 m/s over the run (2.5e-9 measured); leaving at e times it, exactly up to the solve.
        assert ev["u_before"][0] == pytest.approx(-e ** k * v0, abs=1e-8)
        assert ev["u_after"][0] == pytest.approx(-e * ev["u_before"][0], rel=1e-12)
        # The impulse is the momentum change m (1 + e) |v| (m = 1).
        assert ev["impulse"] == pytest.approx((1 + e) * -ev["u_before"][0], rel=1e-12)
    # Apex k (k >= 1) at e^(2k) h, halfway between impacts k - 1 and k: one per rebound. The
    # heights to the position tolerance (atol 1e-12; 1e-10 with the accumulated rtol).
    apexes = [ev for ev in s.events if ev["name"] == "apex"]
    assert len(apexes) == len(impacts)
    for k, ev in enumerate(apexes, start=1):
        assert ev["q"][0] == pytest.approx(e ** (2 * k) * h, abs=1e-10)
        assert ev["time"] == pytest.approx(times[k - 1] + e ** k * v0 / g, abs=1e-8)
    # Then the ball rests on the floor: one `rest` event, the last, at the impact it replaces, and
    # y = 0 to the end.
    rests = [ev for ev in s.events if ev["kind"] == "rest"]
    assert len(rests) == 1 and s.events[-1]["kind"] == "rest"
    assert rests[0]["time"] == pytest.approx(times[-1], abs=1e-8)
    after = s.t > rests[0]["time"]
    assert after.any() and np.max(np.abs(s.q[after, 0])) < 1e-9


def test_duration_override():
    m = kanedyn.load(EXAMPLES / "pendulum.yaml")
    s = m.simulate(duration=1.0)
    assert s.t[-1] == pytest.approx(1.0)
    # The file's output interval (0.01 s) stays: 100 intervals and the start.
    assert len(s.t) == 101
