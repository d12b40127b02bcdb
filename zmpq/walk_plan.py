"""The result of planning a walk: references for the stabilizer, tick by tick.

A :class:`WalkPlan` is what the planning layer hands to the stabilization
layer. Every array is sampled at the control period ``dt`` (in s) and has one
row per tick. Feet are described on flat ground by the position of the sole
frame's origin (in m, world frame) and its yaw (in rad).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from zmpq.exceptions import InvalidInputError
from zmpq.validation import positive

CONTACT_PHASES = ("double", "left", "right")
"""Contact phase names: both feet, left foot only, right foot only."""


@dataclass(frozen=True)
class FootTrajectory:
    """Trajectory of one sole on flat ground.

    Attributes:
        position: ``(N, 3)`` sole origin in the world, in m.
        velocity: ``(N, 3)`` in m/s.
        acceleration: ``(N, 3)`` in m/s^2.
        yaw: ``(N,)`` sole yaw about the vertical, in rad.
        yaw_rate: ``(N,)`` in rad/s.
    """

    position: NDArray
    velocity: NDArray
    acceleration: NDArray
    yaw: NDArray
    yaw_rate: NDArray

    @classmethod
    def still(cls, position: NDArray, yaw: float, ticks: int) -> FootTrajectory:
        """A foot that stays at ``position`` (m) with ``yaw`` (rad)."""
        position = np.tile(np.asarray(position, dtype=float), (ticks, 1))
        zeros = np.zeros((ticks, 3))
        return cls(position, zeros, zeros.copy(), np.full(ticks, float(yaw)), np.zeros(ticks))


@dataclass(frozen=True)
class WalkPlan:
    """A planned walk sampled at the control period.

    Attributes:
        dt: Control period, in s.
        time: ``(N,)`` tick times, in s.
        com_position: ``(N, 3)`` planned CoM, in m.
        com_velocity: ``(N, 3)`` in m/s.
        com_acceleration: ``(N, 3)`` in m/s^2.
        zmp_reference: ``(N, 2)`` ZMP reference the planner tracked, in m.
        zmp_planned: ``(N, 2)`` cart-table ZMP of the planned CoM, in m.
        left_foot: Left sole trajectory.
        right_foot: Right sole trajectory.
        contact: ``(N,)`` contact phase per tick, one of :data:`CONTACT_PHASES`.
    """

    dt: float
    time: NDArray
    com_position: NDArray
    com_velocity: NDArray
    com_acceleration: NDArray
    zmp_reference: NDArray
    zmp_planned: NDArray
    left_foot: FootTrajectory
    right_foot: FootTrajectory
    contact: NDArray

    def __post_init__(self) -> None:
        positive("dt", self.dt)
        ticks = len(self.time)
        for name in (
            "com_position",
            "com_velocity",
            "com_acceleration",
            "zmp_reference",
        ):
            if len(getattr(self, name)) != ticks:
                raise InvalidInputError(name, getattr(self, name), f"must have {ticks} rows")
        unknown = set(np.unique(self.contact)) - set(CONTACT_PHASES)
        if unknown:
            raise InvalidInputError("contact", sorted(unknown), f"must be in {CONTACT_PHASES}")

    def __len__(self) -> int:
        return len(self.time)

    @property
    def duration(self) -> float:
        """Duration of the plan, in s."""
        return float(self.time[-1] - self.time[0]) + self.dt

    def foot(self, side: str) -> FootTrajectory:
        """The trajectory of the ``"left"`` or ``"right"`` sole."""
        if side == "left":
            return self.left_foot
        if side == "right":
            return self.right_foot
        raise InvalidInputError("side", side, "must be 'left' or 'right'")

    def support_sides(self, tick: int) -> tuple[str, ...]:
        """Feet in contact at ``tick``: ``("left", "right")``, ``("left",)``..."""
        phase = self.contact[tick]
        return ("left", "right") if phase == "double" else (str(phase),)

    def to_dataframe(self) -> pd.DataFrame:
        """All references as one DataFrame, a row per tick, SI units in names."""
        columns: dict[str, NDArray] = {"time_s": self.time}
        for name, array, axes in (
            ("com", self.com_position, "xyz"),
            ("com_vel", self.com_velocity, "xyz"),
            ("com_acc", self.com_acceleration, "xyz"),
            ("zmp_ref", self.zmp_reference, "xy"),
            ("zmp_planned", self.zmp_planned, "xy"),
        ):
            unit = {"com": "m", "com_vel": "mps", "com_acc": "mps2"}.get(name, "m")
            for i, axis in enumerate(axes):
                columns[f"{name}_{axis}_{unit}"] = array[:, i]
        for side in ("left", "right"):
            foot = self.foot(side)
            for i, axis in enumerate("xyz"):
                columns[f"{side}_foot_{axis}_m"] = foot.position[:, i]
                columns[f"{side}_foot_v{axis}_mps"] = foot.velocity[:, i]
            columns[f"{side}_foot_yaw_rad"] = foot.yaw
        columns["contact"] = self.contact
        return pd.DataFrame(columns)

    @classmethod
    def standing(
        cls,
        com_position: NDArray,
        left_foot_position: NDArray,
        right_foot_position: NDArray,
        duration: float,
        dt: float = 0.005,
        left_yaw: float = 0.0,
        right_yaw: float = 0.0,
    ) -> WalkPlan:
        """A plan that stands still in double support.

        Args:
            com_position: CoM to hold, in m.
            left_foot_position: Left sole origin, in m.
            right_foot_position: Right sole origin, in m.
            duration: Length of the plan, in s.
            dt: Control period, in s.
            left_yaw: Left sole yaw, in rad.
            right_yaw: Right sole yaw, in rad.
        """
        ticks = round(positive("duration", duration) / positive("dt", dt))
        com = np.tile(np.asarray(com_position, dtype=float), (ticks, 1))
        zeros = np.zeros((ticks, 3))
        return cls(
            dt=dt,
            time=np.arange(ticks) * dt,
            com_position=com,
            com_velocity=zeros,
            com_acceleration=zeros.copy(),
            zmp_reference=com[:, :2].copy(),
            zmp_planned=com[:, :2].copy(),
            left_foot=FootTrajectory.still(left_foot_position, left_yaw, ticks),
            right_foot=FootTrajectory.still(right_foot_position, right_yaw, ticks),
            contact=np.full(ticks, "double"),
        )
