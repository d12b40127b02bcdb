r"""CoM task: track the planned CoM with divergent-component-of-motion feedback."""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from zmpq.stabilizer.model_state import ModelState
from zmpq.stabilizer.tasks.task import Task
from zmpq.walk_plan import WalkPlan
from zmpq.zmp import GRAVITY


class CoMTask(Task):
    r"""Desired CoM acceleration from the plan plus DCM (capture point) feedback.

    With :math:`\omega = \sqrt{g / z_c}` (planned CoM height :math:`z_c`), the
    DCM :math:`\xi = c + \dot c / \omega` obeys :math:`\dot \xi = \omega (\xi -
    p)` for the ZMP :math:`p`. Choosing :math:`p = p_{ref} + (1 + k/\omega) e`
    with :math:`e = \xi - \xi_{ref}` makes :math:`\dot e = -k e`. Through the
    cart-table model :math:`\ddot c = \omega^2 (c - p)` the horizontal CoM
    acceleration target is

    .. math::

        \ddot c^*_{xy} = \ddot c_{ref} + \omega^2 (c - c_{ref})
            - \omega (\omega + k) (\xi - \xi_{ref}),

    and the height follows a PD law. The cost is
    :math:`\lVert J_c \ddot q + \dot J_c \dot q - \ddot c^* \rVert^2`. The
    contact constraints of the QP keep the resulting ZMP in the support
    polygon, so a large error saturates at the polygon edge (ankle strategy).

    Args:
        weight: Task weight.
        dcm_gain: :math:`k`, in 1/s.
        height_stiffness: In 1/s^2.
        height_damping: In 1/s.

    Attributes:
        target_offset: Added to the planned CoM :math:`c_{ref}`, in m; set
            through :meth:`~zmpq.stabilizer.stabilizer.Stabilizer.set_gait_offsets`.
    """

    def __init__(
        self,
        weight: float,
        dcm_gain: float,
        height_stiffness: float,
        height_damping: float,
    ) -> None:
        super().__init__(weight)
        self.dcm_gain = dcm_gain
        self.height_stiffness = height_stiffness
        self.height_damping = height_damping
        self.target_offset = np.zeros(3)

    def desired_acceleration(self, state: ModelState, plan: WalkPlan, tick: int) -> NDArray:
        """The CoM acceleration target :math:`\\ddot c^*`, in m/s^2.

        Expanding the DCM law gives a PD on the CoM with gains
        :math:`k \\omega` (1/s^2) and :math:`\\omega + k` (1/s) horizontally.
        """
        return com_target(
            (plan.com_position[tick], plan.com_velocity[tick], plan.com_acceleration[tick]),
            self.target_offset,
            (state.com_in_world, state.com_velocity),
            (self.dcm_gain, self.height_stiffness, self.height_damping),
        )

    def residual(self, state: ModelState, plan: WalkPlan, tick: int) -> tuple[NDArray, NDArray]:
        """``(J_com, c_ddot* - J_com_dot v)``, see the class docstring."""
        target = self.desired_acceleration(state, plan, tick)
        target -= state.com_drift
        return state.com_jacobian, target


@njit(cache=True)
def com_target(
    reference: tuple[NDArray, NDArray, NDArray],
    offset: NDArray,
    com: tuple[NDArray, NDArray],
    gains: tuple[float, float, float],
) -> NDArray:
    """The target of :class:`CoMTask`, ``(3,)`` in m/s^2, in one compiled call.

    Args:
        reference: Planned CoM position (m), velocity (m/s) and acceleration (m/s^2).
        offset: Added to the planned position, in m.
        com: CoM position (m) and velocity (m/s) of the model.
        gains: DCM gain :math:`k` (1/s), height stiffness (1/s^2) and damping (1/s).
    """
    position, velocity, acceleration = reference
    dcm_gain, height_stiffness, height_damping = gains
    omega = math.sqrt(GRAVITY / (position[2] + offset[2]))  # [1/s], at the planned height
    stiffness = np.array([dcm_gain * omega, dcm_gain * omega, height_stiffness])  # [1/s^2]
    damping = np.array([omega + dcm_gain, omega + dcm_gain, height_damping])  # [1/s]
    target = np.empty(3)
    for i in range(3):
        target[i] = (
            acceleration[i]
            - stiffness[i] * (com[0][i] - position[i] - offset[i])
            - damping[i] * (com[1][i] - velocity[i])
        )
    return target
