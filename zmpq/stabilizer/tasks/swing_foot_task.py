"""Swing-foot task: track the planned pose of every sole not in contact."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from zmpq.stabilizer.model_state import ModelState
from zmpq.stabilizer.tasks.rotation import rotation_error_in_world, yaw_rotation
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
        velocity = state.sole_velocities[side]
        target = np.empty(6)
        target[:3] = (
            foot.acceleration[tick]
            + self.stiffness * (foot.position[tick] - state.sole_positions[side])
            + self.damping * (foot.velocity[tick] - velocity[:3])
        )
        if side in plan.support_sides(tick):  # late touchdown: keep descending
            target[2] = self.damping * (-self.landing_speed - velocity[2])
        rotation_error = rotation_error_in_world(
            yaw_rotation(foot.yaw[tick]), state.sole_rotations[side]
        )
        target[3:] = self.stiffness * rotation_error - self.damping * velocity[3:]
        target[5] += self.damping * foot.yaw_rate[tick]
        return target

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
