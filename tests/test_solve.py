"""Backend selection and failure reporting of ``solve_qp``."""

from __future__ import annotations

import numpy as np
import pytest
import qpsolvers

from zmpq.biped import Biped
from zmpq.exceptions import UnknownChoiceError
from zmpq.stabilizer.model_state import ModelState
from zmpq.stabilizer.qp import build_qp
from zmpq.stabilizer.settings import StabilizerSettings
from zmpq.stabilizer.solve import check_solver, solve_qp
from zmpq.stabilizer.stabilizer import default_tasks
from zmpq.walk_plan import WalkPlan


def problem_for(biped: Biped, settings: StabilizerSettings):
    q = biped.reference_configuration()
    state = ModelState(biped)
    state.update(q, np.zeros(biped.nv), ("left", "right"))
    placements = biped.foot_placements(q)
    plan = WalkPlan.standing(
        biped.com(q), placements["left"].translation, placements["right"].translation, 0.01
    )
    return build_qp(state, default_tasks(biped, settings), plan, 0, settings)


def test_unknown_backend_lists_the_installed_ones(talos: Biped) -> None:
    problem = problem_for(talos, StabilizerSettings())
    with pytest.raises(UnknownChoiceError) as info:
        solve_qp(problem, "cplex-ultra")
    assert "'cplex-ultra'" in str(info.value)
    for name in qpsolvers.available_solvers:
        assert name in str(info.value)
    assert check_solver("daqp") == "daqp"


@pytest.mark.parametrize(
    ("solver", "direct"), [("daqp", True), ("daqp", False), ("quadprog", False)]
)
def test_infeasible_problem_is_reported_not_raised(talos: Biped, solver: str, direct: bool) -> None:
    # each corner must push 20 kN: no torque within the limits can hold that
    problem = problem_for(talos, StabilizerSettings(min_normal_force=2e4))
    solution = solve_qp(problem, solver, direct_daqp=direct)
    assert not solution.found
    assert solver in solution.status
    assert np.isnan(solution.tau).all()
