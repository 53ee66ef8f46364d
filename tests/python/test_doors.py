"""Every door gives the same answer (tests/data/doors/README.md): the hostile cases that reach a
solve, through the command line, Model.impulse, Model.jacobians and Model.impulse_batch, refused
with the same located message or warned about alike; and parameters that act wherever they appear.
tests/reliability/doors_test.cpp runs the C++ api's doors on the same cases."""

import pathlib
import subprocess
import warnings

import numpy as np
import pytest

import kanedyn

ROOT = pathlib.Path(__file__).resolve().parents[2]
JOINT_LOCK = ROOT / "examples" / "joint_lock.yaml"
WALL = ROOT / "tests" / "data" / "doors" / "wall_restitution.yaml"
# build/python/kanedyn/__init__.py -> build/bin/kanedyn
CLI = pathlib.Path(kanedyn.__file__).resolve().parents[2] / "bin" / "kanedyn"


def cli(*args):
    assert CLI.exists(), f"the command line program is not at {CLI}"
    return subprocess.run([str(CLI), *map(str, args)], capture_output=True, text=True, timeout=120)


def located(message: str, file: pathlib.Path) -> str:
    """The message from the model file's name on, without the command line's "error: " (a door may
    put its context before the stage's words)."""
    at = message.find(file.name + ":")
    assert at >= 0, message
    return message[at:].replace(": error: ", ": ", 1).strip()


def test_joint_lock_off_its_constraint_is_refused_alike_by_every_door():
    run = cli("impulse", JOINT_LOCK, "--set", "q2=0.7")
    assert run.returncode == 1, run.stdout + run.stderr
    expected = located(run.stderr, JOINT_LOCK).strip()
    assert "activated holonomic constraint 'lock' does not hold at the state (residual 0.2)" in expected

    m = kanedyn.load(JOINT_LOCK)
    state = m.state(q={"q2": 0.7})
    with pytest.raises(kanedyn.SolveError) as single:
        m.impulse(state)
    assert located(str(single.value), JOINT_LOCK) == expected
    with pytest.raises(kanedyn.SolveError) as jac:
        m.jacobians(state)
    assert located(str(jac.value), JOINT_LOCK) == expected
    with pytest.raises(kanedyn.SolveError) as batch:
        m.impulse_batch(q2=[0.5, 0.7])
    assert "impulse_batch at point 1 (q2 = 0.7): " + expected.split(": ", 1)[1] in str(batch.value)
    # Where it holds, every door solves: the locked pair turns about O with its angular momentum.
    assert m.impulse(m.state(q={"q2": 0.5})).speeds_after[1] == pytest.approx(0, abs=1e-12)


def test_restitution_parameter_acts_in_single_calls_and_batches():
    m = kanedyn.load(WALL)
    es = np.array([0.0, 0.5, 1.0])
    batch = m.impulse_batch(e=es)
    # Closed form u_after = -e u, lambda = m (1 + e) u with m = 2, u = 3; a few ulps.
    np.testing.assert_allclose(batch["speeds_after"][:, 0], -3.0 * es, atol=1e-14)
    np.testing.assert_allclose(batch["impulses"][:, 0], 2.0 * (1 + es) * 3.0, atol=1e-13)
    for e in es:
        r = m.impulse(m.state(parameters={"e": e}))
        assert r.speeds_after[0] == pytest.approx(-3.0 * e, abs=1e-14)
    j = m.jacobians(variables=["e", "restitution:wall"])
    np.testing.assert_allclose(j.speeds_after[0], [-3.0, -3.0], atol=1e-13)
    # The command line's sweep: three different rows.
    run = cli("sweep", WALL, "--vary", "e=0:1:3")
    assert run.returncode == 0, run.stderr
    rows = [line.split(",") for line in run.stdout.strip().splitlines()[1:]]
    header = run.stdout.splitlines()[0].split(",")
    u = [float(r[header.index("u_after")]) for r in rows]
    np.testing.assert_allclose(u, [0.0, -1.5, -3.0], atol=1e-14)


