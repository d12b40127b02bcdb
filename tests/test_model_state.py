"""The controller's model quantities against finite differences and zmpq.support."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from zmpq.biped import Biped
from zmpq.stabilizer.model_state import ModelState
from zmpq.support import sole_corners

EPS = 1e-6


@pytest.fixture(scope="module")
def moving(talos: Biped) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(7)
    return talos.random_configuration(rng, 0.2), rng.normal(0.0, 1.0, talos.nv)


def test_drifts_are_the_derivatives_of_the_velocities(talos: Biped, moving) -> None:
    q, v = moving
    state = ModelState(talos)
    state.update(q, v, ("left", "right"))
    sole_velocity = state.sole_jacobians["left"] @ v
    sole_drift = state.sole_drifts["left"].copy()
    com_velocity, com_drift = state.com_velocity.copy(), state.com_drift.copy()
    # at zero acceleration, d/dt (J v) = drift; step q along v
    state.update(pin.integrate(talos.model, q, v * EPS), v, ("left", "right"))
    np.testing.assert_allclose(
        (state.sole_jacobians["left"] @ v - sole_velocity) / EPS, sole_drift, atol=1e-4
    )
    np.testing.assert_allclose((state.com_velocity - com_velocity) / EPS, com_drift, atol=1e-4)


def test_corner_jacobians_move_the_corners(talos: Biped, moving) -> None:
    q, _ = moving
    state = ModelState(talos)
    state.update(q, np.zeros(talos.nv), ("right",))
    dq = np.random.default_rng(3).normal(0.0, 1.0, talos.nv) * EPS
    before = state.corner_positions["right"].copy()
    jacobian = state.corner_jacobians["right"].copy()
    state.update(pin.integrate(talos.model, q, dq), np.zeros(talos.nv), ("right",))
    np.testing.assert_allclose(
        (state.corner_positions["right"] - before).ravel(), jacobian @ dq, atol=1e-10
    )


def test_corners_are_inset_from_the_sole_edges(talos: Biped) -> None:
    inset = 0.01
    state = ModelState(talos, cop_inset=inset)
    q = talos.reference_configuration()
    state.update(q, np.zeros(talos.nv), ("left", "right"))
    for side in ("left", "right"):
        expected = sole_corners(
            talos.sole_placement(q, side),
            talos.sole_length - 2 * inset,
            talos.sole_width - 2 * inset,
        )
        np.testing.assert_allclose(state.corner_positions[side][:, :2], expected, atol=1e-12)


def test_mass_matrix_is_symmetric_and_matches_crba(talos: Biped, moving) -> None:
    q, v = moving
    state = ModelState(talos)
    state.update(q, v, ())
    reference = pin.crba(talos.model, talos.model.createData(), q)
    reference = np.triu(reference) + np.triu(reference, 1).T
    np.testing.assert_allclose(state.mass_matrix, reference, atol=1e-12)
    np.testing.assert_allclose(
        state.nonlinear_effects, pin.rnea(talos.model, talos.model.createData(), q, v, 0 * v)
    )


def test_frame_and_com_terms_match_pinocchios_own_queries(talos: Biped, moving) -> None:
    # the state derives them from one CRBA and one forward pass; Pinocchio computes each directly
    q, v = moving
    state = ModelState(talos)
    state.update(q, v, ("left",))
    model, data = talos.model, talos.model.createData()
    pin.forwardKinematics(model, data, q, v, 0 * v)
    pin.computeJointJacobians(model, data, q)
    lwa = pin.LOCAL_WORLD_ALIGNED
    trunk = model.getFrameId(talos.description.trunk_frame)
    frames = {side: talos.sole_frame_ids[side] for side in ("left", "right")}
    for side, frame_id in frames.items():
        pin.updateFramePlacement(model, data, frame_id)
        jacobian = pin.getFrameJacobian(model, data, frame_id, lwa)
        np.testing.assert_allclose(state.sole_jacobians[side], jacobian, atol=1e-12)
        velocity = pin.getFrameVelocity(model, data, frame_id, lwa).vector
        np.testing.assert_allclose(state.sole_velocities[side], velocity, atol=1e-12)
    pin.updateFramePlacement(model, data, trunk)
    trunk_jacobian = pin.getFrameJacobian(model, data, trunk, lwa)[3:]
    np.testing.assert_allclose(state.trunk_jacobian, trunk_jacobian, atol=1e-12)
    trunk_velocity = pin.getFrameVelocity(model, data, trunk, lwa).angular
    np.testing.assert_allclose(state.trunk_velocity, trunk_velocity, atol=1e-12)
    np.testing.assert_allclose(state.trunk_rotation, data.oMf[trunk].rotation, atol=1e-15)
    com = pin.centerOfMass(model, data, q, v, 0 * v)
    np.testing.assert_allclose(state.com_in_world, com, atol=1e-12)
    np.testing.assert_allclose(state.com_velocity, data.vcom[0], atol=1e-12)
    np.testing.assert_allclose(state.com_drift, data.acom[0], atol=1e-10)
    com_jacobian = pin.jacobianCenterOfMass(model, data, q)
    np.testing.assert_allclose(state.com_jacobian, com_jacobian, atol=1e-12)
