"""The generated MuJoCo model against Pinocchio: masses, kinematics, dynamics."""

from __future__ import annotations

import re
from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from zmpq.biped import Biped
from zmpq.description import known_robots
from zmpq.exceptions import InvalidParameterError, RobotDescriptionError
from zmpq.plants.mjcf import (
    MjcfSettings,
    build_mjcf,
    q_from_qpos,
    qpos_from_q,
    qvel_from_v,
    v_from_qvel,
)

ROBOT_NAMES = tuple(known_robots())


@pytest.fixture(scope="module")
def mujoco_models(bipeds: dict[str, Biped]) -> dict[str, mujoco.MjModel]:
    return {name: mujoco.MjModel.from_xml_string(build_mjcf(b)) for name, b in bipeds.items()}


def mujoco_state(model: mujoco.MjModel, q: np.ndarray, v: np.ndarray) -> mujoco.MjData:
    data = mujoco.MjData(model)
    data.qpos[:] = qpos_from_q(q)
    data.qvel[:] = qvel_from_v(q, v)
    mujoco.mj_forward(model, data)
    return data


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_joint_order_and_mass(
    bipeds: dict[str, Biped], mujoco_models: dict[str, mujoco.MjModel], name: str
) -> None:
    biped, model = bipeds[name], mujoco_models[name]
    assert (model.nq, model.nv, model.nu) == (19, 18, 12)
    for k, joint_name in enumerate(biped.joint_names):
        joint = model.joint(joint_name)
        assert joint.qposadr[0] == biped.joint_q_indices[k]
        assert model.actuator(joint_name).trnid[0] == joint.id
    assert model.body_mass.sum() == pytest.approx(biped.mass, rel=1e-12)


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_com_and_soles_match_pinocchio(
    bipeds: dict[str, Biped], mujoco_models: dict[str, mujoco.MjModel], name: str
) -> None:
    biped, model = bipeds[name], mujoco_models[name]
    rng = np.random.default_rng(3)
    for _ in range(10):
        q = biped.random_configuration(rng)
        data = mujoco_state(model, q, np.zeros(biped.nv))
        np.testing.assert_allclose(
            data.subtree_com[model.body(biped.model.names[1]).id], biped.com(q), atol=1e-9
        )
        for side, placement in biped.foot_placements(q).items():
            np.testing.assert_allclose(
                data.site(f"{side}_sole").xpos, placement.translation, atol=1e-9
            )
            np.testing.assert_allclose(
                data.site(f"{side}_sole").xmat.reshape(3, 3), placement.rotation, atol=1e-9
            )


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_mass_matrix_and_bias_match_pinocchio(
    bipeds: dict[str, Biped], mujoco_models: dict[str, mujoco.MjModel], name: str
) -> None:
    """M and the bias forces agree once velocities are mapped.

    MuJoCo's free-joint velocity has its linear part in the world frame,
    ``qvel = S v`` with ``S = diag(R, I)``, so generalised forces map as
    ``tau_mj = S tau_pin`` and ``M_mj = S M_pin S^T``.
    """
    biped, model = bipeds[name], mujoco_models[name]
    rng = np.random.default_rng(4)
    for _ in range(10):
        q = biped.random_configuration(rng)
        v = rng.uniform(-1.0, 1.0, biped.nv)
        data = mujoco_state(model, q, v)
        selection = np.eye(biped.nv)
        selection[:3, :3] = pin.XYZQUATToSE3(q[:7]).rotation
        mass_pin = pin.crba(biped.model, biped.model.createData(), q)
        mass_pin = np.triu(mass_pin) + np.triu(mass_pin, 1).T
        mass_mj = np.zeros((model.nv, model.nv))
        mujoco.mj_fullM(model, data, mass_mj)
        np.testing.assert_allclose(mass_mj, selection @ mass_pin @ selection.T, atol=1e-9)
        # Pinocchio's base acceleration is d/dt of the body-frame velocity:
        # mapping MuJoCo's world-frame one adds -omega x v to it.
        correction = np.zeros(biped.nv)
        correction[:3] = -np.cross(v[3:6], v[:3])
        bias_pin = pin.nle(biped.model, biped.model.createData(), q, v)
        np.testing.assert_allclose(
            data.qfrc_bias, selection @ (bias_pin + mass_pin @ correction), atol=1e-8
        )


def test_coordinate_maps_round_trip(talos: Biped) -> None:
    rng = np.random.default_rng(5)
    q = talos.random_configuration(rng)
    v = rng.uniform(-1, 1, talos.nv)
    np.testing.assert_allclose(q_from_qpos(qpos_from_q(q)), q)
    np.testing.assert_allclose(v_from_qvel(q, qvel_from_v(q, v)), v)


def test_soles_rest_on_the_floor(talos: Biped, mujoco_models: dict[str, mujoco.MjModel]) -> None:
    """At the reference posture the sole boxes touch the floor without penetrating it."""
    model = mujoco_models["talos"]
    data = mujoco_state(model, talos.reference_configuration(), np.zeros(talos.nv))
    floor = model.geom("floor").id
    soles = {model.geom("left_sole").id, model.geom("right_sole").id}
    touching = [
        c
        for c in data.contact[: data.ncon]
        if {c.geom1, c.geom2} & soles and floor in (c.geom1, c.geom2)
    ]
    assert len(touching) >= 2
    assert min(c.dist for c in touching) > -2e-3  # [m] soles tilt 2 mrad at half_sitting


def test_bad_settings() -> None:
    with pytest.raises(RobotDescriptionError, match="at least twice the timestep"):
        MjcfSettings(timestep=0.004, contact_time_constant=0.005)
    with pytest.raises(InvalidParameterError, match="`floor_pitch` must be in"):
        MjcfSettings(floor_pitch=1.0)


def test_visual_meshes_resolved_and_placed_as_in_pinocchio(talos: Biped) -> None:
    """package:// meshes load from example-robot-data, sit where Pinocchio puts
    them, and change no inertia."""
    xml = build_mjcf(talos, MjcfSettings(visual_meshes=True))
    files = re.findall(r'<mesh name="[^"]+" file="([^"]+)"', xml)
    assert len(files) > 40
    assert all(Path(f).is_absolute() and Path(f).is_file() for f in files)
    model = mujoco.MjModel.from_xml_string(xml)
    plain = mujoco.MjModel.from_xml_string(build_mjcf(talos))
    np.testing.assert_array_equal(model.body_mass, plain.body_mass)
    np.testing.assert_array_equal(model.body_inertia, plain.body_inertia)
    geometry = talos.visual_geometry()
    q = talos.random_configuration(np.random.default_rng(6))
    data = mujoco_state(model, q, np.zeros(talos.nv))
    geometry_data = pin.GeometryData(geometry)
    pin.updateGeometryPlacements(talos.model, talos.model.createData(), geometry, geometry_data, q)
    for index, placement in enumerate(geometry_data.oMg):
        name = f"visual_{index}"
        if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, name) < 0:
            continue  # a mesh format MuJoCo does not read
        # MuJoCo re-centres a mesh on its centroid (mesh_pos, mesh_quat): undo
        # that to find where the mesh's own origin is in the world.
        geom = data.geom(name)
        mesh = model.geom_dataid[model.geom(name).id]
        mesh_rotation = np.zeros(9)
        mujoco.mju_quat2Mat(mesh_rotation, model.mesh_quat[mesh])
        shift = mesh_rotation.reshape(3, 3).T @ model.mesh_pos[mesh]
        origin = geom.xpos - geom.xmat.reshape(3, 3) @ shift
        np.testing.assert_allclose(origin, placement.translation, atol=1e-9)
