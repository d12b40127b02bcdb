"""The per-tick whole-body controller: model update, QP build, QP solve."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from zmpq.biped import Biped
from zmpq.stabilizer.gait_offsets import GaitOffsets
from zmpq.stabilizer.model_state import CORNERS_PER_SOLE, ModelState
from zmpq.stabilizer.qp import StabilizerProblem, build_qp
from zmpq.stabilizer.settings import StabilizerSettings
from zmpq.stabilizer.solve import StabilizerSolution, check_solver, failed_solution, solve_qp
from zmpq.stabilizer.tasks.com_task import CoMTask
from zmpq.stabilizer.tasks.force_regularization_task import ForceRegularizationTask
from zmpq.stabilizer.tasks.posture_task import PostureTask
from zmpq.stabilizer.tasks.swing_foot_task import SwingFootTask
from zmpq.stabilizer.tasks.task import Task
from zmpq.stabilizer.tasks.trunk_orientation_task import TrunkOrientationTask
from zmpq.walk_plan import WalkPlan

FALLBACK_STATUS = "fallback: previous torques"


class Stabilizer:
    """Inverse-dynamics QP stabilizer tracking a :class:`~zmpq.walk_plan.WalkPlan`.

    Each :meth:`step` evaluates the controller's model at the measured state,
    builds the QP of :mod:`zmpq.stabilizer.qp` and solves it with the backend
    of the settings.

    Fallback policy: when the QP is infeasible, the backend fails, or a
    stance leg is singular (its accelerations cannot be eliminated), the
    stabilizer never raises; it returns the torques of the last solved tick
    (zero torques if no tick was solved yet) with
    ``found=False`` and a status starting with ``"fallback"``, and counts the
    failure in :attr:`failures`.

    Args:
        biped: The controller's model (a payload on the plant stays unknown to it).
        settings: Gains, weights, limits and QP backend.

    Attributes:
        state: The model quantities of the last tick.
        tasks: The weighted costs, in order CoM, swing foot, trunk, posture, forces.
        failures: Number of ticks that used the fallback.
        last_problem: The QP of the last tick (for inspection).
    """

    def __init__(self, biped: Biped, settings: StabilizerSettings | None = None) -> None:
        self.biped = biped
        self.settings = settings if settings is not None else StabilizerSettings()
        check_solver(self.settings.solver)
        self.state = ModelState(biped, self.settings.cop_inset)
        self.tasks = default_tasks(biped, self.settings)
        self.failures = 0
        self.last_problem: StabilizerProblem | None = None
        self._previous_y: NDArray | None = None
        self._previous_tau = np.zeros(12)

    def step(
        self, q: NDArray, v: NDArray, plan: WalkPlan, tick: int, stance: tuple[str, ...]
    ) -> StabilizerSolution:
        """Joint torques for the measured state ``(q, v)`` at ``tick`` of ``plan``.

        Args:
            q: Measured configuration ``(19,)``.
            v: Measured velocity ``(18,)``.
            plan: Walk references.
            tick: Current tick of ``plan``.
            stance: Soles in contact (sensed), e.g. ``("left", "right")``.
        """
        self.state.update(q, v, stance)
        try:
            problem = build_qp(self.state, self.tasks, plan, tick, self.settings)
        except np.linalg.LinAlgError as err:
            self.last_problem = None
            return self._fallback(
                failed_solution(CORNERS_PER_SOLE * len(stance), 0.0, f"singular stance: {err}")
            )
        self.last_problem = problem
        warm = self._previous_y if _same_size(self._previous_y, problem) else None
        solution = solve_qp(
            problem, self.settings.solver, initvals=warm, direct_daqp=self.settings.direct_daqp
        )
        if not solution.found:
            return self._fallback(solution)
        self._previous_y = solution.y
        self._previous_tau = solution.tau
        return solution

    def _fallback(self, solution: StabilizerSolution) -> StabilizerSolution:
        self.failures += 1
        status = f"{FALLBACK_STATUS} ({solution.status})"
        return replace(solution, tau=self._previous_tau.copy(), status=status)

    def set_gait_offsets(self, offsets: GaitOffsets) -> None:
        """Offset the posture reference and shift the CoM target by ``offsets``.

        See :mod:`zmpq.stabilizer.gait_offsets`. The offsets hold until the
        next call; :meth:`GaitOffsets.zeros` restores the plan.
        """
        for task in self.tasks:
            if isinstance(task, PostureTask):
                task.reference_offset = offsets.angles.copy()
            elif isinstance(task, CoMTask):
                task.target_offset = offsets.com_shift_in_world.copy()

    def commanded_zmp(self, solution: StabilizerSolution) -> NDArray:
        r"""ZMP of the QP's corner forces, in m (NaN without contact or solution).

        The corners lie on the ground, so the CoP is the normal-force-weighted
        mean :math:`p = \sum_k f_{k,z} p_k / \sum_k f_{k,z}`.
        """
        problem = self.last_problem
        if problem is None or not solution.found or len(solution.forces) == 0:
            return np.full(2, np.nan)
        normal = solution.forces[:, 2]
        return normal @ problem.corners_in_world[:, :2] / normal.sum()


def default_tasks(biped: Biped, settings: StabilizerSettings) -> list[Task]:
    """The five tasks of the stabilizer with the gains and weights of ``settings``."""
    return [
        CoMTask(
            settings.com_weight,
            settings.dcm_gain,
            settings.com_height_stiffness,
            settings.com_height_damping,
        ),
        SwingFootTask(settings.swing_weight, settings.swing_stiffness, settings.swing_damping),
        TrunkOrientationTask(
            settings.trunk_weight, settings.trunk_stiffness, settings.trunk_damping
        ),
        PostureTask(
            biped,
            settings.posture_weight,
            settings.posture_stiffness,
            settings.posture_damping,
        ),
        ForceRegularizationTask(settings.force_weight),
    ]


def _same_size(y: NDArray | None, problem: StabilizerProblem) -> bool:
    return y is not None and len(y) == len(problem.q)
