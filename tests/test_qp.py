"""The stabilizer QP's solution satisfies the physics it encodes.

Every check recomputes the quantity with an independent Pinocchio route:
RNEA with external corner forces for the dynamics, the centroidal momentum
rate for the ZMP, frame accelerations from a forward pass for the soles.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from zmpq.biped import Biped
from zmpq.stabilizer import solve
from zmpq.stabilizer.model_state import ModelState
from zmpq.stabilizer.qp import build_qp, stance_sole_acceleration
from zmpq.stabilizer.settings import StabilizerSettings
from zmpq.stabilizer.solve import StabilizerSolution, solve_qp
from zmpq.stabilizer.stabilizer import default_tasks
from zmpq.walk_plan import WalkPlan
from zmpq.zmp import multibody_zmp

STANCES = (("left", "right"), ("left",), ("right",))
SETTINGS = StabilizerSettings()


def random_state(biped: Biped, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """A posture near the reference one with the soles roughly flat, and a velocity."""
    q = biped.reference_configuration()
    q[biped.joint_q_indices] += rng.uniform(-0.05, 0.05, 12)
    q[2] += rng.uniform(-0.01, 0.01)
    v = rng.normal(0.0, 0.2, biped.nv)
    return q, v


def standing_plan(biped: Biped, q: np.ndarray, offset: np.ndarray) -> WalkPlan:
    placements = biped.foot_placements(q)
    return WalkPlan.standing(
        biped.com(q) + offset,
        placements["left"].translation,
        placements["right"].translation,
        duration=0.01,
        dt=0.001,
    )


def solved(biped: Biped, seed: int, stance: tuple[str, ...], solver: str = "daqp"):
    rng = np.random.default_rng(seed)
    q, v = random_state(biped, rng)
    state = ModelState(biped, SETTINGS.cop_inset)
    state.update(q, v, stance)
    plan = standing_plan(biped, q, rng.uniform(-0.02, 0.02, 3))
    problem = build_qp(state, default_tasks(biped, SETTINGS), plan, 0, SETTINGS)
    solution = solve_qp(problem, solver)
    assert solution.found, solution.status
    return q, v, state, problem, solution


def corner_forces_as_fext(
    biped: Biped, q: np.ndarray, corners: np.ndarray, forces: np.ndarray, stance
) -> list[pin.Force]:
    """Corner forces (world) as per-joint external forces in the joints' local frames."""
    model, data = biped.model, biped.model.createData()
    pin.forwardKinematics(model, data, q)
    fext = [pin.Force.Zero() for _ in range(model.njoints)]
    for i, side in enumerate(stance):
        joint = model.frames[biped.sole_frame_ids[side]].parentJoint
        for k in range(4 * i, 4 * i + 4):
            wrench_in_world = pin.Force(forces[k], np.cross(corners[k], forces[k]))
            fext[joint] += data.oMi[joint].actInv(wrench_in_world)
    return fext


@pytest.mark.parametrize("stance", STANCES, ids=["double", "left", "right"])
@pytest.mark.parametrize("seed", range(8))
def test_torques_reproduce_accelerations_through_rnea(talos: Biped, seed, stance) -> None:
    q, v, _, problem, solution = solved(talos, seed, stance)
    a = solution.accelerations
    fext = corner_forces_as_fext(talos, q, problem.corners_in_world, solution.forces, stance)
    generalized = pin.rnea(talos.model, talos.model.createData(), q, v, a, fext)
    np.testing.assert_allclose(generalized[:6], 0.0, atol=1e-6)  # unactuated base
    np.testing.assert_allclose(generalized[6:], solution.tau, atol=1e-6)


@pytest.mark.parametrize("stance", STANCES, ids=["double", "left", "right"])
@pytest.mark.parametrize("seed", range(8))
def test_forces_in_cones_and_zmp_in_polygon(talos: Biped, seed, stance) -> None:
    q, v, _, _, solution = solved(talos, seed, stance)
    f = solution.forces
    tol = 1e-6
    assert np.all(f[:, 2] >= SETTINGS.min_normal_force - tol)
    assert np.all(np.hypot(f[:, 0], f[:, 1]) <= talos.friction * f[:, 2] + tol)
    assert np.all(np.abs(solution.tau) <= talos.model.effortLimit[6:] + tol)
    zmp = multibody_zmp(talos.model, talos.model.createData(), q, v, solution.accelerations)
    margin = talos.support_polygon(q, stance).margin(zmp)
    assert margin >= SETTINGS.cop_inset - 1e-6


@pytest.mark.parametrize("seed", range(4))
def test_stance_soles_follow_their_stabilising_acceleration(talos: Biped, seed) -> None:
    q, v, state, _, solution = solved(talos, seed, ("left", "right"))
    model, data = talos.model, talos.model.createData()
    pin.forwardKinematics(model, data, q, v, solution.accelerations)
    for side in ("left", "right"):
        frame = talos.sole_frame_ids[side]
        acceleration = pin.getFrameClassicalAcceleration(
            model, data, frame, pin.LOCAL_WORLD_ALIGNED
        ).vector
        expected = stance_sole_acceleration(state, side, SETTINGS)
        np.testing.assert_allclose(acceleration, expected, atol=1e-6)


