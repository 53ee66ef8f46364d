"""Shared fixtures: the source tree's examples; kanedyn is imported from PYTHONPATH=build/python.

Under ctest (python/CMakeLists.txt sets KANEDYN_NO_SKIP=1) a skipped test is a failure: a tool the
suite needs (jupyter-nbconvert, ...) that is missing must not let its test vanish.
"""

import os
import pathlib

import pytest

import kanedyn

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
# The built `kanedyn` program (set by ctest; by hand: KANEDYN_CLI=build/bin/kanedyn).
CLI = os.environ.get("KANEDYN_CLI", str(ROOT / "build" / "bin" / "kanedyn"))


@pytest.fixture(scope="session")
def fourbar():
    return kanedyn.load(EXAMPLES / "fourbar.yaml")


NO_SKIP = os.environ.get("KANEDYN_NO_SKIP") == "1"


def _fail_skip(report):
    if NO_SKIP and report.skipped and not hasattr(report, "wasxfail"):
        reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else str(report.longrepr)
        report.outcome = "failed"
        report.longrepr = f"skipped under KANEDYN_NO_SKIP=1 (a skip is a failure here): {reason}"


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    _fail_skip(outcome.get_result())


@pytest.hookimpl(hookwrapper=True)
def pytest_make_collect_report(collector):
    outcome = yield
    _fail_skip(outcome.get_result())
