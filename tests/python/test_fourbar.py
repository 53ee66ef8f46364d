"""The four-bar linkage struck by a particle of Bajodah, Hodges & Chen (2004), from Python."""

import math

import numpy as np
import pytest

import kanedyn
from conftest import EXAMPLES

# The Note (Bajodah, Hodges & Chen 2004) prints 4 decimals: u1 = 3.9290, u2 = -1.3288,
# u3 = 1.6205 and the impact impulse R = 5.1492, computed with cos q1 rounded to 0.9801
# (cos 0.2 = 0.98006658; README). The program uses cos 0.2 exactly.
NOTE_U = {"u1": 3.9290, "u2": -1.3288, "u3": 1.6205}
NOTE_R = 5.1492
NOTE_COS_Q1 = 0.9801
HALF_LAST_DIGIT = 5e-5  # the printed values' rounding


def closed_form(c, r):
    """Eq. (59)-(61) and (72) with cos q1 = c: Q~ u1 = c R and R = (1 + e) 5 - c u1 (m3 = 1,
    u4 = 5 before, e = 0.8), so u1 = 9 c / (Q~ + c^2) and u2, u3 = A u1, with the program's A
    (Eq. 46) and Q~ (Eq. 70) at its configuration."""
    a = -r.T[:2, 0]  # T's constraint rows are [-A_i, 1 at u_(i+1)]: u_D = A u1
    q_tilde = 1 + a @ a  # Q~ = m1 + m2 |A|^2, m1 = m2 = 1 in the file
    u1 = 9 * c / (q_tilde + c * c)
    return {"u1": u1, "u2": a[0] * u1, "u3": a[1] * u1}, 9 - c * u1


@pytest.mark.parametrize("method", ["nonminimal", "minimal"])
def test_note_numbers_by_both_methods(fourbar, method):
    r = fourbar.impulse(method=method)
    assert r.method == method
    after, R = r.as_dict()["speeds_after"], r.as_dict()["impulses"]["R"]
    nonminimal = fourbar.impulse(method="nonminimal")  # T of Eq. (56) for the closed form
    exact_u, exact_R = closed_form(math.cos(0.2), nonminimal)
    note_u, note_R = closed_form(NOTE_COS_Q1, nonminimal)
    # The program equals the closed form at cos 0.2 to round-off (condition ~1: 1e-12).
    for name in NOTE_U:
        assert after[name] == pytest.approx(exact_u[name], abs=1e-12)
    assert R == pytest.approx(exact_R, abs=1e-12)
    # Moved by what the Note's rounding of cos q1 changes (0.9801 for 0.98006658: +1.9e-5 in u1,
    # -1.5e-4 in R), the program's numbers round to the printed ones.
    for name, printed in NOTE_U.items():
        assert after[name] + (note_u[name] - exact_u[name]) == pytest.approx(printed, abs=HALF_LAST_DIGIT)
    assert R + (note_R - exact_R) == pytest.approx(NOTE_R, abs=HALF_LAST_DIGIT)
    # Unmoved, R misses the printed value by more than its rounding: the 0.9801 matters there.
    assert abs(R - NOTE_R) > HALF_LAST_DIGIT
    assert isinstance(r.speeds_after, np.ndarray) and r.speeds_after.shape == (4,)
    assert r.impulses.shape == (1,)


def test_methods_agree_to_round_off(fourbar):
    # Two independent derivations (Eq. 29-32 against Eq. 8-14): equal to round-off in a
    # well-conditioned solve (condition ~ 10, so 1e-12 leaves three orders of margin).
    a, b = fourbar.impulse(method="nonminimal"), fourbar.impulse(method="minimal")
    np.testing.assert_allclose(a.speeds_after, b.speeds_after, atol=1e-12)
    np.testing.assert_allclose(a.impulses, b.impulses, atol=1e-12)


def test_result_arrays_are_consistent(fourbar):
    r = fourbar.impulse()
    # T u_after = E by construction of the nonminimal form (round-off of one LU solve).
    np.testing.assert_allclose(r.T @ r.speeds_after, r.E, atol=1e-12)
    # cond(T) by an independent route: NumPy's SVD of the returned T (LAPACK against Eigen's
    # JacobiSVD; both backward stable, so equal to ~1e-15 relative at cond ~1), and the 1.13 the
    # README prints (3 digits).
    assert r.condition == pytest.approx(np.linalg.cond(r.T), rel=1e-12)
    assert r.condition == pytest.approx(1.13, abs=5e-3)
    before, after = r.kinetic_energy
    # e = 0.8 < 1: the impact dissipates energy.
    assert after < before
    # The energy before is 1/2 m3 u4^2 with m3 = 1 and u4 = 5 from the file (the linkage at rest).
    assert before == pytest.approx(12.5, rel=1e-14)
    assert r.warnings == []


