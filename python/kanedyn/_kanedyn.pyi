# Type stubs of the extension kanedyn._kanedyn (python/src); the package's public API is in
# kanedyn/model.py and kanedyn/attitude.py.
from typing import Any, Optional

import numpy as np
import numpy.typing as npt

class State:
    @property
    def q(self) -> npt.NDArray[np.float64]: ...
    @property
    def u(self) -> npt.NDArray[np.float64]: ...
    @property
    def t(self) -> float: ...
    @property
    def parameters(self) -> npt.NDArray[np.float64]: ...
    def as_dict(self) -> dict[str, Any]: ...

class ImpulseResult:
    method: str
    speeds_before: npt.NDArray[np.float64]
    speeds_after: npt.NDArray[np.float64]
    impulses: npt.NDArray[np.float64]
    constraint_impulses: npt.NDArray[np.float64]
    kinetic_energy: tuple[float, float]
    T: npt.NDArray[np.float64]
    E: npt.NDArray[np.float64]
    condition: float
    constraint_residual: float
    warnings: list[str]
    def as_dict(self) -> dict[str, Any]: ...

class Jacobians:
    variables: list[str]
    speeds_after: npt.NDArray[np.float64]
    impulses: npt.NDArray[np.float64]
    kinetic_energy_before: npt.NDArray[np.float64]
    kinetic_energy_after: npt.NDArray[np.float64]
    result: ImpulseResult

class Simulation:
    t: npt.NDArray[np.float64]
    q: npt.NDArray[np.float64]
    u: npt.NDArray[np.float64]
    energy: npt.NDArray[np.float64]
    residuals: npt.NDArray[np.float64]
    events: list[dict[str, Any]]
    steps: int
    projections: int

class Model:
    name: str
    file: str
    coordinates: list[str]
    speeds: list[str]
    independent_speeds: list[str]
    dependent_speeds: list[str]
    solved_coordinates: list[str]
    impacts: list[str]
    points: list[str]
    bodies: list[str]
    parameter_names: list[str]
    default_parameters: npt.NDArray[np.float64]
    has_state: bool
    has_impulse: bool
    has_simulate: bool
    sensitivity_variables: list[str]
    def base_state(self) -> State: ...
    def make_state(self, q: npt.ArrayLike, u: npt.ArrayLike, t: float, parameters: npt.ArrayLike,
                   prepare: str = "solve", given: list[str] = ...) -> State: ...
    def impulse(self, state: Optional[State] = None, method: Optional[str] = None) -> ImpulseResult: ...
    def kinematics(self, state: State) -> dict[str, Any]: ...
    def jacobians(self, state: Optional[State] = None, variables: list[str] = ...) -> Jacobians: ...
    def impulse_batch(self, names: list[str], values: npt.ArrayLike, state: Optional[State] = None,
                      threads: int = 0) -> dict[str, npt.NDArray[np.float64]]: ...
    def linearize(self, state: Optional[State] = None, keep: list[str] = ..., inputs: Optional[list[str]] = None) -> dict[str, Any]: ...
    def simulate(self, state: Optional[State] = None, duration: Optional[float] = None) -> Simulation: ...
    def equations(self, latex: bool = False) -> str: ...
    def _time_impulse(self, n: int) -> float: ...
    def _time_sweep(self, range: str) -> float: ...

def load(path: str, overrides: list[tuple[str, float]] = ...) -> Model: ...
def loads(yaml: str, name: str = "<string>", overrides: list[tuple[str, float]] = ...) -> Model: ...
def attitude_studies(source: str, is_text: bool, name: str = "<dict>") -> tuple[str, list[npt.NDArray[np.float64]]]: ...
def attitude_monte_carlo(source: str, is_text: bool, name: str, runs: int, seed: int = 1) -> str: ...
