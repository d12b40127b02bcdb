"""The interface of walk planners: one footstep plan in, one walk plan out."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from zmpq.footsteps import FootstepPlan, walking_frame
from zmpq.walk_plan import FootTrajectory, WalkPlan
from zmpq.zmp_reference import ZmpReference


class WalkPlanner(ABC):
    """Turns a footstep plan into CoM, ZMP and feet references.

    Concrete planners differ in how they find the CoM trajectory; all share
    the footsteps, the ZMP reference and the swing-foot curves, so their
    plans can be compared tick by tick.
    """

    name: ClassVar[str]
    """Short name used to pick the planner (``"preview"``, ``"placo"``)."""

    @abstractmethod
    def plan(self, footsteps: FootstepPlan, com_start: ArrayLike, dt: float) -> WalkPlan:
        """Plan a walk.

        Args:
            footsteps: Footsteps and contact phases.
            com_start: ``(3,)`` CoM at rest at the start, in m (its height
                above the soles is the planned CoM height unless the
                planner sets its own).
            dt: Control period, in s.

        Returns:
            The walk plan sampled at ``dt``; it starts and ends standing.
        """

    @staticmethod
    def standing_offset(footsteps: FootstepPlan, com_start: NDArray) -> NDArray:
        """CoM ground projection from the middle of the feet, in the walking frame (m)."""
        x, y, yaw = walking_frame(footsteps.initial["left"], footsteps.initial["right"])
        delta = com_start[:2] - np.array([x, y])
        c, s = np.cos(yaw), np.sin(yaw)
        return np.array([c * delta[0] + s * delta[1], -s * delta[0] + c * delta[1]])


def assemble_plan(
    reference: ZmpReference,
    com: NDArray,
    com_height: float,
    feet: dict[str, FootTrajectory],
    gravity: float,
    tracked_zmp: NDArray | None = None,
) -> WalkPlan:
    """A :class:`WalkPlan` from a horizontal CoM trajectory at constant height.

    Args:
        reference: The ZMP reference that was tracked.
        com: ``(N, 3, 2)`` horizontal CoM state (position, velocity,
            acceleration rows; x and y columns), SI units.
        com_height: CoM height above the ground, in m.
        feet: Foot trajectories keyed by side.
        gravity: Gravity, in m/s^2 (for the cart-table ZMP).
        tracked_zmp: ``(N, 2)`` ZMP the planner tracked, in m, if it is not
            ``reference.zmp``.
    """
    ticks = len(reference)
    ground = float(reference.footsteps.initial["left"].position[2])
    position = np.column_stack([com[:, 0], np.full(ticks, ground + com_height)])
    velocity = np.column_stack([com[:, 1], np.zeros(ticks)])
    acceleration = np.column_stack([com[:, 2], np.zeros(ticks)])
    zmp_planned = com[:, 0] - (com_height / gravity) * com[:, 2]
    return WalkPlan(
        dt=reference.dt,
        time=reference.time.copy(),
        com_position=position,
        com_velocity=velocity,
        com_acceleration=acceleration,
        zmp_reference=(reference.zmp if tracked_zmp is None else tracked_zmp).copy(),
        zmp_planned=zmp_planned,
        left_foot=feet["left"],
        right_foot=feet["right"],
        contact=reference.contact.copy(),
    )
