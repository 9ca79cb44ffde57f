"""Shared fixtures of the Python tests: the source tree, the built programs, a scratch folder."""

import os
import pathlib

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("SAGE_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
BINARY_DIR = pathlib.Path(os.environ.get("SAGE_BINARY_DIR", SOURCE_DIR / "build"))


@pytest.fixture
def source_dir():
    return SOURCE_DIR


@pytest.fixture
def binary_dir():
    return BINARY_DIR
