"""Posture task: pull the leg joints towards the reference posture."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from zmpq.biped import Biped
from zmpq.stabilizer.model_state import ModelState, compact_index
from zmpq.stabilizer.tasks.task import Task
from zmpq.walk_plan import WalkPlan


class PostureTask(Task):
    r"""Joint-space regularisation towards the reference posture :math:`q^\circ`.

    .. math::

        \ddot q_j^* = K_p (q^\circ_j - q_j) - K_d \dot q_j, \qquad
        \lVert S \ddot q - \ddot q^*_j \rVert^2,

    with :math:`S` selecting the twelve leg joints. With a small weight it
    only settles the null space of the other tasks (knee and hip redundancy).

    Args:
        biped: Robot whose reference posture is the target.
        weight: Task weight.
        stiffness: :math:`K_p`, in 1/s^2.
        damping: :math:`K_d`, in 1/s.

    Attributes:
        reference_offset: Added to :math:`q^\circ` (module order, in rad); set
            through :meth:`~zmpq.stabilizer.stabilizer.Stabilizer.set_gait_offsets`.
    """

    def __init__(self, biped: Biped, weight: float, stiffness: float, damping: float) -> None:
        super().__init__(weight)
        self.stiffness = stiffness
        self.damping = damping
        self._q_indices = compact_index(list(biped.joint_q_indices))
        self._v_indices = compact_index(list(biped.joint_v_indices))
        self._posture = biped.reference_configuration()[biped.joint_q_indices]
        self.reference_offset = np.zeros(len(biped.joint_q_indices))
        self._selection = np.zeros((len(biped.joint_v_indices), biped.nv))
        self._selection[np.arange(len(biped.joint_v_indices)), biped.joint_v_indices] = 1.0

    def residual(self, state: ModelState, plan: WalkPlan, tick: int) -> tuple[NDArray, NDArray]:
        """``(S, q_ddot*)`` for the twelve leg joints."""
        error = self._posture + self.reference_offset - state.q[self._q_indices]  # [rad]
        target = self.stiffness * error - self.damping * state.v[self._v_indices]
        return self._selection, target
