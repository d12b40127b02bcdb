"""The URDF generated for PlaCo describes the same robot as zmpq's model."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from zmpq.biped import Biped
from zmpq.exceptions import FrameNotFoundError, RobotDescriptionError
from zmpq.placo_model import PLACO_FRAMES, placo_urdf, write_placo_urdf

ROBOTS = ("talos", "romeo", "alexander")


def _model(path: Path) -> pin.Model:
    return pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())


def _configuration(model: pin.Model, biped: Biped) -> np.ndarray:
    """Biped's reference configuration mapped onto ``model`` by joint name."""
    source = biped.reference_configuration()
    q = pin.neutral(model)
    q[:7] = source[:7]
    for name in biped.joint_names:
        target = model.joints[model.getJointId(name)].idx_q
        q[target] = source[biped.model.joints[biped.model.getJointId(name)].idx_q]
    return q


@pytest.mark.parametrize("name", ROBOTS)
def test_generated_model_matches_the_reduced_biped(
    bipeds: dict[str, Biped], name: str, tmp_path: Path
) -> None:
    biped = bipeds[name]
    model = _model(write_placo_urdf(biped.description, tmp_path))
    assert (model.nq, model.nv) == (19, 18)
    assert sorted(model.names[2:]) == sorted(biped.joint_names)
    data = model.createData()
    q = _configuration(model, biped)
    com = pin.centerOfMass(model, data, q)
    np.testing.assert_allclose(com, biped.com(biped.reference_configuration()), atol=1e-9)
    assert sum(i.mass for i in model.inertias) == pytest.approx(biped.mass)
    pin.framesForwardKinematics(model, data, q)
    placements = biped.foot_placements(biped.reference_configuration())
    for side in ("left", "right"):
        placement = data.oMf[model.getFrameId(f"{side}_foot")]
        np.testing.assert_allclose(placement.homogeneous, placements[side].homogeneous, atol=1e-9)


@pytest.mark.parametrize("name", ROBOTS)
def test_placo_loads_the_model_with_its_frames(
    bipeds: dict[str, Biped], name: str, tmp_path: Path
) -> None:
    import placo

    robot = placo.HumanoidRobot(str(write_placo_urdf(bipeds[name].description, tmp_path)))
    for frame in PLACO_FRAMES:
        assert robot.model.existFrame(frame)
    assert sorted(robot.joint_names()) == sorted(bipeds[name].joint_names)
    assert robot.total_mass() == pytest.approx(bipeds[name].mass)


def test_meshes_and_plugins_are_dropped(talos: Biped) -> None:
    text = placo_urdf(talos.description)
    for tag in ("<mesh", "<visual", "<collision", "<gazebo", "<transmission", "package://"):
        assert tag not in text


def test_file_is_cached_by_content(talos: Biped, tmp_path: Path) -> None:
    first = write_placo_urdf(talos.description, tmp_path)
    second = write_placo_urdf(talos.description, tmp_path)
    assert first == second
    assert first.read_text() == placo_urdf(talos.description)
    assert [p.name for p in tmp_path.iterdir()] == [first.name]


def test_missing_trunk_link_is_reported(talos: Biped) -> None:
    description = dataclasses.replace(talos.description, trunk_frame="no_such_link")
    with pytest.raises(FrameNotFoundError, match="link 'no_such_link' is not in the URDF"):
        placo_urdf(description)


def test_reserved_link_name_is_reported(talos: Biped, tmp_path: Path) -> None:
    urdf = tmp_path / "talos_with_trunk.urdf"
    urdf.write_text(talos.description.urdf.read_text().replace('"torso_2_link"', '"trunk"'))
    description = dataclasses.replace(talos.description, urdf=urdf)
    with pytest.raises(RobotDescriptionError, match="already has a link 'trunk'"):
        placo_urdf(description)


def test_broken_urdf_is_reported(talos: Biped, tmp_path: Path) -> None:
    urdf = tmp_path / "broken.urdf"
    urdf.write_text("<robot name='x'><link name='a'></robot>")
    with pytest.raises(RobotDescriptionError):
        placo_urdf(dataclasses.replace(talos.description, urdf=urdf))