def test_restitution_out_of_range_is_refused_at_the_impact_by_every_door():
    run = cli("impulse", WALL, "--set", "e=1.5")
    assert run.returncode == 1
    assert "wall_restitution.yaml:23:" in run.stderr and "restitution must lie in [0, 1]" in run.stderr
    m = kanedyn.load(WALL)
    bad = m.state(parameters={"e": 1.5})
    for call in (lambda: m.impulse(bad), lambda: m.jacobians(bad), lambda: m.impulse_batch(e=[0.5, 1.5])):
        with pytest.raises(kanedyn.SolveError) as err:
            call()
        text = str(err.value)
        assert "wall_restitution.yaml:23:" in text and "impact 'wall': restitution must lie in [0, 1], got 1.5" in text


def test_negative_mass_and_non_unit_quaternion_are_refused_at_the_state():
    fourbar = kanedyn.load(ROOT / "examples" / "fourbar.yaml")
    with pytest.raises(kanedyn.SolveError, match="mass of particle 'P1' must be positive, got -2"):
        fourbar.state(parameters={"m1": -2})
    with pytest.raises(kanedyn.SolveError, match="mass of particle 'P1' must be positive, got -2"):
        fourbar.impulse_batch(m1=[1.0, -2.0])
    run = cli("impulse", ROOT / "examples" / "fourbar.yaml", "--set", "m1=-2")
    assert run.returncode == 1 and "mass of particle 'P1' must be positive" in run.stderr
    body = kanedyn.load(ROOT / "examples" / "spinning_body.yaml")
    with pytest.raises(kanedyn.SolveError, match="frame 'B': the quaternion has norm 2"):
        body.state(q={"e0": 2.0})


def test_pulling_impulse_warns_in_every_door():
    m = kanedyn.load(WALL, set={"u": -3.0})
    with pytest.warns(kanedyn.KanedynWarning, match=r"impact 'wall' has a negative impulse \(-9\)"):
        r = m.impulse()
    assert r.impulses[0] == pytest.approx(-9.0, abs=1e-13)  # m (1 + e) u = 2 * 1.5 * -3
    with pytest.warns(kanedyn.KanedynWarning, match="negative impulse"):
        m.jacobians()
    with pytest.warns(kanedyn.KanedynWarning, match="impulse_batch at point 1: impact 'wall' has a negative"):
        b = m.impulse_batch(m=[1.0, 2.0])
    assert [w[0] for w in b["warnings"]] == [0, 1]
    run = cli("impulse", WALL, "--set", "u=-3")
    assert run.returncode == 0 and "has a negative impulse" in run.stdout + run.stderr
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        kanedyn.load(WALL).impulse()  # approaching: no warning


def test_batch_returns_constraint_impulses():
    m = kanedyn.load(JOINT_LOCK)
    b = m.impulse_batch(u1=[1.0, 2.0])
    single = m.impulse(m.state(u={"u1": 2.0}))
    np.testing.assert_allclose(b["constraint_impulses"]["lock"][1], single.constraint_impulses[0], atol=1e-13)


def test_simulate_from_a_state_and_the_activation_impulse():
    m = kanedyn.load(ROOT / "examples" / "arm_lock.yaml")
    run = m.simulate()
    lock = [e for e in run.events if e["kind"] == "activate"][0]
    # The multiplier of the lock's row C = [0, 1] is the u2 row of Q (u_after - u_before).
    Q = m.mass_matrix(q=lock["q"])
    expected = (Q @ (lock["u_after"] - lock["u_before"]))[1]
    assert abs(expected) > 0.1
    assert lock["constraint_impulses"]["elbow"] == pytest.approx(expected, abs=1e-12)
    # From another state, without reloading: a faster elbow reaches the lock sooner.
    faster = m.simulate(state=m.state(u={"u2": 4.0}), duration=1.0)
    lock2 = [e for e in faster.events if e["kind"] == "activate"][0]
    assert lock2["time"] < lock["time"]


