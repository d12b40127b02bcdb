"""MuJoCo plant: its contact forces obey Newton-Euler as Pinocchio computes it."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from zmpq.biped import Biped
from zmpq.exceptions import InvalidParameterError
from zmpq.plants.disturbances import Payload, Push
from zmpq.plants.mujoco_plant import MujocoPlant
from zmpq.zmp import GRAVITY

STIFFNESS = 3000.0  # [N m/rad] joint PD that keeps the robot up (and swaying)
DAMPING = 60.0  # [N m s/rad]


def joint_pd(biped: Biped, plant: MujocoPlant) -> np.ndarray:
    q_ref = biped.reference_configuration()
    return -STIFFNESS * (plant.q[7:] - q_ref[7:]) - DAMPING * plant.v[6:]


def pinocchio_acceleration(plant: MujocoPlant) -> np.ndarray:
    """MuJoCo's qacc in Pinocchio's convention (base terms of the body frame)."""
    q, v = plant.q, plant.v
    rotation = pin.XYZQUATToSE3(q[:7]).rotation
    a = plant.data.qacc.copy()
    a[:3] = rotation.T @ a[:3] - np.cross(v[3:6], v[:3])
    return a


def test_measured_zmp_is_the_multibody_zmp_of_the_motion(talos: Biped) -> None:
    """CoP of MuJoCo's contact forces = ZMP from Pinocchio's centroidal momentum rate."""
    plant = MujocoPlant(talos)
    checked = 0
    for tick in range(800):
        plant.step(joint_pd(talos, plant), 0.001)
        if tick % 40 == 39:
            zmp = talos.zmp(plant.q, plant.v, pinocchio_acceleration(plant))
            np.testing.assert_allclose(plant.measured_zmp(), zmp, atol=1e-6)
            checked += 1
    assert checked == 20 and plant.fall() is None
    assert plant.contacts == ("left", "right")


def test_push_enters_the_momentum_balance(talos: Biped) -> None:
    """Contact forces + push = m (c_ddot - g) while a 60 N lateral push acts."""
    push = Push(force=60.0, direction="y", start=0.2, duration=0.1)
    plant = MujocoPlant(talos, pushes=[push])
    data = talos.model.createData()
    for _ in range(280):
        plant.step(joint_pd(talos, plant), 0.001)
    assert push.active(plant.time - 0.001)
    pin.centerOfMass(talos.model, data, plant.q, plant.v, pinocchio_acceleration(plant))
    contact_force = sum(plant.contact_wrenches().values())[:3]
    expected = talos.mass * (data.acom[0] - np.array([0.0, 0.0, -GRAVITY]))
    np.testing.assert_allclose(contact_force + push.force_in_world, expected, atol=1e-6)


def test_payload_is_in_the_plant_only(talos: Biped) -> None:
    plant = MujocoPlant(talos, payload=Payload(10.0, (0.05, 0.0, 0.2)))
    assert plant.mass == pytest.approx(talos.mass + 10.0)
    for _ in range(300):
        plant.step(joint_pd(talos, plant), 0.001)
    normal = sum(plant.contact_wrenches().values())[2]
    assert normal > talos.mass * GRAVITY + 50.0  # the soles carry the extra 98 N (swaying)


def test_unactuated_robot_falls(talos: Biped) -> None:
    plant = MujocoPlant(talos)
    for _ in range(1500):
        plant.step(np.zeros(12), 0.001)
        if plant.fall() is not None:
            break
    fall = plant.fall()
    assert fall is not None and fall.time < 1.5
    assert "trunk" in fall.reason or "rolls" in fall.reason


def test_bad_step(talos: Biped) -> None:
    plant = MujocoPlant(talos)
    with pytest.raises(InvalidParameterError, match="multiple of the MuJoCo time step"):
        plant.step(np.zeros(12), 0.0015)
