"""Trunk orientation task: keep the trunk upright, facing between the feet."""

from __future__ import annotations

import math

from numba import njit
from numpy.typing import NDArray

from zmpq.stabilizer.model_state import ModelState
from zmpq.stabilizer.tasks.rotation import yaw_error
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
        target = trunk_target(
            (plan.left_foot.yaw[tick], plan.right_foot.yaw[tick]),
            (state.trunk_rotation, state.trunk_velocity, state.trunk_drift),
            (self.stiffness, self.damping),
        )
        return state.trunk_jacobian, target


@njit(cache=True)
def trunk_target(
    yaws: tuple[float, float], trunk: tuple[NDArray, NDArray, NDArray], gains: tuple[float, float]
) -> NDArray:
    """The target of :class:`TrunkOrientationTask`, ``(3,)``, in one compiled call.

    Args:
        yaws: Planned yaws of the two soles, in rad (the target is their mean angle).
        trunk: Trunk rotation ``(3, 3)``, angular velocity (rad/s) and
            angular drift (rad/s^2).
        gains: :math:`K_p` (1/s^2) and :math:`K_d` (1/s).
    """
    rotation, velocity, drift = trunk
    yaw = math.atan2(math.sin(yaws[0]) + math.sin(yaws[1]), math.cos(yaws[0]) + math.cos(yaws[1]))
    return gains[0] * yaw_error(yaw, rotation) - gains[1] * velocity - drift