def test_state_expressions_follow_single_states_and_batches(tmp_path):
    text = (ROOT / "examples" / "fourbar.yaml").read_text().replace(
        "coordinates: {q1: 0.2, q2: -1.9, q3: -1.6, y3: 0.19866933}",
        "coordinates: {q1: 0.2, q2: -1.9, q3: -1.6, y3: L1*sin(q1)}")
    m = kanedyn.loads(text, "fourbar.yaml")
    # P3 at P1's height for every crank angle, as `--set q1=...` places it (L1 = 1).
    assert m.state(q={"q1": 0.5}).q[3] == pytest.approx(np.sin(0.5), abs=1e-15)
    assert m.state(q={"q1": 0.5, "y3": 0.1}).q[3] == 0.1  # given: kept
    q1 = np.linspace(0.1, 0.6, 6)
    b = m.impulse_batch(q1=q1)
    np.testing.assert_allclose(b["q"][:, 3], np.sin(q1), atol=1e-15)
    # The command line's --set and Python's state give the same exit speeds.
    path = tmp_path / "fourbar.yaml"
    path.write_text(text)
    run = cli("impulse", path, "--set", "q1=0.5", "--json")
    assert run.returncode == 0, run.stderr
    import json
    out = json.loads(run.stdout)
    assert out["coordinates"]["y3"] == pytest.approx(np.sin(0.5), abs=1e-15)
    r = m.impulse(m.state(q={"q1": 0.5}))
    for i, name in enumerate(m.speeds):
        assert r.speeds_after[i] == pytest.approx(out["speeds_after"][name], abs=1e-12)


REGRESSION = ROOT / "tests" / "data" / "regression"
# The command each corpus file is for (tests/reliability/regression_corpus_test.cpp): a file of
# `simulate:` cases runs its simulation, the others their impulse problem.
SIMULATE_CASES = {"ball_at0.yaml", "ball_below.yaml", "defs_bomb2_20.yaml", "derivative_overflow.yaml",
                  "dup_toplevel.yaml", "expr_1e400.yaml", "expr_bigint_pow.yaml", "expr_divzero_const.yaml",
                  "expr_paren_3e4.yaml", "expr_sin_nest_1e4.yaml", "expr_sin_nest_3e3.yaml", "expr_tower7.yaml",
                  "expr_unary_1e5.yaml", "fuzz_leak_zero_pow_zero.yaml", "fuzz_oom_complex_exponent.yaml",
                  "fuzz_timeout_abs_power_tower.yaml", "fuzz_timeout_abs_real_part.yaml", "l0_force.yaml",
                  "mass_tower.yaml", "sim_ball_rs_1e-6.yaml", "sim_dur_1e12_out.yaml", "sim_rk4_step_tiny.yaml",
                  "zero_pow_symbol.yaml"}
PYTHON_DOOR = r"""
import sys, kanedyn
path, command = sys.argv[1], sys.argv[2]
try:
    m = kanedyn.load(path)
    if command == "simulate":
        m.simulate()
    else:
        m.impulse()
except kanedyn.KanedynError as e:
    print(e)
    sys.exit(1)
"""


def said(text: str) -> str:
    """The first error line without the program's prefix and the "error: " marker."""
    line = next((l for l in text.splitlines() if "error" in l), text.strip())
    line = line.replace("kanedyn: ", "", 1).replace(": error: ", ": ", 1).strip()
    return line[len("error: "):] if line.startswith("error: ") else line


@pytest.mark.parametrize("case", sorted(p.name for p in REGRESSION.glob("*.yaml") if not p.name.startswith("att_")))
def test_regression_corpus_is_refused_alike_by_the_command_line_and_python(case):
    """Each hostile file of the regression corpus ends the same way through the command line and
    through Python: the same located message (or, for the physics cases that now run to their end,
    success in both)."""
    import os
    import sys
    command = "simulate" if case in SIMULATE_CASES else "impulse"
    path = REGRESSION / case
    run = cli(command, path)
    env = dict(os.environ)
    py = subprocess.run([sys.executable, "-c", PYTHON_DOOR, str(path), command], capture_output=True, text=True,
                        timeout=120, env=env)
    assert (run.returncode == 0) == (py.returncode == 0), (run.stdout + run.stderr, py.stdout + py.stderr)
    if run.returncode != 0:
        assert said(run.stderr) == said(py.stdout), (run.stderr, py.stdout)
