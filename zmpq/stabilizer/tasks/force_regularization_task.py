"""Force regularisation: spread the weight evenly over the stance corners."""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from numpy.typing import NDArray

from zmpq.stabilizer.model_state import CORNERS_PER_SOLE, ModelState
from zmpq.stabilizer.tasks.task import Block, Task
from zmpq.walk_plan import WalkPlan
from zmpq.zmp import GRAVITY


class ForceRegularizationTask(Task):
    r"""Pull every corner force towards an equal share of the weight.

    With :math:`n` corners in contact and model mass :math:`m`:

    .. math::

        \lVert f - f^\circ \rVert^2, \qquad f^\circ_k = (0, 0, m g / n).

    It makes the QP strictly convex in the forces (the contact wrench is
    redundant in double support) and keeps the forces away from the cone
    edges; a weight per N^2 around 1e-7 leaves the motion tasks dominant.

    Args:
        weight: Task weight, per N^2.
    """

    block: ClassVar[Block] = "force"

    def __init__(self, weight: float) -> None:
        super().__init__(weight)
        self._cache: dict[int, tuple[NDArray, NDArray]] = {}

    def residual(self, state: ModelState, plan: WalkPlan, tick: int) -> tuple[NDArray, NDArray]:
        """``(I, f°)`` over the ``12 * len(stance)`` force variables."""
        corners = CORNERS_PER_SOLE * len(state.stance)
        if corners not in self._cache:
            target = np.zeros((corners, 3))
            if corners:
                target[:, 2] = state.mass * GRAVITY / corners
            self._cache[corners] = (np.eye(3 * corners), target.ravel())
        return self._cache[corners]
