"""Swing-foot task: track the planned pose of every sole not in contact."""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from zmpq.stabilizer.model_state import ModelState
from zmpq.stabilizer.tasks.rotation import yaw_error
from zmpq.stabilizer.tasks.task import Task
from zmpq.walk_plan import WalkPlan


class SwingFootTask(Task):
    r"""Sole pose tracking for the feet in the air.

    For a swing sole with position :math:`p`, rotation :math:`R`, spatial
    velocity :math:`(\dot p, \omega)` (world axes) and planned
    :math:`(p^*, \psi^*)` (position and yaw, the sole kept flat):

    .. math::

        a^* = \begin{bmatrix} \ddot p^* + K_p (p^* - p) + K_d (\dot p^* - \dot p) \\
        K_p \log(R_z(\psi^*) R^\top) + K_d (\dot\psi^* e_z - \omega) \end{bmatrix},
        \qquad \lVert J \ddot q + \dot J \dot q - a^* \rVert^2 .

    A foot that the plan already puts on the ground but that has not touched
    it yet (late touchdown) keeps descending: its vertical row becomes
    :math:`K_d (-v_{land} - \dot p_z)`.

    Args:
        weight: Task weight.
        stiffness: :math:`K_p`, in 1/s^2.
        damping: :math:`K_d`, in 1/s.
        landing_speed: :math:`v_{land}`, in m/s.
    """

    def __init__(
        self, weight: float, stiffness: float, damping: float, landing_speed: float = 0.05
    ) -> None:
        super().__init__(weight)
        self.stiffness = stiffness
        self.damping = damping
        self.landing_speed = landing_speed

    def desired_acceleration(
        self, state: ModelState, plan: WalkPlan, tick: int, side: str
    ) -> NDArray:
        """Desired spatial acceleration ``(6,)`` of a swing sole (world axes)."""
        foot = plan.foot(side)
        late = side in plan.support_sides(tick)  # late touchdown: keep descending
        return swing_target(
            (foot.acceleration[tick], foot.position[tick], foot.velocity[tick]),
            (foot.yaw[tick], foot.yaw_rate[tick]),
            (state.sole_positions[side], state.sole_velocities[side], state.sole_rotations[side]),
            (self.stiffness, self.damping),
            -self.landing_speed if late else math.nan,
        )

    def residual(self, state: ModelState, plan: WalkPlan, tick: int) -> tuple[NDArray, NDArray]:
        """Stacked rows of the soles not in ``state.stance`` (none if both)."""
        swing = [side for side in ("left", "right") if side not in state.stance]
        if not swing:
            return np.zeros((0, state.nv)), np.zeros(0)
        targets = [
            self.desired_acceleration(state, plan, tick, side) - state.sole_drifts[side]
            for side in swing
        ]
        if len(swing) == 1:
            return state.sole_jacobians[swing[0]], targets[0]
        return np.vstack([state.sole_jacobians[side] for side in swing]), np.concatenate(targets)


@njit(cache=True)
def swing_target(
    reference: tuple[NDArray, NDArray, NDArray],
    yaw: tuple[float, float],
    sole: tuple[NDArray, NDArray, NDArray],
    gains: tuple[float, float],
    landing_velocity: float,
) -> NDArray:
    """The target of :class:`SwingFootTask` for one sole, ``(6,)``, in one compiled call.

    Args:
        reference: Planned acceleration (m/s^2), position (m) and velocity (m/s).
        yaw: Planned yaw (rad) and yaw rate (rad/s).
        sole: Sole position (m), spatial velocity ``(6,)`` and rotation ``(3, 3)``.
        gains: :math:`K_p` (1/s^2) and :math:`K_d` (1/s).
        landing_velocity: Vertical velocity to descend at (m/s, negative)
            when the foot is late, NaN otherwise.
    """
    acceleration, position, velocity = reference
    sole_position, sole_velocity, rotation = sole
    stiffness, damping = gains
    target = np.empty(6)
    for i in range(3):
        target[i] = (
            acceleration[i]
            + stiffness * (position[i] - sole_position[i])
            + damping * (velocity[i] - sole_velocity[i])
        )
    if not math.isnan(landing_velocity):
        target[2] = damping * (landing_velocity - sole_velocity[2])
    error = yaw_error(yaw[0], rotation)
    for i in range(3):
        target[3 + i] = stiffness * error[i] - damping * sole_velocity[3 + i]
    target[5] += damping * yaw[1]
    return target
