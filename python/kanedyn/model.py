"""kanedyn.Model: names, states and the numeric calls of a compiled model, over the C++ core."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Optional, Union

import numpy as np

from . import _kanedyn

Values = Union[Mapping[str, float], "np.typing.ArrayLike", None]


def _overrides(set: Optional[Mapping[str, float]]) -> list[tuple[str, float]]:
    return [(str(k), float(v)) for k, v in (set or {}).items()]


def load(path: str, set: Optional[Mapping[str, float]] = None) -> "Model":
    """Loads and compiles a model file; ``set`` overrides parameters and state values by name."""
    return Model(_kanedyn.load(str(path), _overrides(set)))


def loads(yaml: str, name: str = "<string>", set: Optional[Mapping[str, float]] = None) -> "Model":
    """Loads and compiles a model from YAML text; ``name`` stands for the file in messages."""
    return Model(_kanedyn.loads(yaml, name, _overrides(set)))


def _fill(base: np.ndarray, names: list[str], values: Values, what: str) -> np.ndarray:
    """``base`` with ``values`` (a mapping name -> value, or a full array) put in."""
    out = np.array(base, dtype=float)
    if values is None:
        return out
    if isinstance(values, Mapping):
        for name, v in values.items():
            try:
                out[names.index(name)] = float(v)
            except ValueError:
                raise KeyError(f"unknown {what} '{name}'; the model's are {', '.join(names)}") from None
        return out
    arr = np.asarray(values, dtype=float)
    if arr.shape != out.shape:
        raise ValueError(f"{what} array must have shape {out.shape}, got {arr.shape}")
    return arr.copy()


def _given(names: list[str], values: Values) -> list[str]:
    """The names a call sets itself (a mapping's keys; every name for a full array)."""
    if values is None:
        return []
    if isinstance(values, Mapping):
        return [str(k) for k in values]
    return list(names)


class Model:
    """A compiled model (immutable; safe to share between threads).

    Names are lists in the model's order; arrays (q, u, parameters) follow the same order.
    """

    __slots__ = ("_core", "impulse")

    def __init__(self, core: _kanedyn.Model):
        self._core = core
        # The solve itself, bound once: no Python frame between the caller and C++ (per-call cost).
        self.impulse = core.impulse

    def __repr__(self) -> str:
        return (f"<kanedyn.Model '{self.name}' from {self.file}: coordinates {self.coordinates}, "
                f"speeds {self.speeds}>")

    name = property(lambda self: self._core.name, doc="the model's name:")
    file = property(lambda self: self._core.file, doc="the file it was read from")
    coordinates = property(lambda self: self._core.coordinates, doc="coordinate names (q)")
    speeds = property(lambda self: self._core.speeds, doc="speed names (u)")
    independent_speeds = property(lambda self: self._core.independent_speeds)
    dependent_speeds = property(lambda self: self._core.dependent_speeds,
                                doc="speeds eliminated by the constraints")
    solved_coordinates = property(lambda self: self._core.solved_coordinates,
                                  doc="coordinates the state's solve: finds from the holonomic constraints")
    impacts = property(lambda self: self._core.impacts, doc="impact names of the impulse problem")
    points = property(lambda self: self._core.points)
    bodies = property(lambda self: self._core.bodies)

    @property
    def parameters(self) -> dict[str, float]:
        """Parameter values (after ``set=``) in the file's order."""
        return dict(zip(self._core.parameter_names, self._core.default_parameters.tolist()))

    @property
    def file_state(self):
        """The file's ``state:`` prepared (coordinates solved, dependent speeds completed)."""
        if not self._core.has_state:
            raise _errors().ModelError("the model has no 'state:' section", self.file)
        return self._core.base_state()

    def state(self, q: Values = None, u: Values = None, t: Optional[float] = None,
              parameters: Values = None, solve: bool = True):
        """A state from the file's (or zeros), with the given values put in.

        ``q``, ``u`` and ``parameters`` are mappings name -> value or full arrays. With ``solve``,
        the coordinates of the file's ``solve:`` are found from the holonomic constraints, their
        given values serving as Newton's starting guess; without, the holonomic constraints must
        hold at ``q``. Either way the state gets the file's checks (unit quaternions, physical
        masses) and the dependent speeds follow from the constraints.
        """
        base = self._core.base_state()
        return self._core.make_state(
            _fill(base.q, self.coordinates, q, "coordinate"),
            _fill(base.u, self.speeds, u, "speed"),
            base.t if t is None else float(t),
            _fill(base.parameters, self._core.parameter_names, parameters, "parameter"),
            "solve" if solve else "check", _given(self.coordinates, q) + _given(self.speeds, u))

    def _at(self, q: Values, t: Optional[float] = None, parameters: Values = None):
        # Kinematic quantities exist at any q: the constraints need not hold there.
        base = self._core.base_state()
        return self._core.make_state(
            _fill(base.q, self.coordinates, q, "coordinate"), base.u, base.t if t is None else float(t),
            _fill(base.parameters, self._core.parameter_names, parameters, "parameter"), "speeds",
            _given(self.coordinates, q))

    def mass_matrix(self, q: Values = None, t: Optional[float] = None, parameters: Values = None) -> np.ndarray:
        """The generalized mass matrix Q (nu x nu) at configuration ``q``."""
        return self._core.kinematics(self._at(q, t, parameters))["Q"]

    def constraint_matrices(self, q: Values = None, t: Optional[float] = None,
                            parameters: Values = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(C, A, B) at ``q``: the constraints C u + c = 0 and u_D = A u_I + B (Eq. 17-19)."""
        k = self._core.kinematics(self._at(q, t, parameters))
        if "A" not in k:
            n = len(self.speeds)
            return k["C"], np.zeros((0, n)), np.zeros(0)
        return k["C"], k["A"], k["B"]

    def partial_velocities(self, q: Values = None, t: Optional[float] = None,
                           parameters: Values = None) -> dict[str, np.ndarray]:
        """Each point's partial velocities v_r of N (3 x nu), with N components, at ``q``."""
        return self._core.kinematics(self._at(q, t, parameters))["v_r_N"]

    def partial_angular_velocities(self, q: Values = None, t: Optional[float] = None,
                                   parameters: Values = None, frame: str = "B") -> dict[str, np.ndarray]:
        """Each body B's partial angular velocities w_r of B in N (3 x nu) at ``q``.

        ``frame="B"`` (the default, as before): components in the body's own frame, as the engine
        keeps them (Kane's w_r . I . w_s with I the body-frame inertia). ``frame="N"``: components
        in the inertial frame, R_NB w_r_B, to combine with ``partial_velocities`` (a momentum sum).
        """
        if frame not in ("B", "N"):
            raise ValueError(f"frame must be 'B' (body components) or 'N' (inertial components), got {frame!r}")
        return self._core.kinematics(self._at(q, t, parameters))["w_r_B" if frame == "B" else "w_r_N"]

    def solve_configuration(self, q_guess: Values = None) -> np.ndarray:
        """The coordinates with those of ``solve:`` found by Newton from ``q_guess``."""
        return self.state(q=q_guess, solve=True).q

    def jacobians(self, state=None, variables: Optional[list[str]] = None):
        """Derivatives of the exit speeds and impulses with respect to ``variables`` (all when None;
        one name may be given as a string)."""
        if isinstance(variables, str):
            variables = [variables]
        return self._core.jacobians(state, list(variables or []))

    @property
    def sensitivity_variables(self) -> list[str]:
        return self._core.sensitivity_variables

    def impulse_batch(self, state=None, threads: int = 0, **values: "np.typing.ArrayLike") -> dict[str, np.ndarray]:
        """The impulse problem at every value of one or more state variables, on all cores.

        ``m.impulse_batch(q1=np.linspace(0, 1.2, 10**6))``: each keyword names an independent
        coordinate, a parameter or an independent speed; arrays of equal length. Returns arrays
        with one row per value: q, speeds_before, speeds_after, impulses, kinetic_energy (before,
        after). Equal to a loop of ``m.impulse(m.state(...))`` on the same assembly branch.
        """
        if not values:
            raise TypeError("impulse_batch needs at least one variable, e.g. q1=np.linspace(0, 1.2, 100)")
        names = list(values)
        columns = [np.asarray(v, dtype=float).ravel() for v in values.values()]
        if len({c.size for c in columns}) != 1:
            raise ValueError("impulse_batch: the arrays must have equal length")
        out = self._core.impulse_batch(names, np.column_stack(columns), state, threads)
        out["values"] = dict(zip(names, columns))
        return out

    def linearize(self, state=None, keep: Optional[list[str]] = None, inputs: Optional[list[str]] = None) -> dict:
        """x' = A x + B w about ``state`` (the file's when None), as ``kanedyn linearize``.

        A dict: ``states``, ``inputs``, ``dropped``, ``A``, ``B``, ``eigenvalues`` (complex, by
        decreasing real part), ``acceleration_residual``, and with the second-order form
        ``coordinates``, ``M``, ``C``, ``K``, ``F`` (M q'' + C q' + K q = F w). ``keep`` and
        ``inputs`` override the file's ``linearize:`` section (docs/linearize.md).
        """
        return self._core.linearize(state, list(keep or []), None if inputs is None else list(inputs))

    def simulate(self, duration: Optional[float] = None, state=None):
        """The model's ``simulate:`` run from ``state`` (``m.state(...)``; the file's when None), for
        ``duration`` instead of the file's when given. The model is not reloaded: a Newton loop
        over initial states (a periodic orbit) calls this directly."""
        return self._core.simulate(state, duration)

    def equations(self, latex: bool = False) -> str:
        """What ``kanedyn equations`` prints (LaTeX with ``latex=True``)."""
        return self._core.equations(latex)


def _errors():
    from . import errors
    return errors