def test_joint_accelerations_respect_the_limit_horizon(talos: Biped) -> None:
    q, v, _, _, solution = solved(talos, 0, ("left", "right"))
    horizon = SETTINGS.joint_limit_horizon
    idx_q, idx_v = talos.joint_q_indices, talos.joint_v_indices
    a = solution.accelerations[idx_v]
    reached = q[idx_q] + v[idx_v] * horizon + 0.5 * a * horizon**2
    assert np.all(reached <= talos.model.upperPositionLimit[idx_q] + 1e-9)
    assert np.all(reached >= talos.model.lowerPositionLimit[idx_q] - 1e-9)


@pytest.mark.parametrize(
    ("stance", "physical", "reduced", "rows"),
    [(("left", "right"), 42, 24, 24 + 32 + 24), (("left",), 30, 18, 24 + 16 + 12)],
)
def test_problem_sizes(talos: Biped, stance, physical, reduced, rows) -> None:
    # y holds the swing-leg accelerations and the forces; the equalities are eliminated
    _, _, _, problem, solution = solved(talos, 1, stance)
    assert len(problem.q) == reduced == len(solution.y)
    assert len(solution.x) == physical == len(problem.full_offset)
    assert problem.A is None and problem.G.shape == (rows, reduced)
    swing = [i for i, name in enumerate(talos.joint_names) if "left" not in name]
    expected_free = talos.joint_v_indices[swing] if len(stance) == 1 else []
    np.testing.assert_array_equal(problem.free_indices, expected_free)


@pytest.mark.parametrize("solver", ["quadprog", "osqp"])
def test_backends_agree_with_daqp(talos: Biped, solver: str) -> None:
    reference = solved(talos, 3, ("left", "right"))[4]
    other = solved(talos, 3, ("left", "right"), solver)[4]
    scale = np.abs(reference.tau).max()
    tolerance = 1e-6 if solver == "quadprog" else 1e-3
    assert np.abs(other.tau - reference.tau).max() <= tolerance * scale


def test_solution_is_frozen(talos: Biped) -> None:
    solution: StabilizerSolution = solved(talos, 0, ("left",))[4]
    with pytest.raises(AttributeError):
        solution.found = False  # type: ignore[misc]


@pytest.mark.parametrize("stance", STANCES, ids=["double", "left", "right"])
def test_every_y_satisfies_the_eliminated_equalities(talos: Biped, stance) -> None:
    # not only the optimum: any y mapped through x = S y + x0 obeys the dynamics and
    # the stance-sole accelerations, checked through RNEA and a forward pass
    q, v, state, problem, _ = solved(talos, 5, stance)
    rng = np.random.default_rng(11)
    model, data = talos.model, talos.model.createData()
    for _ in range(3):
        x = problem.full_solution(rng.normal(0.0, 50.0, len(problem.q)))
        a, forces = x[: talos.nv], x[talos.nv :].reshape(-1, 3)
        fext = corner_forces_as_fext(talos, q, problem.corners_in_world, forces, stance)
        np.testing.assert_allclose(pin.rnea(model, data, q, v, a, fext)[:6], 0.0, atol=1e-6)
        pin.forwardKinematics(model, data, q, v, a)
        for side in stance:
            acceleration = pin.getFrameClassicalAcceleration(
                model, data, talos.sole_frame_ids[side], pin.LOCAL_WORLD_ALIGNED
            ).vector
            expected = stance_sole_acceleration(state, side, SETTINGS)
            np.testing.assert_allclose(acceleration, expected, atol=1e-6)


@pytest.mark.parametrize("stance", STANCES)
def test_direct_daqp_gives_the_qpsolvers_solution_to_the_bit(talos: Biped, stance) -> None:
    for seed in range(8):
        problem = solved(talos, seed, stance)[3]
        upper_before = problem.stacked_upper.copy()
        direct = solve.solve_daqp(problem)
        through = solve_qp(problem, "daqp", direct_daqp=False)
        assert direct.found and through.found
        np.testing.assert_array_equal(direct.y, through.y)
        np.testing.assert_array_equal(direct.tau, through.tau)
        np.testing.assert_array_equal(problem.stacked_upper, upper_before)  # inputs not written
        assert not solve._inequality_sense(len(upper_before)).any()  # the cached sense neither


def test_stacked_bounds_are_the_problems_bounds(talos: Biped) -> None:
    problem = solved(talos, 2, ("left",))[3]
    n = len(problem.q)
    assert np.shares_memory(problem.ub, problem.stacked_upper)
    assert np.shares_memory(problem.h, problem.stacked_upper)
    np.testing.assert_array_equal(problem.stacked_upper, np.concatenate([problem.ub, problem.h]))
    np.testing.assert_array_equal(problem.stacked_lower[:n], problem.lb)
    assert (problem.stacked_lower[n:] == -1e30).all() and len(problem.stacked_lower) == n + len(
        problem.h
    )


def test_the_default_daqp_path_does_not_go_through_qpsolvers(talos: Biped, monkeypatch) -> None:
    problem = solved(talos, 4, ("left", "right"))[3]

    def refuse(*args, **kwargs):
        raise AssertionError("qpsolvers.solve_problem called")

    monkeypatch.setattr("qpsolvers.solve_problem", refuse)
    assert solve_qp(problem, "daqp").found
    with pytest.raises(AssertionError, match="solve_problem called"):
        solve_qp(problem, "daqp", direct_daqp=False)
