"""Each stabilizer task asks for the acceleration its control law defines."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from zmpq.biped import Biped
from zmpq.exceptions import InvalidParameterError
from zmpq.stabilizer.model_state import ModelState
from zmpq.stabilizer.tasks import (
    CoMTask,
    ForceRegularizationTask,
    PostureTask,
    SwingFootTask,
    TrunkOrientationTask,
)
from zmpq.stabilizer.tasks.rotation import rotation_vector, yaw_error
from zmpq.walk_plan import FootTrajectory, WalkPlan
from zmpq.zmp import GRAVITY, cart_table_zmp


@pytest.fixture(scope="module")
def state(talos: Biped) -> ModelState:
    return ModelState(talos)


def plan_at(biped: Biped, q: np.ndarray, com_offset=(0.0, 0.0, 0.0)) -> WalkPlan:
    placements = biped.foot_placements(q)
    return WalkPlan.standing(
        biped.com(q) + np.asarray(com_offset),
        placements["left"].translation,
        placements["right"].translation,
        duration=0.005,
        dt=0.001,
    )


def test_com_task_moves_the_zmp_by_the_dcm_law(talos: Biped, state: ModelState) -> None:
    q = talos.reference_configuration()
    v = np.zeros(talos.nv)
    v[1] = 0.1  # base moving left, in m/s
    state.update(q, v, ("left", "right"))
    plan = plan_at(talos, q, (0.01, 0.0, 0.0))
    task = CoMTask(1.0, dcm_gain=2.5, height_stiffness=100.0, height_damping=20.0)
    target = task.desired_acceleration(state, plan, 0)
    c_ref, z = plan.com_position[0], plan.com_position[0][2]
    omega = math.sqrt(GRAVITY / z)
    dcm_error = (state.com_in_world - c_ref)[:2] + state.com_velocity[:2] / omega
    zmp = cart_table_zmp(state.com_in_world, target)  # the ZMP this acceleration makes
    # with p_ref = c_ref (static plan): p = p_ref + (1 + k / omega) e
    expected = c_ref[:2] + (1.0 + 2.5 / omega) * dcm_error
    np.testing.assert_allclose(zmp, expected, atol=1e-9 + 1e-3 * abs(state.com_in_world[2] - z))


def test_com_task_matrix_is_the_com_jacobian(talos: Biped, state: ModelState) -> None:
    rng = np.random.default_rng(1)
    q = talos.random_configuration(rng, 0.1)
    state.update(q, np.zeros(talos.nv), ("left",))
    matrix, _ = CoMTask(1.0, 2.0, 1.0, 1.0).residual(state, plan_at(talos, q), 0)
    dq = rng.normal(0.0, 1.0, talos.nv) * 1e-6
    moved = talos.com(pin.integrate(talos.model, q, dq)) - talos.com(q)
    np.testing.assert_allclose(matrix @ dq, moved, atol=1e-10)


def test_swing_task_pulls_the_foot_to_its_reference(talos: Biped, state: ModelState) -> None:
    q = talos.reference_configuration()
    state.update(q, np.zeros(talos.nv), ("right",))
    plan = plan_at(talos, q)
    lifted = plan.left_foot.position + np.array([0.0, 0.0, 0.05])
    ticks = len(plan)
    foot = FootTrajectory.still(lifted[0], 0.1, ticks)
    swinging = np.full(ticks, "right")
    plan = WalkPlan(**{**plan.__dict__, "left_foot": foot, "contact": swinging})
    task = SwingFootTask(1.0, stiffness=400.0, damping=40.0)
    target = task.desired_acceleration(state, plan, 0, "left")
    np.testing.assert_allclose(target[:3], [0.0, 0.0, 400.0 * 0.05], atol=1e-9)
    roll, pitch, yaw = pin.rpy.matrixToRpy(state.sole_rotations["left"])
    # small angles: the error is minus the tilt, plus the missing yaw
    np.testing.assert_allclose(
        target[3:], 400.0 * np.array([-roll, -pitch, 0.1 - yaw]), rtol=1e-2, atol=0.05
    )
    matrix, _ = task.residual(state, plan, 0)
    assert matrix.shape == (6, talos.nv)


def test_a_late_foot_keeps_descending(talos: Biped, state: ModelState) -> None:
    q = talos.reference_configuration()
    v = np.zeros(talos.nv)
    state.update(q, v, ("right",))  # the plan says double support: the left foot is late
    task = SwingFootTask(1.0, stiffness=400.0, damping=40.0, landing_speed=0.05)
    target = task.desired_acceleration(state, plan_at(talos, q), 0, "left")
    vertical_velocity = state.sole_velocities["left"][2]
    assert target[2] == pytest.approx(40.0 * (-0.05 - vertical_velocity))


def test_swing_task_is_idle_in_double_support(talos: Biped, state: ModelState) -> None:
    q = talos.reference_configuration()
    state.update(q, np.zeros(talos.nv), ("left", "right"))
    matrix, target = SwingFootTask(1.0, 1.0, 1.0).residual(state, plan_at(talos, q), 0)
    assert matrix.shape == (0, talos.nv) and target.shape == (0,)


def test_trunk_task_rights_a_rolled_trunk(talos: Biped, state: ModelState) -> None:
    q = talos.reference_configuration()
    roll = 0.05  # [rad]
    q[3:7] = pin.Quaternion(pin.utils.rpyToMatrix(roll, 0.0, 0.0)).coeffs()
    state.update(q, np.zeros(talos.nv), ("left", "right"))
    task = TrunkOrientationTask(1.0, stiffness=100.0, damping=20.0)
    _, target = task.residual(state, plan_at(talos, q), 0)
    np.testing.assert_allclose(target + state.trunk_drift, [-100.0 * roll, 0.0, 0.0], atol=1e-9)


def test_posture_task_is_a_joint_pd(talos: Biped, state: ModelState) -> None:
    q = talos.reference_configuration()
    q[talos.joint_q_indices] += 0.1
    v = np.zeros(talos.nv)
    v[talos.joint_v_indices] = 0.2
    state.update(q, v, ("left", "right"))
    matrix, target = PostureTask(talos, 1.0, 10.0, 3.0).residual(state, plan_at(talos, q), 0)
    np.testing.assert_allclose(target, np.full(12, -10.0 * 0.1 - 3.0 * 0.2))
    np.testing.assert_allclose(matrix @ v, v[talos.joint_v_indices])


@pytest.mark.parametrize("stance", [("left", "right"), ("right",)])
def test_force_regularization_shares_the_weight(talos: Biped, state: ModelState, stance) -> None:
    q = talos.reference_configuration()
    state.update(q, np.zeros(talos.nv), stance)
    matrix, target = ForceRegularizationTask(1e-6).residual(state, plan_at(talos, q), 0)
    assert matrix.shape == (12 * len(stance),) * 2
    assert math.isclose(target[2::3].sum(), talos.mass * GRAVITY)


def test_task_weight_must_be_positive() -> None:
    with pytest.raises(InvalidParameterError, match="`weight` must be a finite number > 0"):
        ForceRegularizationTask(-1.0)


@pytest.mark.parametrize("angle", [0.0, 1e-9, 1e-5, 0.3, 2.0, np.pi - 1e-3, np.pi - 1e-6, np.pi])
def test_rotation_vector_is_pinocchios_log3(angle: float) -> None:
    rng = np.random.default_rng(int(angle * 1e3))
    for _ in range(20):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        rotation = pin.exp3(angle * axis)
        expected = pin.log3(rotation)
        got = rotation_vector(rotation)
        if angle > np.pi - 1e-3:  # log is +-pi a there: both signs are the same rotation
            np.testing.assert_allclose(pin.exp3(got), rotation, atol=1e-9)
            assert np.linalg.norm(got) == pytest.approx(np.linalg.norm(expected), abs=1e-9)
        else:
            np.testing.assert_allclose(got, expected, atol=1e-12)


def test_yaw_error_rotates_onto_the_yawed_frame() -> None:
    rng = np.random.default_rng(5)
    for _ in range(20):
        rotation = pin.exp3(rng.normal(0.0, 0.5, 3))
        yaw = rng.uniform(-np.pi, np.pi)
        target = pin.utils.rpyToMatrix(0.0, 0.0, yaw)
        error = yaw_error(yaw, rotation)
        np.testing.assert_allclose(pin.exp3(error) @ rotation, target, atol=1e-12)
