"""The analytic plant obeys Newton-Euler: statics, free fall, impulses, falls."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from zmpq.biped import Biped
from zmpq.plants.disturbances import Payload, Push
from zmpq.plants.pinocchio_plant import PinocchioPlant
from zmpq.zmp import GRAVITY

DT = 0.001


def gravity_compensation(biped: Biped, q: np.ndarray) -> np.ndarray:
    """Joint torques holding ``q`` still on both soles (least-squares contact wrenches)."""
    model, data = biped.model, biped.model.createData()
    gravity = pin.computeGeneralizedGravity(model, data, q)
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    jacobian = np.vstack(
        [
            pin.getFrameJacobian(model, data, frame, pin.LOCAL)
            for frame in biped.sole_frame_ids.values()
        ]
    )
    wrenches = np.linalg.lstsq(jacobian[:, :6].T, gravity[:6], rcond=None)[0]
    return gravity[6:] - jacobian[:, 6:].T @ wrenches


def test_static_equilibrium_under_gravity_compensation(talos: Biped) -> None:
    plant = PinocchioPlant(talos)
    q0 = plant.q.copy()
    tau = gravity_compensation(talos, q0)
    plant.step(tau, DT)
    total = np.sum(list(plant.contact_wrenches().values()), axis=0)
    # the reference soles are tilted by ~2 mrad; the flat anchors correct it slowly
    np.testing.assert_allclose(total[:3], [0.0, 0.0, talos.mass * GRAVITY], atol=0.5)
    static_zmp = talos.com(q0)[:2]  # static ZMP = CoM ground projection
    np.testing.assert_allclose(plant.measured_zmp(), static_zmp, atol=1e-3)
    for _ in range(300):
        plant.step(tau, DT)
    assert np.abs(pin.difference(talos.model, q0, plant.q)).max() < 5e-3
    assert plant.fall() is None


def test_free_fall_accelerates_the_com_at_g(talos: Biped) -> None:
    q = talos.reference_configuration()
    q[2] += 0.5
    plant = PinocchioPlant(talos, q=q)
    assert plant.contacts == ()
    com0 = talos.com(q)
    ticks = 100
    for _ in range(ticks):
        plant.step(np.zeros(12), DT)
    # semi-implicit Euler: v_n = -g n dt, z_n = z_0 - g dt^2 n (n + 1) / 2
    drop = GRAVITY * DT**2 * ticks * (ticks + 1) / 2
    np.testing.assert_allclose(talos.com(plant.q) - com0, [0.0, 0.0, -drop], atol=1e-9)


def test_push_changes_the_momentum_by_its_impulse(talos: Biped) -> None:
    q = talos.reference_configuration()
    q[2] += 1.0
    push = Push(force=50.0, direction=(1.0, 2.0, 0.0), start=0.0, duration=0.02)
    plant = PinocchioPlant(talos, q=q, pushes=[push], min_trunk_height=-10.0)
    pushed_ticks = 0
    for _ in range(40):
        pushed_ticks += push.active(plant.time)
        plant.step(np.zeros(12), DT)
    data = talos.model.createData()
    pin.centerOfMass(talos.model, data, plant.q, plant.v)
    expected = push.force_in_world * pushed_ticks * DT / talos.mass  # [m/s]
    expected[2] -= GRAVITY * 40 * DT
    # joint-space Euler conserves momentum only to O(dt) while the limbs move
    np.testing.assert_allclose(data.vcom[0], expected, rtol=1e-3, atol=1e-6)
    assert math.isclose(np.linalg.norm(push.force_in_world), 50.0)


def test_payload_changes_the_plant_not_the_robot(talos: Biped) -> None:
    mass = talos.mass
    payload = Payload(10.0, (0.05, 0.0, 0.2))
    plant = PinocchioPlant(talos, payload=payload)
    assert math.isclose(plant.mass, mass + 10.0)
    assert math.isclose(talos.mass, mass)
    q = plant.q
    trunk = talos.model.getFrameId(talos.description.trunk_frame)
    data = talos.model.createData()
    pin.framesForwardKinematics(talos.model, data, q)
    payload_in_world = data.oMf[trunk].act(np.array(payload.offset_in_trunk))
    expected = (mass * talos.com(q) + 10.0 * payload_in_world) / (mass + 10.0)
    com = pin.centerOfMass(plant.model, plant.model.createData(), q)
    np.testing.assert_allclose(com, expected, atol=1e-12)


def test_touchdown_is_a_plastic_impact(talos: Biped) -> None:
    plant = PinocchioPlant(talos)
    plant.set_planned_contacts(("right",))
    assert plant.contacts == ("right",)
    v = plant.v.copy()
    v[talos.joint_v_indices[:6]] = 0.3  # left leg joints moving
    plant._v = v  # a foot arriving with a velocity
    plant.set_planned_contacts(("left", "right"))
    assert plant.contacts == ("left", "right")
    model, data = talos.model, talos.model.createData()
    pin.forwardKinematics(model, data, plant.q, plant.v)
    for frame in talos.sole_frame_ids.values():
        velocity = pin.getFrameVelocity(model, data, frame, pin.LOCAL).vector
        np.testing.assert_allclose(velocity, 0.0, atol=1e-8)


def test_a_lifted_foot_waits_to_touch_down(talos: Biped) -> None:
    plant = PinocchioPlant(talos)
    plant.set_planned_contacts(("right",))
    plant._q[talos.joint_q_indices[3]] += 0.3  # bend the left knee: sole lifts
    plant.set_planned_contacts(("left", "right"))
    assert plant.contacts == ("right",)
    plant.set_planned_contacts(("left",))  # the last sole on the ground stays
    assert plant.contacts == ("right",)


def test_zero_torques_fall_and_say_why(talos: Biped) -> None:
    plant = PinocchioPlant(talos)
    for _ in range(3000):
        plant.step(np.zeros(12), DT)
        if plant.fall() is not None:
            break
    fall = plant.fall()
    assert fall is not None and 0.0 < fall.time < 3.0
    assert "sole" in fall.reason or "trunk" in fall.reason
