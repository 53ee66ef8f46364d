"""kanedyn.attitude: a scenario from a file and from a dict, J_max by formula and bisection, the
Monte Carlo summary; each against the `kanedyn attitude` command's JSON."""

import json
import math
import subprocess

import numpy as np
import pytest

import kanedyn
from conftest import CLI, EXAMPLES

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


def cli_json(*args):
    done = subprocess.run([CLI, "attitude", *map(str, args), "--json"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    return json.loads(done.stdout)


def without_histories(report):
    return {**report, "runs": [{k: v for k, v in run.items() if k != "history"} for run in report["runs"]]}


def test_run_from_file_settles_and_equals_the_cli():
    path = EXAMPLES / "attitude" / "pd_vs_pi.yaml"
    report = kanedyn.attitude.run(path)
    # The same scenario through the command line: the same JSON, field by field (both dump the
    # same doubles with nlohmann's shortest round-trip form, so equality is exact).
    assert without_histories(report) == cli_json(path)
    pd, pi = report["runs"]
    assert [pd["name"], pi["name"]] == ["vfpd", "vfpi"]
    # Under the constant disturbance d the velocity-free PD settles where kp eps = d: a principal
    # angle of 2 asin(|d| / kp) it cannot remove (docs/attitude.md: 0.8103 deg). Its slowest mode
    # (tau = 14.8 s) leaves e^(-300/14.8) ~ 2e-9 of the 2 rad start after 300 s: 1e-6 deg.
    d, kp = np.array([0.005, -0.003, 0.004]), 1.0
    assert pd["steady_state_error_deg"] == pytest.approx(math.degrees(2 * math.asin(np.linalg.norm(d) / kp)),
                                                        abs=1e-6)
    # The PI's integral state cancels d: settled (0.5 deg, 1e-4 rad/s) before the end, its error
    # far below the PD's (0.0022 deg after 300 s, still falling with tau = 26.6 s).
    assert pi["settling_time"] is not None and pi["settling_time"] < 300
    assert pi["steady_state_error_deg"] < 0.01 * pd["steady_state_error_deg"]
    assert pi["within_inertia_bound"] is True
    h = pi["history"]
    assert h[-1, 0] == pytest.approx(300) and h.shape[1] == len(kanedyn.attitude.HISTORY_COLUMNS)
    # The history's last row is the reported final state.
    np.testing.assert_array_equal(h[-1, 1:5], pi["final"]["quaternion"])


# A sampled, torque-limited study (docs/attitude.md, "Flight hardware", shortened): a digital
# controller at 10 Hz reading a 5 arcsec star tracker, through 0.2 N m wheels.
FLIGHT = {
    "kanedyn": 1,
    "name": "sampled and saturated",
    "attitude": {
        "inertia": [[20, 1.2, 0.9], [1.2, 17, 1.4], [0.9, 1.4, 15]],
        "initial": {"axis": [1, 1, 1], "angle": 2.0, "rates": [0.05, -0.05, 0.02]},
        "disturbance": {"constant": [0.005, -0.003, 0.004]},
        "saturation": 0.2,
        "duration": 200,
        "step": 0.1,
        "sampling": {"rate": 10, "noise_arcsec": 5, "seed": 1},
        "controllers": [
            {"name": "vfpi-aw", "type": "velocity-free-pi-bounded", "kp": 1, "kd": 10, "ki": 0.05, "a": 1, "b": 1,
             "xi_max": 2},
        ],
        "monte_carlo": {"principal_moments": [10, 30], "rates": 0.05, "disturbance": 0.005},
    },
}


def test_monte_carlo_reports_its_conditions_as_the_cli(tmp_path):
    path = tmp_path / "flight.yaml"
    path.write_text(json.dumps(FLIGHT))  # JSON is YAML
    python = kanedyn.attitude.monte_carlo(path, runs=6, seed=3)
    assert kanedyn.attitude.monte_carlo(FLIGHT, runs=6, seed=3) == python  # a dict reads as the file
    # One pipeline (kanedyn::attitude_monte_carlo) behind both: the same report, every number.
    assert python == cli_json(path, "--monte-carlo", 6, "--seed", 3)
    mc = python["monte_carlo"]
    # The conditions the cases ran under are the scenario's, not "continuous, unsaturated".
    assert mc["sampling"] == {"rate": 10, "noise_arcsec": 5, "seed": 1}
    assert mc["torque_limit"] == [0.2, 0.2, 0.2]
    assert [mc["runs"], mc["seed"], mc["principal_moments"]] == [6, 3, [10, 30]]
    (law,) = mc["controllers"]
    assert law["runs"] == 6
    # The wheels saturate: every case starts up to 180 deg off, where kp |eps| ~ 1 N m asks for
    # five times the limit, and no torque beyond the limit is ever applied.
    assert law["peak_torque_max"] == pytest.approx(0.2, rel=0, abs=1e-15)


def test_scenario_errors_are_located():
    bad = {"kanedyn": 1, "attitude": {"inertia": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "duration": 1,
                                      "controllers": [{"name": "x", "type": "no-such-law"}]}}
    with pytest.raises(kanedyn.ModelError) as info:
        kanedyn.attitude.run(bad)
    assert "no-such-law" in info.value.message


# Beyond the PI law's inertia bound (J_max = 51.975 kg m^2 for these gains, docs/attitude.md):
# lambda_max(J) = 60. Law 3 (PD) has no bound.
HEAVY = {
    "kanedyn": 1,
    "attitude": {
        "inertia": [60, 55, 50], "initial": {"axis": [1, 0, 0], "angle": 0.1}, "duration": 2, "step": 0.05,
        "controllers": [
            {"name": "pi", "type": "velocity-free-pi", "kp": 1, "kd": 10, "ki": 0.05, "a": 1, "b": 1},
            {"name": "pd", "type": "velocity-free-pd", "kp": 1, "kd": 10, "a": 1, "b": 1},
        ],
    },
}


def cli_warnings(path, *args):
    done = subprocess.run([CLI, "attitude", str(path), *map(str, args), "--json"], capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    return [line.removeprefix("kanedyn: warning: ") for line in done.stderr.splitlines()
            if line.startswith("kanedyn: warning: ")]


def test_warnings_are_the_clis(tmp_path):
    # One check (attitude::study_warnings) behind both doors: the same text, once per controller.
    path = tmp_path / "heavy.yaml"
    path.write_text(json.dumps(HEAVY))
    with pytest.warns(kanedyn.KanedynWarning) as caught:
        kanedyn.attitude.run(HEAVY)
    python = [str(w.message) for w in caught]
    assert python == cli_warnings(path)
    assert len(python) == 1 and python[0].startswith("controller 'pi' (velocity-free-pi)")
    assert "J_max = 51.975" in python[0]


def test_monte_carlo_run_count_refused_as_by_the_cli(tmp_path):
    path = tmp_path / "heavy.yaml"
    path.write_text(json.dumps(HEAVY))
    for runs in (0, 100001):
        with pytest.raises(kanedyn.KanedynError) as info:
            kanedyn.attitude.monte_carlo(HEAVY, runs=runs)
        done = subprocess.run([CLI, "attitude", str(path), "--monte-carlo", str(runs)], capture_output=True,
                              text=True, timeout=60)
        assert done.returncode == 1
        assert f"Monte Carlo runs: {runs} given, expected 1 to 100000" in info.value.message
        assert info.value.message in done.stderr
