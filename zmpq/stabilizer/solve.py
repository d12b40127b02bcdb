"""Solve a stabilizer QP with a qpsolvers backend (DAQP called directly) and read the torques."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import daqp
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
        "polishing": False,
        "max_iter": 20000,
        "raise_error": False,
    },
}
"""Options passed to a backend: OSQP gets tolerances tight enough for torques."""

WARM_STARTED = frozenset({"osqp"})
"""Backends given the previous tick's solution. DAQP accepts one too, but
measured on the Talos walk it made each solve slower (29 against 23 us on
one state): the active set it guesses from a primal point is no better
than its own cold start on this problem."""


@dataclass(frozen=True)
class StabilizerSolution:
    """Result of one stabilizer QP.

    Attributes:
        found: Whether the backend returned a solution.
        x: Accelerations and corner forces ``(nv + 3 * corners,)`` (empty if
            not found).
        tau: Joint torques ``(12,)``, in N m, in module order of the velocity
            vector (``v[6:]``); NaN if not found.
        forces: Corner forces ``(corners, 3)``, world axes, in N.
        solve_time: Wall time of the backend call, in s.
        status: ``"solved"``, or why no solution is available.
        y: The backend's variables (:class:`~zmpq.stabilizer.qp.StabilizerProblem`),
            a warm start for the next tick (empty if not found).
    """

    found: bool
    x: NDArray
    tau: NDArray
    forces: NDArray
    solve_time: float
    status: str
    y: NDArray = field(default_factory=lambda: np.zeros(0))

    @property
    def accelerations(self) -> NDArray:
        """Generalized accelerations ``(nv,)``, in m/s^2 and rad/s^2 (empty if not found)."""
        return self.x[: len(self.x) - self.forces.size] if self.found else self.x


def solve_qp(
    problem: StabilizerProblem,
    solver: str = "daqp",
    initvals: NDArray | None = None,
    direct_daqp: bool = True,
) -> StabilizerSolution:
    """Solve ``problem`` with the qpsolvers backend ``solver``.

    Args:
        problem: A QP from :func:`~zmpq.stabilizer.qp.build_qp`.
        solver: Backend name, one of ``qpsolvers.available_solvers``.
        initvals: Warm start in the backend's variables (the ``y`` of the
            previous solution), passed to the backends of :data:`WARM_STARTED`.
        direct_daqp: For ``"daqp"``, call ``daqp.solve`` directly on the
            problem's stacked bounds instead of through
            ``qpsolvers.solve_problem`` (same call, same solution, measured
            about 30 us less per tick in ``bench/bench_stabilizer.py``); see
            :func:`solve_daqp`.

    Raises:
        UnknownChoiceError: ``solver`` is not an installed backend.
    """
    check_solver(solver)
    if solver == "daqp" and direct_daqp:
        return solve_daqp(problem)
    start = time.perf_counter()
    try:
        result = qpsolvers.solve_problem(
            _for_backend(problem, solver),
            solver=solver,
            initvals=initvals if solver in WARM_STARTED else None,
            **BACKEND_OPTIONS.get(solver, {}),
        )
    except (ValueError, ArithmeticError, qpsolvers.QPError) as err:
        return failed_solution(
            len(problem.corners_in_world), time.perf_counter() - start, f"{solver} error: {err}"
        )
    elapsed = time.perf_counter() - start
    found = result.found and result.x is not None
    return _read_solution(problem, np.asarray(result.x) if found else None, elapsed, solver)


def solve_daqp(problem: StabilizerProblem) -> StabilizerSolution:
    """Solve ``problem`` with DAQP, called directly.

    qpsolvers' DAQP wrapper stacks the variable bounds over the inequality
    bounds, builds an all-inequality ``sense`` array, then calls
    ``daqp.solve(P, q, G, [ub; h], [lb; -1e30], sense)`` with DAQP's
    default settings. The assembly already lays the bounds out that way
    (:attr:`~zmpq.stabilizer.qp.StabilizerProblem.stacked_upper`), so this
    makes the same call without the copies; the solution is the same to
    the bit (``tests/test_qp.py``).
    """
    start = time.perf_counter()
    try:
        y, _, exitflag, _ = daqp.solve(
            problem.P,
            problem.q,
            problem.G,
            problem.stacked_upper,
            problem.stacked_lower,
            _inequality_sense(len(problem.stacked_upper)),
        )
    except (ValueError, ArithmeticError) as err:
        return failed_solution(
            len(problem.corners_in_world), time.perf_counter() - start, f"daqp error: {err}"
        )
    elapsed = time.perf_counter() - start
    return _read_solution(problem, y if exitflag > 0 else None, elapsed, "daqp")


@lru_cache(maxsize=8)
def _inequality_sense(size: int) -> NDArray:
    """DAQP's constraint types, all plain inequalities (DAQP reads it, never writes)."""
    return np.zeros(size, dtype=np.intc)


def _read_solution(
    problem: StabilizerProblem, y: NDArray | None, elapsed: float, solver: str
) -> StabilizerSolution:
    """Physical variables and torques of the backend's ``y`` (``None``: not found)."""
    if y is None or not math.isfinite(y.dot(y)):
        return failed_solution(
            len(problem.corners_in_world), elapsed, f"{solver} found no solution"
        )
    x = problem.full_solution(y)
    tau = problem.torque_matrix.dot(y) + problem.torque_offset
    forces = x[problem.nv :].reshape(-1, 3)
    return StabilizerSolution(True, x, tau, forces, elapsed, "solved", y)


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
        None,
        None,
        problem.lb,
        problem.ub,
    )


def failed_solution(corners: int, elapsed: float, status: str) -> StabilizerSolution:
    """A solution with ``found=False``: NaN torques, zero forces at ``corners`` corners."""
    return StabilizerSolution(
        False, np.zeros(0), np.full(12, np.nan), np.zeros((corners, 3)), elapsed, status
    )
