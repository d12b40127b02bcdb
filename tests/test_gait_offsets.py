"""The gait-offset interface: right joint, right sign, CoM shift against finite differences."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from scipy.optimize import least_squares

from zmpq.biped import Biped
from zmpq.exceptions import InvalidInputError, UnknownChoiceError
from zmpq.plants.pinocchio_plant import PinocchioPlant
from zmpq.stabilizer.gait_offsets import GaitOffsets, com_shift_jacobian
from zmpq.stabilizer.stabilizer import Stabilizer
from zmpq.stabilizer.tasks.com_task import CoMTask
from zmpq.stabilizer.tasks.posture_task import PostureTask
from zmpq.walk_plan import WalkPlan

DELTA = math.radians(1.0)


def _standing_plan(biped: Biped, duration: float = 0.1, dt: float = 0.01) -> WalkPlan:
    q = biped.reference_configuration()
    feet = biped.foot_placements(q)
    return WalkPlan.standing(
        biped.com(q), feet["left"].translation, feet["right"].translation, duration, dt
    )


def _task(stabilizer: Stabilizer, kind: type) -> object:
    return next(task for task in stabilizer.tasks if isinstance(task, kind))


def _soles_fixed_com(biped: Biped, joint_offset: np.ndarray, stance: tuple[str, ...]) -> np.ndarray:
    """CoM of the posture with ``joint_offset`` added, base solved so the soles stay put.

    Nonlinear least squares on the 6 base coordinates of the SE3 errors
    (log6) of the stance soles: independent of the linearisation under test.
    """
    q0 = biped.reference_configuration()
    targets = {side: biped.sole_placement(q0, side) for side in stance}
    joints = q0.copy()
    joints[list(biped.joint_q_indices)] += joint_offset

    def configuration(base: np.ndarray) -> np.ndarray:
        q = joints.copy()
        tangent = np.zeros(biped.nv)
        tangent[:6] = base
        q[:7] = pin.integrate(biped.model, joints, tangent)[:7]
        return q

    def residual(base: np.ndarray) -> np.ndarray:
        q = configuration(base)
        return np.concatenate(
            [pin.log6(targets[s].actInv(biped.sole_placement(q, s))).vector for s in stance]
        )

    solution = least_squares(residual, np.zeros(6), xtol=1e-14, ftol=1e-14, gtol=1e-14)
    return biped.com(configuration(solution.x))


def test_offset_reaches_only_its_joint_in_the_posture_task(talos: Biped) -> None:
    plan = _standing_plan(talos)
    stabilizer = Stabilizer(talos)
    posture = _task(stabilizer, PostureTask)
    q, v = talos.reference_configuration(), np.zeros(talos.nv)
    stabilizer.state.update(q, v, ("left", "right"))
    selection, before = posture.residual(stabilizer.state, plan, 0)  # type: ignore[attr-defined]
    joint = talos.module_names.index("left_ankle_pitch")
    stabilizer.set_gait_offsets(GaitOffsets.from_mapping(talos, {"left_ankle_pitch": DELTA}))
    _, after = posture.residual(stabilizer.state, plan, 0)  # type: ignore[attr-defined]
    expected = np.zeros(12)
    expected[joint] = posture.stiffness * DELTA  # type: ignore[attr-defined]
    np.testing.assert_allclose(after - before, expected, atol=1e-12)
    # That row of the task drives the URDF joint of left_ankle_pitch (TOML: leg_left_5_joint).
    urdf_joint = talos.model.joints[talos.model.getJointId("leg_left_5_joint")]
    assert np.flatnonzero(selection[joint]).tolist() == [urdf_joint.idx_v]


def test_com_task_target_moves_by_the_implied_shift(talos: Biped) -> None:
    stabilizer = Stabilizer(talos)
    com_task = _task(stabilizer, CoMTask)
    offsets = GaitOffsets.from_mapping(talos, {"right_ankle_pitch": DELTA, "left_knee": -DELTA})
    stabilizer.set_gait_offsets(offsets)
    np.testing.assert_array_equal(com_task.target_offset, offsets.com_shift_in_world)  # type: ignore[attr-defined]
    stabilizer.set_gait_offsets(GaitOffsets.zeros())
    np.testing.assert_array_equal(com_task.target_offset, np.zeros(3))  # type: ignore[attr-defined]


@pytest.mark.parametrize("stance", [("left", "right"), ("left",)])
@pytest.mark.parametrize(
    "module", ["left_ankle_pitch", "left_hip_pitch", "left_knee", "right_ankle_roll"]
)
def test_com_shift_matches_a_finite_difference_with_soles_fixed(
    talos: Biped, stance: tuple[str, ...], module: str
) -> None:
    column = talos.module_names.index(module)
    epsilon = 1e-5
    offset = np.zeros(12)
    offset[column] = epsilon
    base = talos.com(talos.reference_configuration())
    finite_difference = (_soles_fixed_com(talos, offset, stance) - base) / epsilon
    predicted = com_shift_jacobian(talos, stance)[:, column]
    np.testing.assert_allclose(predicted, finite_difference, atol=2e-4)


def test_ankle_pitch_offset_moves_the_measured_zmp_the_predicted_way(talos: Biped) -> None:
    """Closed loop: a +1 degree offset on both ankle pitches moves the static ZMP by about dc_x."""
    plan = _standing_plan(talos, duration=2.5, dt=0.01)
    offsets = GaitOffsets.from_mapping(
        talos, {"left_ankle_pitch": DELTA, "right_ankle_pitch": DELTA}
    )
    zmps = []
    for applied in (GaitOffsets.zeros(), offsets):
        plant, stabilizer = PinocchioPlant(talos), Stabilizer(talos)
        stabilizer.set_gait_offsets(applied)
        for tick in range(len(plan)):
            solution = stabilizer.step(plant.q, plant.v, plan, tick, plant.contacts)
            plant.step(solution.tau, plan.dt)
        assert plant.fall() is None
        zmps.append(plant.measured_zmp())
    shift = zmps[1] - zmps[0]
    assert offsets.com_shift_in_world[0] < -0.005  # kinematics: the robot leans back
    np.testing.assert_allclose(shift[0], offsets.com_shift_in_world[0], rtol=0.1)


def test_bad_offsets_are_rejected(talos: Biped) -> None:
    with pytest.raises(InvalidInputError, match=r"angles.*shape \(12,\)"):
        GaitOffsets(np.zeros(11))
    with pytest.raises(InvalidInputError, match="finite"):
        GaitOffsets.from_angles(talos, np.full(12, np.nan))
    with pytest.raises(UnknownChoiceError, match="left_ankle_pich.*left_ankle_pitch"):
        GaitOffsets.from_mapping(talos, {"left_ankle_pich": 0.1})
    with pytest.raises(UnknownChoiceError, match="stance sides"):
        com_shift_jacobian(talos, ("middle",))


def test_offsets_are_read_only(talos: Biped) -> None:
    offsets = GaitOffsets.from_mapping(talos, {"left_hip_roll": DELTA})
    with pytest.raises(ValueError, match="read-only"):
        offsets.angles[0] = 1.0
