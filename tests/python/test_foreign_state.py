"""A State belongs to the model that made it: every call that takes one refuses another model's
with a ValueError that names both models (it used to be read with the wrong sizes: heap corruption,
reproducer tests/data/untrusted/py_foreign_state.py's origin in ../shared/reliability/untrusted)."""

import numpy as np
import pytest

import kanedyn
from conftest import EXAMPLES

FOUR = EXAMPLES / "fourbar.yaml"          # 4 coordinates, 4 speeds
WALL = EXAMPLES / "pendulum_wall.yaml"    # 1 coordinate, 1 speed


@pytest.fixture(scope="module")
def models():
    return kanedyn.load(FOUR), kanedyn.load(WALL)


DOORS = {
    "impulse": lambda m, s: m.impulse(s),
    "jacobians": lambda m, s: m.jacobians(s),
    "impulse_batch": lambda m, s: m.impulse_batch(state=s, **{m.independent_speeds[0]: np.array([0.0, 1.0])}),
    "linearize": lambda m, s: m.linearize(s),
    "kinematics": lambda m, s: m._core.kinematics(s),
}


@pytest.mark.parametrize("door", sorted(DOORS))
def test_a_foreign_state_is_a_value_error(models, door):
    four, wall = models
    with pytest.raises(ValueError) as info:
        DOORS[door](wall, four.file_state)
    message = str(info.value)
    assert "the state belongs to model 'Four-bar linkage" in message, message
    assert "(4 coordinates, 4 speeds" in message and "(1 coordinates, 1 speeds" in message, message


def test_simulate_refuses_a_foreign_state():
    spin = kanedyn.load(EXAMPLES / "spinning_body.yaml")
    four = kanedyn.load(FOUR)
    with pytest.raises(ValueError, match="the state belongs to model"):
        spin.simulate(duration=0.1, state=four.file_state)


def test_the_same_file_loaded_twice_is_the_same_model(models):
    four, _ = models
    again = kanedyn.load(FOUR)
    assert np.array_equal(again.impulse(four.file_state).speeds_after, four.impulse().speeds_after)


def test_one_variable_name_is_not_split_into_characters(models):
    four, _ = models
    name = four.sensitivity_variables[0]
    assert four.jacobians(variables=name).variables == [name]
