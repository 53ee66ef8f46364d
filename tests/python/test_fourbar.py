"""The four-bar linkage struck by a particle of Bajodah, Hodges & Chen (2004), from Python."""

import numpy as np
import pytest

import kanedyn
from conftest import EXAMPLES

# The paper prints 8 significant digits: u1 = 3.9289369, u2 = -1.3287821, u3 = 1.6205241 and the
# impact impulse R = 5.1493803. 1e-6 is above that rounding (5e-8 relative to ~4) and far below
# any modelling error.
EXPECTED_U = {"u1": 3.9289369, "u2": -1.3287821, "u3": 1.6205241}
EXPECTED_R = 5.1493803
PRINTED = 1e-6


@pytest.mark.parametrize("method", ["nonminimal", "minimal"])
def test_paper_numbers_by_both_methods(fourbar, method):
    r = fourbar.impulse(method=method)
    assert r.method == method
    after = r.as_dict()["speeds_after"]
    for name, value in EXPECTED_U.items():
        assert after[name] == pytest.approx(value, abs=PRINTED)
    assert r.as_dict()["impulses"]["R"] == pytest.approx(EXPECTED_R, abs=PRINTED)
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
    assert 1 <= r.condition < 1e6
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
