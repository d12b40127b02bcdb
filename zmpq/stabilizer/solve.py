"""Solve a stabilizer QP with a qpsolvers backend and read the torques."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np
import qpsolvers
import scipy.sparse as sparse
from numpy.typing import NDArray

from zmpq.exceptions import UnknownChoiceError
from zmpq.stabilizer.qp import StabilizerProblem

BACKEND_OPTIONS: dict[str, dict[str, Any]] = {
    "osqp": {
        "eps_abs": 1e-7,
        "eps_rel": 1e-7,
        "polishing": True,
        "max_iter": 20000,
        "raise_error": False,
    },
}
"""Options passed to a backend: OSQP gets tolerances tight enough for torques."""


@dataclass(frozen=True)
class StabilizerSolution:
    """Result of one stabilizer QP.

    Attributes:
        found: Whether the backend returned a solution.
        x: QP variables ``(nv + 3 * corners,)`` (empty if not found).
        tau: Joint torques ``(12,)``, in N m, in module order of the velocity
            vector (``v[6:]``); NaN if not found.
        forces: Corner forces ``(corners, 3)``, world axes, in N.
        solve_time: Wall time of the backend call, in s.
        status: ``"solved"``, or why no solution is available.
    """

    found: bool
    x: NDArray
    tau: NDArray
    forces: NDArray
    solve_time: float
    status: str

    @property
    def accelerations(self) -> NDArray:
        """Generalized accelerations ``(nv,)``, in m/s^2 and rad/s^2 (empty if not found)."""
        return self.x[: len(self.x) - self.forces.size] if self.found else self.x


def solve_qp(
    problem: StabilizerProblem, solver: str = "daqp", initvals: NDArray | None = None
) -> StabilizerSolution:
    """Solve ``problem`` with the qpsolvers backend ``solver``.

    Args:
        problem: A QP from :func:`~zmpq.stabilizer.qp.build_qp`.
        solver: Backend name, one of ``qpsolvers.available_solvers``.
        initvals: Warm start (OSQP uses it; DAQP and quadprog ignore it).

    Raises:
        UnknownChoiceError: ``solver`` is not an installed backend.
    """
    check_solver(solver)
    start = time.perf_counter()
    try:
        result = qpsolvers.solve_problem(
            _for_backend(problem, solver),
            solver=solver,
            initvals=initvals,
            **BACKEND_OPTIONS.get(solver, {}),
        )
    except (ValueError, ArithmeticError, qpsolvers.QPError) as err:
        return _failure(problem, time.perf_counter() - start, f"{solver} error: {err}")
    elapsed = time.perf_counter() - start
    if not result.found or result.x is None or not np.isfinite(result.x).all():
        return _failure(problem, elapsed, f"{solver} found no solution")
    x = np.asarray(result.x)
    tau = problem.torque_matrix @ x + problem.torque_offset
    return StabilizerSolution(True, x, tau, x[problem.nv :].reshape(-1, 3), elapsed, "solved")


def check_solver(solver: str) -> str:
    """Return ``solver`` if it is an installed qpsolvers backend.

    Raises:
        UnknownChoiceError: Otherwise; the message lists the installed ones.
    """
    if solver not in qpsolvers.available_solvers:
        raise UnknownChoiceError("QP solver", solver, qpsolvers.available_solvers)
    return solver


def _for_backend(problem: StabilizerProblem, solver: str) -> qpsolvers.Problem:
    """The problem with sparse matrices for OSQP (its native format), else as is."""
    if solver != "osqp":
        return problem
    return qpsolvers.Problem(
        sparse.csc_matrix(problem.P),
        problem.q,
        sparse.csc_matrix(problem.G),
        problem.h,
        sparse.csc_matrix(problem.A),
        problem.b,
        problem.lb,
        problem.ub,
    )


def _failure(problem: StabilizerProblem, elapsed: float, status: str) -> StabilizerSolution:
    corners = len(problem.corners_in_world)
    return StabilizerSolution(
        False, np.zeros(0), np.full(12, np.nan), np.zeros((corners, 3)), elapsed, status
    )
