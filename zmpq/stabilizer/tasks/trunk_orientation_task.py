"""Trunk orientation task: keep the trunk upright, facing between the feet."""

from __future__ import annotations

import math

from numpy.typing import NDArray

from zmpq.stabilizer.model_state import ModelState
from zmpq.stabilizer.tasks.rotation import rotation_error_in_world, yaw_rotation
from zmpq.stabilizer.tasks.task import Task
from zmpq.walk_plan import WalkPlan


class TrunkOrientationTask(Task):
    r"""Angular acceleration of the trunk towards an upright, yawed target.

    The target is :math:`R^* = R_z(\bar\psi)`, :math:`\bar\psi` the mean of
    the planned sole yaws, and

    .. math::

        \dot\omega^* = K_p \log(R^* R^\top) - K_d\, \omega, \qquad
        \lVert J_\omega \ddot q + \dot J_\omega \dot q - \dot\omega^* \rVert^2 .

    A low weight lets the trunk rotate a little when the CoM task needs
    angular momentum (hip strategy).

    Args:
        weight: Task weight.
        stiffness: :math:`K_p`, in 1/s^2.
        damping: :math:`K_d`, in 1/s.
    """

    def __init__(self, weight: float, stiffness: float, damping: float) -> None:
        super().__init__(weight)
        self.stiffness = stiffness
        self.damping = damping

    def residual(self, state: ModelState, plan: WalkPlan, tick: int) -> tuple[NDArray, NDArray]:
        """``(J_omega, omega_dot* - J_omega_dot v)`` of the trunk frame."""
        yaw = _mean_angle(plan.left_foot.yaw[tick], plan.right_foot.yaw[tick])
        error = rotation_error_in_world(yaw_rotation(yaw), state.trunk_rotation)
        target = self.stiffness * error - self.damping * state.trunk_velocity
        return state.trunk_jacobian, target - state.trunk_drift


def _mean_angle(a: float, b: float) -> float:
    return math.atan2(math.sin(a) + math.sin(b), math.cos(a) + math.cos(b))
