"""ZMP and CoP against closed forms and Pinocchio's inverse dynamics."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from zmpq.biped import Biped
from zmpq.description import known_robots
from zmpq.exceptions import InvalidInputError
from zmpq.zmp import (
    GRAVITY,
    cart_table_zmp,
    center_of_pressure,
    contact_cop,
    wrench_about_origin,
)

ROBOT_NAMES = tuple(known_robots())


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_static_zmp_is_com_projection(bipeds: dict[str, Biped], name: str) -> None:
    biped = bipeds[name]
    rng = np.random.default_rng(0)
    zero = np.zeros(biped.nv)
    configurations = [biped.reference_configuration()]
    configurations += [biped.random_configuration(rng) for _ in range(20)]
    for q in configurations:
        zmp = biped.zmp(q, zero, zero)
        np.testing.assert_allclose(zmp, biped.com(q)[:2], rtol=0, atol=1e-9)


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_rigid_translation_is_cart_table(bipeds: dict[str, Biped], name: str) -> None:
    biped = bipeds[name]
    rng = np.random.default_rng(1)
    zero = np.zeros(biped.nv)
    for _ in range(20):
        q = biped.random_configuration(rng)
        acc_in_world = np.append(rng.uniform(-3.0, 3.0, 2), 0.0)  # [m/s^2]
        rotation = pin.Quaternion(q[6], q[3], q[4], q[5]).toRotationMatrix()
        a = zero.copy()
        a[:3] = rotation.T @ acc_in_world  # free-flyer acceleration is in the base frame
        zmp = biped.zmp(q, zero, a)
        expected = cart_table_zmp(biped.com(q), acc_in_world)
        np.testing.assert_allclose(zmp, expected, rtol=0, atol=1e-9)


def rnea_zmp(biped: Biped, q: np.ndarray, v: np.ndarray, a: np.ndarray, h: float) -> np.ndarray:
    """ZMP from the base wrench that RNEA asks for, solved by hand in the test."""
    data = biped.model.createData()
    tau = pin.rnea(biped.model, data, q, v, a)
    transform_base_to_world = pin.XYZQUATToSE3(q[:7])
    wrench = transform_base_to_world.act(pin.Force(tau[:6]))
    f, n = wrench.linear, wrench.angular
    return np.array([(h * f[0] - n[1]) / f[2], (h * f[1] + n[0]) / f[2]])


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_multibody_zmp_matches_rnea_base_wrench(bipeds: dict[str, Biped], name: str) -> None:
    biped = bipeds[name]
    rng = np.random.default_rng(2)
    for trial in range(30):
        q = biped.random_configuration(rng)
        v = rng.uniform(-1.0, 1.0, biped.nv)
        a = rng.uniform(-2.0, 2.0, biped.nv)
        h = 0.05 * (trial % 3)  # [m] several ground heights
        np.testing.assert_allclose(
            biped.zmp(q, v, a, ground_height=h), rnea_zmp(biped, q, v, a, h), atol=1e-6
        )


def test_cart_table_closed_form() -> None:
    zmp = cart_table_zmp([0.1, -0.2, 0.8], [1.0, 2.0], ground_height=0.0)
    np.testing.assert_allclose(zmp, [0.1 - 0.8 / GRAVITY, -0.2 - 1.6 / GRAVITY])
    raised = cart_table_zmp([0.1, -0.2, 0.9], [1.0, 2.0, 0.0], ground_height=0.1)
    np.testing.assert_allclose(raised, zmp)


def test_cop_of_point_forces_is_force_weighted_mean() -> None:
    points = np.array([[0.1, 0.2, 0.0], [-0.3, 0.0, 0.0], [0.0, -0.1, 0.0]])
    normals = np.array([100.0, 300.0, 600.0])  # [N]
    wrenches = [
        wrench_about_origin([0.0, 0.0, fz], p) for fz, p in zip(normals, points, strict=True)
    ]
    expected = (normals[:, None] * points[:, :2]).sum(axis=0) / normals.sum()
    np.testing.assert_allclose(contact_cop(wrenches), expected, atol=1e-15)


def test_cop_of_slanted_force_on_raised_ground() -> None:
    """A force through a point of the plane z = h has its CoP at that point."""
    point = np.array([0.3, -0.1, 0.2])
    wrench = wrench_about_origin([40.0, -25.0, 500.0], point)
    np.testing.assert_allclose(center_of_pressure(wrench, ground_height=0.2), point[:2])


def test_bad_inputs(talos: Biped) -> None:
    zero = np.zeros(talos.nv)
    q = talos.reference_configuration()
    with pytest.raises(InvalidInputError, match=r"`v` must have shape \(18,\)"):
        talos.zmp(q, np.zeros(19), zero)
    a = zero.copy()
    a[3] = np.inf
    with pytest.raises(InvalidInputError, match="`a` must hold only finite numbers"):
        talos.zmp(q, zero, a)
    falling = zero.copy()
    falling[2] = -2 * GRAVITY  # base accelerating down faster than gravity
    with pytest.raises(InvalidInputError, match="non-positive vertical contact force"):
        talos.zmp(q, zero, falling)
    with pytest.raises(InvalidInputError, match="positive vertical force"):
        center_of_pressure([0, 0, -1.0, 0, 0, 0])
    with pytest.raises(InvalidInputError, match=r"shape \(n, 6\)"):
        contact_cop(np.zeros((2, 5)))
    with pytest.raises(InvalidInputError, match="2 or 3 entries"):
        cart_table_zmp([0, 0, 1.0], [1.0])
