"""Shared fixtures: the source tree's examples; kanedyn is imported from PYTHONPATH=build/python."""

import pathlib

import pytest

import kanedyn

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"


@pytest.fixture(scope="session")
def fourbar():
    return kanedyn.load(EXAMPLES / "fourbar.yaml")
