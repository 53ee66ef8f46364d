"""Attitude stabilization without rate measurement (docs/attitude.md): a scenario's controllers
run and analysed, or a Monte Carlo summary, as the ``kanedyn attitude`` command reports them."""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from typing import Any, Union

from . import _kanedyn

# Columns of each study's ``history`` array.
HISTORY_COLUMNS = ["t", "eta", "eps1", "eps2", "eps3", "w1", "w2", "w3", "x1", "x2", "x3",
                   "xi1", "xi2", "xi3", "u1", "u2", "u3"]


def _source(scenario: Union[str, os.PathLike, Mapping[str, Any]]) -> tuple[str, bool, str]:
    if isinstance(scenario, Mapping):
        # JSON is YAML: a dict in the scenario file's layout reads as the file would.
        return json.dumps(scenario), True, "<dict>"
    return os.fspath(scenario), False, os.fspath(scenario)


def run(scenario: Union[str, os.PathLike, Mapping[str, Any]]) -> dict[str, Any]:
    """Runs every controller of a scenario (a file path or a dict in the file's layout).

    Returns the ``kanedyn attitude --json`` report (per controller: metrics, linearization with
    its eigenvalues, J_max by the formula and by bisection) with each controller's time history
    added under ``"history"`` (rows as in ``HISTORY_COLUMNS``).
    """
    text, is_text, name = _source(scenario)
    report, histories = _kanedyn.attitude_studies(text, is_text, name)
    out = json.loads(report)
    for study, history in zip(_studies(out), histories):
        study["history"] = history
    return out


def monte_carlo(scenario: Union[str, os.PathLike, Mapping[str, Any]], runs: int = 100,
                seed: int = 1) -> dict[str, Any]:
    """The Monte Carlo summary of ``kanedyn attitude --monte-carlo RUNS --seed SEED --json``.

    ``runs`` (cases per controller) must be 1 to 100000, as for the command; the command's warnings
    (sampled inertias beyond a law's bound, disturbances its integrator cannot cancel) are issued
    as ``kanedyn.KanedynWarning``."""
    text, is_text, name = _source(scenario)
    return json.loads(_kanedyn.attitude_monte_carlo(text, is_text, name, int(runs), int(seed)))


def _studies(report: dict[str, Any]) -> list[dict[str, Any]]:
    return report["runs"]  # one entry per controller, in the scenario's order
