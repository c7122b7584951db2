"""Fixtures of the MPC tests: the stand-in model (fast unit tests) and the Puma model (study)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

from standin import standin_model  # noqa: E402


@pytest.fixture(scope="session")
def standin():
    return standin_model()


@pytest.fixture(scope="session")
def standin_light():
    return standin_model(mass_scale=0.9)
