r"""CoM task: track the planned CoM with divergent-component-of-motion feedback."""

from __future__ import annotations

import math

import numpy as np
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
        self._gains: tuple[tuple[float, ...], NDArray, NDArray] = ((), np.zeros(3), np.zeros(3))

    def desired_acceleration(self, state: ModelState, plan: WalkPlan, tick: int) -> NDArray:
        """The CoM acceleration target :math:`\\ddot c^*`, in m/s^2.

        Expanding the DCM law gives a PD on the CoM with gains
        :math:`k \\omega` (1/s^2) and :math:`\\omega + k` (1/s) horizontally.
        """
        c_ref = plan.com_position[tick] + self.target_offset
        stiffness, damping = self.gains(float(c_ref[2]))
        position_error = state.com_in_world - c_ref  # [m]
        velocity_error = state.com_velocity - plan.com_velocity[tick]  # [m/s]
        return plan.com_acceleration[tick] - stiffness * position_error - damping * velocity_error

    def gains(self, height: float) -> tuple[NDArray, NDArray]:
        """Stiffness (1/s^2) and damping (1/s) per axis for a CoM at ``height`` (m).

        The pair is kept while the height and the gains stay the same (a walk
        at constant height evaluates :math:`\\omega` once).
        """
        key = (height, self.dcm_gain, self.height_stiffness, self.height_damping)
        if key != self._gains[0]:
            omega = math.sqrt(GRAVITY / height)  # [1/s]
            k = self.dcm_gain
            stiffness = np.array([k * omega, k * omega, self.height_stiffness])  # [1/s^2]
            damping = np.array([omega + k, omega + k, self.height_damping])  # [1/s]
            self._gains = (key, stiffness, damping)
        return self._gains[1], self._gains[2]

    def residual(self, state: ModelState, plan: WalkPlan, tick: int) -> tuple[NDArray, NDArray]:
        """``(J_com, c_ddot* - J_com_dot v)``, see the class docstring."""
        target = self.desired_acceleration(state, plan, tick)
        return state.com_jacobian, target - state.com_drift