def test_names_and_sizes(fourbar):
    assert fourbar.coordinates == ["q1", "q2", "q3", "y3"]
    assert fourbar.speeds == ["u1", "u2", "u3", "u4"]
    assert fourbar.dependent_speeds == ["u2", "u3"]
    assert fourbar.independent_speeds == ["u1", "u4"]
    assert list(fourbar.parameters) == ["L1", "L2", "L3", "L4", "m1", "m2", "m3", "x3"]
    assert fourbar.parameters["L2"] == 3.0
    assert fourbar.impacts == ["R"]


def test_round_trip_names_and_arrays(fourbar):
    s = fourbar.state(q={"q1": 0.3}, u={"u4": 4.0}, parameters={"m3": 2.0})
    d = s.as_dict()
    assert list(d["q"]) == fourbar.coordinates and list(d["u"]) == fourbar.speeds
    assert d["q"]["q1"] == 0.3 and d["u"]["u4"] == 4.0 and d["parameters"]["m3"] == 2.0
    # Arrays in, the same state out: the dict view and the arrays hold the same numbers.
    again = fourbar.state(q=s.q, u=s.u, t=s.t, parameters=s.parameters)
    np.testing.assert_array_equal(again.q, s.q)
    np.testing.assert_array_equal(again.u, s.u)
    np.testing.assert_array_equal(again.parameters, s.parameters)
    with pytest.raises(KeyError, match="unknown coordinate 'q9'"):
        fourbar.state(q={"q9": 1.0})
    with pytest.raises(ValueError, match="shape"):
        fourbar.state(q=[1.0, 2.0])


def test_state_solves_the_constraints(fourbar):
    s = fourbar.state(q={"q1": 0.5})
    C, A, B = fourbar.constraint_matrices(s.q)
    # On the manifold the dependent speeds follow (u_D = A u_I + B): C u = 0 (scleronomic, c = 0)
    # to round-off of the LU of C_D.
    assert np.max(np.abs(C @ s.u)) < 1e-12
    u = s.u
    np.testing.assert_allclose(u[[1, 2]], A @ u[[0, 3]] + B, atol=1e-12)
    q = fourbar.solve_configuration({"q1": 0.5})
    np.testing.assert_allclose(q, s.q, atol=0)


def test_set_overrides_reach_the_solve():
    # Doubling the striking mass changes the answer; the override is the same as the file edit.
    m = kanedyn.load(EXAMPLES / "fourbar.yaml", set={"m3": 2.0})
    assert m.parameters["m3"] == 2.0
    text = (EXAMPLES / "fourbar.yaml").read_text().replace("m3: 1.0", "m3: 2.0")
    np.testing.assert_allclose(m.impulse().speeds_after, kanedyn.loads(text).impulse().speeds_after, atol=1e-14)


def test_mass_matrix_and_partial_velocities(fourbar):
    q = fourbar.file_state.q
    Q = fourbar.mass_matrix(q)
    J = fourbar.partial_velocities(q)
    # Q = sum over particles m J^T J (all masses 1 in the file): an independent assembly.
    expected = sum(J[p].T @ J[p] for p in ("P1", "P2", "P3"))
    np.testing.assert_allclose(Q, expected, atol=1e-14)
    np.testing.assert_allclose(Q, Q.T, atol=0)


def test_jacobians_match_finite_differences(fourbar):
    jac = fourbar.jacobians(variables=["m3"])
    # Central differences of the solve in m3, step 1e-5: truncation O(h^2) ~ 1e-10 and round-off
    # ~ 1e-16 / 1e-5 = 1e-11, so 1e-7 is a safe bound.
    h = 1e-5
    up = fourbar.impulse(fourbar.state(parameters={"m3": 1 + h})).speeds_after
    down = fourbar.impulse(fourbar.state(parameters={"m3": 1 - h})).speeds_after
    np.testing.assert_allclose(jac.speeds_after[:, 0], (up - down) / (2 * h), atol=1e-7)
    assert jac.variables == ["m3"]
    assert "q1" in fourbar.sensitivity_variables


def test_equations_text(fourbar):
    plain, latex = fourbar.equations(), fourbar.equations(latex=True)
    assert "u1" in plain and plain != latex
    assert "\\" in latex
