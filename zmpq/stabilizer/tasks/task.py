"""Abstract task: a weighted least-squares cost on the QP variables."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import ClassVar, Literal

from numpy.typing import NDArray

from zmpq.stabilizer.model_state import ModelState
from zmpq.validation import positive
from zmpq.walk_plan import WalkPlan

Block = Literal["acceleration", "force"]


class Task(ABC):
    r"""A cost :math:`\tfrac{w}{2} \lVert A x_B - b \rVert^2` on a block of variables.

    The block :math:`x_B` is either the joint accelerations :math:`\ddot q`
    (``nv`` entries) or the stacked corner forces :math:`f` (3 per corner, 4
    corners per stance sole), as named by :attr:`block`.

    Attributes:
        weight: Task weight :math:`w` (see ``StabilizerSettings``).
        block: Which variables the task acts on.
    """

    block: ClassVar[Block] = "acceleration"

    def __init__(self, weight: float) -> None:
        self.weight = positive("weight", weight)

    @abstractmethod
    def residual(self, state: ModelState, plan: WalkPlan, tick: int) -> tuple[NDArray, NDArray]:
        """Matrix :math:`A` and target :math:`b` of the cost at one tick.

        Args:
            state: The controller's model evaluated at the measured state.
            plan: The walk being tracked.
            tick: Index of the current tick in ``plan``.

        Returns:
            ``(A, b)`` with ``A`` of shape ``(k, n_block)`` and ``b`` ``(k,)``;
            ``k`` may be 0 when the task is idle (no swing foot).
        """
