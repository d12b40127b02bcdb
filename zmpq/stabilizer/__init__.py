"""Whole-body QP stabilizer: tasks, QP construction, solving, the controller."""

from zmpq.stabilizer.model_state import ModelState
from zmpq.stabilizer.qp import StabilizerProblem, build_qp
from zmpq.stabilizer.settings import StabilizerSettings
from zmpq.stabilizer.solve import StabilizerSolution, solve_qp
from zmpq.stabilizer.stabilizer import Stabilizer

__all__ = [
    "ModelState",
    "Stabilizer",
    "StabilizerProblem",
    "StabilizerSettings",
    "StabilizerSolution",
    "build_qp",
    "solve_qp",
]
