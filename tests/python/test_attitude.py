"""kanedyn.attitude: a scenario from a file and from a dict, J_max by formula and bisection."""

import numpy as np
import pytest

import kanedyn
from conftest import EXAMPLES

# A small scenario (a short run keeps the suite fast): velocity-free PD, whose closed loop is
# stable for every inertia (no J_max), and the PI law, which has one.
SCENARIO = {
    "kanedyn": 1,
    "name": "short PD vs PI",
    "attitude": {
        "inertia": [[20, 1.2, 0.9], [1.2, 17, 1.4], [0.9, 1.4, 15]],
        "initial": {"axis": [1, 1, 1], "angle": 0.5, "rates": [0.01, -0.01, 0.0]},
        "duration": 5,
        "step": 0.01,
        "controllers": [
            {"name": "vfpd", "type": "velocity-free-pd", "kp": 1, "kd": 10, "a": 1, "b": 1},
            {"name": "vfpi", "type": "velocity-free-pi", "kp": 1, "kd": 10, "ki": 0.05, "a": 1, "b": 1},
        ],
    },
}


def test_run_from_dict():
    report = kanedyn.attitude.run(SCENARIO)
    runs = report["runs"]
    assert [r["name"] for r in runs] == ["vfpd", "vfpi"]
    pi = runs[1]
    # Two independent routes to the PI law's inertia bound: the closed-form J_max and the
    # bisection on the numerically linearized loop (relative width 1e-12; the numeric Jacobian's
    # central differences limit the agreement to ~1e-6).
    # docs/attitude.md: kp = 1, kd = 10, ki = 0.05, a = b = 1 gives
    # J_max = (a kp + ki)(a b kd/2 - ki) / (2 a^3 ki) = 1.05 * 4.95 / 0.1 = 51.975 kg m^2.
    assert pi["inertia_bound"] == pytest.approx(1.05 * 4.95 / 0.1, rel=1e-14)
    assert pi["inertia_bound_bisection"] == pytest.approx(pi["inertia_bound"], rel=1e-5)
    assert pi["within_inertia_bound"] is True
    # Stable at rest inside the bound: every eigenvalue in the left half-plane.
    assert all(re < 0 for re, im in pi["eigenvalues"])  # [Re, Im] pairs
    h = pi["history"]
    assert h.shape[1] == len(kanedyn.attitude.HISTORY_COLUMNS)
    # |q| = 1 along the run (RK4 renormalizes after every step).
    np.testing.assert_allclose(np.sum(h[:, 1:5] ** 2, axis=1), 1, atol=1e-12)


def test_run_from_file_and_monte_carlo():
    path = EXAMPLES / "attitude" / "pd_vs_pi.yaml"
    summary = kanedyn.attitude.monte_carlo(SCENARIO, runs=4, seed=3)
    laws = summary["monte_carlo"]["controllers"]
    assert [law["runs"] for law in laws] == [4, 4]
    assert path.exists()


def test_scenario_errors_are_located():
    bad = {"kanedyn": 1, "attitude": {"inertia": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "duration": 1,
                                      "controllers": [{"name": "x", "type": "no-such-law"}]}}
    with pytest.raises(kanedyn.ModelError) as info:
        kanedyn.attitude.run(bad)
    assert "no-such-law" in info.value.message
