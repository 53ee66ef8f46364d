"""kanedyn: constrained multibody dynamics by Kane's method, from Python.

    import kanedyn
    m = kanedyn.load("examples/fourbar.yaml")
    r = m.impulse()                 # the file's state, the file's method
    r.speeds_after, r.impulses      # NumPy arrays

docs/python.md has the tour and the API.
"""

from . import attitude
from ._kanedyn import ImpulseResult, Jacobians, Simulation, State
from .errors import KanedynError, KanedynWarning, ModelError, SolveError
from .model import Model, load, loads

__all__ = ["load", "loads", "Model", "State", "ImpulseResult", "Jacobians", "Simulation",
           "KanedynError", "KanedynWarning", "ModelError", "SolveError", "attitude"]
