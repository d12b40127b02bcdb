"""Abstract plant: what a controller can drive and measure."""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray


@dataclass(frozen=True)
class Fall:
    """Why and when a plant fell.

    Attributes:
        time: Simulated time of the fall, in s.
        reason: Human-readable cause, e.g. ``"left sole CoP left the sole"``.
    """

    time: float
    reason: str


class Plant(ABC):
    """A simulated (or real) biped driven by joint torques.

    Control and learning code talk to a plant only through this interface,
    so the same loop runs against the analytic plant, another physics engine
    or hardware. Wrenches are ``[f, n]``: force (N) and moment about the
    world origin (N m), world axes, exerted by the ground on the robot.

    Subclasses call ``super().__init__()`` and keep two attributes up to date
    after every step: ``_wrenches``, the ground wrench per sole in contact,
    and ``_fall``, the first :class:`Fall` detected (or ``None``).
    """

    def __init__(self) -> None:
        self._wrenches: dict[str, NDArray] = {}
        self._fall: Fall | None = None

    @property
    @abstractmethod
    def time(self) -> float:
        """Simulated time, in s."""

    @property
    @abstractmethod
    def q(self) -> NDArray:
        """Measured configuration ``(19,)`` (base in m + quaternion, joints in rad)."""

    @property
    @abstractmethod
    def v(self) -> NDArray:
        """Measured velocity ``(18,)`` (Pinocchio free-flyer convention)."""

    @property
    @abstractmethod
    def contacts(self) -> tuple[str, ...]:
        """Sides whose soles touch the ground (what force sensors would report)."""

    @abstractmethod
    def set_planned_contacts(self, sides: tuple[str, ...]) -> None:
        """Tell the plant which soles the walk wants on the ground.

        Soles not listed lift off; listed soles touch down once they reach
        the ground.
        """

    @abstractmethod
    def step(self, torques: NDArray, dt: float) -> None:
        """Advance by ``dt`` (s) with joint ``torques`` (N m, ``(12,)``)."""

    def contact_wrenches(self) -> dict[str, NDArray]:
        """Ground wrench ``(6,)`` on each sole in contact, about the world origin."""
        return dict(self._wrenches)

    def measured_zmp(self) -> NDArray:
        """CoP ``[x, y]`` of the contact wrenches on ``z = 0``, in m (NaN if none)."""
        return ground_cop(self._wrenches)

    def fall(self) -> Fall | None:
        """The first fall detected so far, or ``None``."""
        return self._fall


def ground_cop(wrenches: Mapping[str, NDArray]) -> NDArray:
    """CoP ``[x, y]`` on ``z = 0`` of sole wrenches about the world origin, in m.

    Returns NaN when no sole carries a positive normal force (no CoP exists).
    Shared by the plants' :meth:`Plant.measured_zmp`.
    """
    if not wrenches:
        return np.full(2, np.nan)
    total = np.zeros(6)
    for wrench in wrenches.values():
        total += wrench
    if total[2] <= 0.0:
        return np.full(2, np.nan)
    return np.array([-total[4] / total[2], total[3] / total[2]])
