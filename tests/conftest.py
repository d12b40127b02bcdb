"""Shared fixtures: robots are loaded once per test session."""

from __future__ import annotations

import pytest

from zmpq.biped import Biped
from zmpq.description import known_robots

ROBOT_NAMES = tuple(known_robots())


@pytest.fixture(scope="session")
def bipeds() -> dict[str, Biped]:
    """Every bundled robot, by name."""
    return {name: Biped.load(name) for name in ROBOT_NAMES}


@pytest.fixture(scope="session")
def talos(bipeds: dict[str, Biped]) -> Biped:
    """The default robot."""
    return bipeds["talos"]
