"""Every exception kanedyn raises, with its message and location."""

import pytest

import kanedyn
from conftest import EXAMPLES

def test_model_error_has_file_line_column(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("kanedyn: 1\nname: bad\ncoordinates: [q1]\nspeeds: {u1: q1'}\nframes: {N: inertial}\n"
                    "points:\n  O: {fixed_in: N}\n  P: {from: O, position: [q1, 0, 0], frame: Q}\n")
    with pytest.raises(kanedyn.ModelError) as info:
        kanedyn.load(path)
    e = info.value
    assert e.file == str(path)
    assert e.line == 8  # the point naming the unknown frame Q
    assert e.column is not None and e.column > 0
    assert "Q" in e.message
    assert str(e).startswith(f"{path}:8:")
    assert isinstance(e, kanedyn.KanedynError)


def test_loads_names_the_text_in_messages():
    with pytest.raises(kanedyn.ModelError) as info:
        kanedyn.loads("kanedyn: 1\nname: x\ncoordinates: [q1]\nspeedz: {}\n", name="inline")
    assert info.value.file == "inline"
    assert info.value.line == 4


def test_missing_file_is_a_model_error(tmp_path):
    with pytest.raises(kanedyn.ModelError) as info:
        kanedyn.load(tmp_path / "absent.yaml")
    assert "absent.yaml" in str(info.value)


def test_solve_error_for_non_converging_newton(fourbar):
    # No assembly exists with L3 = 100: the second constraint keeps |q2| <= 4 and |q3| <= 3.5, so
    # q2^2 + q3^2 = L3^2 cannot hold and Newton fails.
    with pytest.raises(kanedyn.SolveError) as info:
        fourbar.state(parameters={"L3": 100.0})
    assert "could not be solved for [q2, q3]" in info.value.message
    # Located in the file's state: section (its mapping, on the lines after the key), whose
    # solve: list Newton could not meet.
    assert info.value.file.endswith("fourbar.yaml")
    state = next(i for i, line in enumerate(open(info.value.file), 1) if line.startswith("state:"))
    assert state < info.value.line <= state + 3


def test_solve_error_for_singular_impulse_problem():
    # Two impacts on the same pair along the same normal: redundant, the k x k system is singular.
    text = (EXAMPLES / "fourbar.yaml").read_text()
    text = text.replace("      restitution: 0.8",
                        "      restitution: 0.8\n    - {name: R2, points: [P1, P3], normal: [0, 1, 0], restitution: 0.8}")
    m = kanedyn.loads(text)
    with pytest.raises(kanedyn.SolveError) as info:
        m.impulse()
    assert "R" in info.value.message


def test_solve_error_for_a_result_that_is_not_finite(fourbar):
    # u4 = 1e308 before the impact: the exit speeds overflow a double; the library says so instead
    # of returning inf (the check is in the library, not only on the command line).
    with pytest.raises(kanedyn.SolveError, match=r"the result is not finite: speed u1 after = inf"):
        fourbar.impulse(fourbar.state(u={"u4": 1e308}))
    with pytest.raises(kanedyn.SolveError, match=r"impulse_batch at point 1 \(u4 = 1e\+308\).*not finite"):
        fourbar.impulse_batch(u4=[4.0, 1e308])


def test_bad_arguments_are_python_errors(fourbar):
    with pytest.raises(ValueError, match="method"):
        fourbar.impulse(method="fastest")
    with pytest.raises(kanedyn.ModelError, match="simulate"):
        fourbar.simulate()
    with pytest.raises(kanedyn.ModelError):
        fourbar.impulse_batch(q2=[0.1, 0.2])  # q2 is solved from the constraints


@pytest.mark.parametrize("value, message", [
    (float("nan"), "--set m3: expected a finite number, got 'nan'"),
    (float("inf"), "--set m3: expected a finite number, got 'inf'"),
    (1e-320, "--set m3: 1e-320 is below the smallest normal double (2.2e-308)"),
])
def test_set_values_are_checked_as_the_cli_checks_them(value, message):
    # Issue 30 (c) 15: these reached GiNaC, which raised a bare RuntimeError ("floating point NaN
    # occurred.", "overflow.", "underflow.") with no name; the CLI's --set refused them by name.
    with pytest.raises(kanedyn.KanedynError) as info:
        kanedyn.load(EXAMPLES / "fourbar.yaml", set={"m3": value})
    assert str(info.value).endswith(message)
    with pytest.raises(kanedyn.KanedynError) as info:
        kanedyn.loads((EXAMPLES / "fourbar.yaml").read_text(), set={"m3": value})
    assert message in str(info.value)
