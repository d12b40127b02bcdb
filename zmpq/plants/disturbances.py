"""Disturbances applied to a plant and unknown to the controller: pushes, payloads."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from zmpq.exceptions import InvalidParameterError
from zmpq.validation import finite, positive, vector

AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}
"""Named push directions (world axes)."""


@dataclass(frozen=True)
class Push:
    """A constant force on the trunk during a time window.

    Attributes:
        force: Force magnitude, in N (negative pushes the other way).
        direction: Unit direction in the world, or an axis name of :data:`AXES`.
        start: Start time, in s.
        duration: Duration, in s.
        point_in_trunk: Application point in the trunk frame, in m.
    """

    force: float
    direction: tuple[float, float, float] | str = "y"
    start: float = 0.0
    duration: float = 0.1
    point_in_trunk: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        finite("force", self.force)
        finite("start", self.start)
        positive("duration", self.duration)
        if isinstance(self.direction, str) and self.direction not in AXES:
            raise InvalidParameterError("direction", self.direction, f"one of {sorted(AXES)}")
        norm = float(np.linalg.norm(vector("direction", self.unit_direction_raw, 3)))
        if norm == 0.0:
            raise InvalidParameterError("direction", self.direction, "a non-zero vector")
        vector("point_in_trunk", self.point_in_trunk, 3)

    @property
    def unit_direction_raw(self) -> tuple[float, float, float]:
        """Direction as given (axis names resolved), not normalised."""
        if isinstance(self.direction, str):
            return AXES[self.direction]
        return self.direction

    @property
    def force_in_world(self) -> NDArray:
        """Force vector in the world while the push acts, in N."""
        direction = np.asarray(self.unit_direction_raw, dtype=float)
        return self.force * direction / np.linalg.norm(direction)

    @property
    def impulse(self) -> float:
        """Impulse magnitude ``|force| * duration``, in N s."""
        return abs(self.force) * self.duration

    def active(self, time: float) -> bool:
        """Whether the push acts at ``time`` (s): ``start <= time < end``."""
        return self.start <= time < self.start + self.duration


@dataclass(frozen=True)
class Payload:
    """A point-like mass rigidly fixed to the trunk.

    Attributes:
        mass: In kg.
        offset_in_trunk: Position of the mass in the trunk frame, in m.
        radius: Radius of the solid sphere used for its rotational inertia, in m.
    """

    mass: float
    offset_in_trunk: tuple[float, float, float] = field(default=(0.0, 0.0, 0.0))
    radius: float = 0.05

    def __post_init__(self) -> None:
        positive("mass", self.mass)
        positive("radius", self.radius)
        vector("offset_in_trunk", self.offset_in_trunk, 3)
