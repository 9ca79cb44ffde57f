"""Shared fixtures of the Python tests: the source tree, the built programs, the example planner,
a one-robot scene."""

import importlib.util
import json
import os
import pathlib

import pytest

import sage_harness as sh

SOURCE_DIR = pathlib.Path(os.environ.get("SAGE_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
BINARY_DIR = pathlib.Path(os.environ.get("SAGE_BINARY_DIR", SOURCE_DIR / "build"))


@pytest.fixture
def source_dir():
    return SOURCE_DIR


@pytest.fixture
def binary_dir():
    return BINARY_DIR


@pytest.fixture
def example():
    """examples/goal_seeking_planner.py as a module."""
    spec = importlib.util.spec_from_file_location(
        "goal_seeking_planner", SOURCE_DIR / "examples" / "goal_seeking_planner.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture
def one_robot():
    """The open example's robot 0 alone: 14 m diagonally across an empty arena."""
    d = json.loads((SOURCE_DIR / "scenarios" / "open.json").read_text())
    d["robots"] = d["robots"][:1]
    d["entities"] = []
    return sh.scenario_from_dict(d, "one_robot")
