"""Biped model: loading, masses, reference posture, errors."""

from __future__ import annotations

import re
import shutil
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import pinocchio as pin
import pytest

from zmpq.biped import Biped
from zmpq.description import known_robots
from zmpq.exceptions import (
    FrameNotFoundError,
    InvalidInputError,
    JointCountError,
    RobotDescriptionError,
    UnknownChoiceError,
    ZmpqError,
)
from zmpq.resources import resolve_package_uri

ROBOT_NAMES = tuple(known_robots())


def urdf_total_mass(path: Path) -> float:
    """Sum of the link masses written in a URDF, read as plain XML."""
    root = ElementTree.parse(path).getroot()
    return sum(float(m.get("value")) for m in root.iter("mass"))


def test_talos_dimensions(talos: Biped) -> None:
    assert (talos.nq, talos.nv) == (19, 18)
    assert len(talos.joint_names) == 12
    assert talos.joint_names[0] == "leg_left_1_joint"
    assert talos.joint_names[-1] == "leg_right_6_joint"
    assert talos.mass == pytest.approx(90.27, abs=0.005)


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_mass_is_the_urdf_mass(bipeds: dict[str, Biped], name: str) -> None:
    biped = bipeds[name]
    assert biped.mass == pytest.approx(urdf_total_mass(biped.description.urdf), rel=1e-12)


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_locking_keeps_the_com(bipeds: dict[str, Biped], name: str) -> None:
    """The reduced model's CoM equals the full model's at the same posture."""
    biped = bipeds[name]
    full = pin.buildModelFromUrdf(str(biped.description.urdf), pin.JointModelFreeFlyer())
    pin.loadReferenceConfigurations(full, str(biped.description.srdf), False)
    q_full = np.array(full.referenceConfigurations[biped.description.reference_posture])
    q = biped.reference_configuration()
    q_full[:7] = q[:7]
    for name_j in biped.joint_names:
        q_full[full.joints[full.getJointId(name_j)].idx_q] = q[
            biped.model.joints[biped.model.getJointId(name_j)].idx_q
        ]
    com_full = pin.centerOfMass(full, full.createData(), q_full)
    np.testing.assert_allclose(biped.com(q), com_full, atol=1e-12)


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_reference_soles_flat_on_ground(bipeds: dict[str, Biped], name: str) -> None:
    biped = bipeds[name]
    placements = biped.foot_placements(biped.reference_configuration())
    for placement in placements.values():
        assert placement.translation[2] == pytest.approx(0.0, abs=1e-3)
        assert placement.rotation[2, 2] == pytest.approx(1.0, abs=1e-4)
    middle = 0.5 * (placements["left"].translation + placements["right"].translation)
    np.testing.assert_allclose(middle, 0.0, atol=1e-12)
    assert placements["left"].translation[1] > placements["right"].translation[1]


def test_joint_indices_point_at_named_joints(talos: Biped) -> None:
    for k, name in enumerate(talos.joint_names):
        joint = talos.model.joints[talos.model.getJointId(name)]
        assert talos.joint_q_indices[k] == joint.idx_q
        assert talos.joint_v_indices[k] == joint.idx_v


def test_load_by_path(talos: Biped) -> None:
    biped = Biped.load(talos.description.source)
    assert biped.mass == talos.mass


def test_talos_mesh_uris_resolve(talos: Biped) -> None:
    text = talos.description.urdf.read_text()
    uris = set(re.findall(r'filename="(package://[^"]+)"', text))
    assert uris
    for uri in uris:
        assert resolve_package_uri(uri).is_file(), uri


def test_unknown_robot_lists_known() -> None:
    with pytest.raises(UnknownChoiceError, match="unknown robot 'nao'; known: .*talos"):
        Biped.load("nao")


def test_missing_file() -> None:
    with pytest.raises(RobotDescriptionError, match="no such robot description file"):
        Biped.load("/nonexistent/robot.toml")


def copy_description(tmp_path: Path, edit: tuple[str, str] | None = None) -> Path:
    """A copy of talos.toml next to nothing else, optionally with one edit."""
    source = Path(__file__).resolve().parent.parent / "robots" / "talos.toml"
    target = tmp_path / "robot.toml"
    shutil.copy(source, target)
    if edit is not None:
        old, new = edit
        text = target.read_text()
        assert old in text
        target.write_text(text.replace(old, new, 1))
    return target


def test_eleven_joints_rejected(tmp_path: Path) -> None:
    text = copy_description(tmp_path).read_text()
    cut = text.rindex("[[joints]]")
    (tmp_path / "robot.toml").write_text(text[:cut])
    with pytest.raises(JointCountError, match="exactly 12 actuated leg joints, found 11"):
        Biped.load(tmp_path / "robot.toml")


def test_non_leg_joint_with_many_dofs_rejected(tmp_path: Path) -> None:
    path = copy_description(tmp_path, ('"leg_left_1_joint"', '"root_joint"'))
    with pytest.raises(JointCountError, match="'root_joint' has 6 degrees of freedom"):
        Biped.load(path)


def test_unknown_joint(tmp_path: Path) -> None:
    path = copy_description(tmp_path, ('"leg_left_1_joint"', '"leg_left_7_joint"'))
    with pytest.raises(FrameNotFoundError, match="joint 'leg_left_7_joint' is not in"):
        Biped.load(path)


def test_missing_sole_frame(tmp_path: Path) -> None:
    path = copy_description(tmp_path, ('"left_sole_link"', '"left_sole_typo"'))
    with pytest.raises(FrameNotFoundError, match="frame 'left_sole_typo'"):
        Biped.load(path)


def test_missing_key(tmp_path: Path) -> None:
    path = copy_description(tmp_path, ("friction = 0.6", ""))
    with pytest.raises(RobotDescriptionError, match="missing key 'friction'"):
        Biped.load(path)


def test_bad_value(tmp_path: Path) -> None:
    path = copy_description(tmp_path, ("length = 0.205", "length = -0.205"))
    with pytest.raises(RobotDescriptionError, match="'length' must be a positive number"):
        Biped.load(path)


def test_bad_urdf_path(tmp_path: Path) -> None:
    path = copy_description(tmp_path, ("talos_reduced.urdf", "missing.urdf"))
    with pytest.raises(RobotDescriptionError, match=r"urdf file .*missing\.urdf does not exist"):
        Biped.load(path)


def test_unknown_posture(tmp_path: Path) -> None:
    path = copy_description(tmp_path, ('"half_sitting"', '"squat"'))
    with pytest.raises(
        UnknownChoiceError,
        match="unknown reference posture 'squat'; known: half_sitting",
    ):
        Biped.load(path)


def test_invalid_toml(tmp_path: Path) -> None:
    path = copy_description(tmp_path, ("friction = 0.6", "friction = = 0.6"))
    with pytest.raises(RobotDescriptionError, match="invalid TOML"):
        Biped.load(path)


def test_bad_configuration(talos: Biped) -> None:
    with pytest.raises(InvalidInputError, match=r"`q` must have shape \(19,\)"):
        talos.com(np.zeros(18))
    q = talos.reference_configuration()
    q[9] = np.nan
    with pytest.raises(InvalidInputError, match="`q` must hold only finite numbers"):
        talos.com(q)
    with pytest.raises(UnknownChoiceError, match="unknown side 'middle'"):
        talos.sole_placement(talos.reference_configuration(), "middle")  # type: ignore[arg-type]


def test_errors_share_a_base() -> None:
    for error in (
        UnknownChoiceError,
        JointCountError,
        FrameNotFoundError,
        InvalidInputError,
    ):
        assert issubclass(error, ZmpqError)


def test_legs_listed_in_the_wrong_order_are_rejected(tmp_path: Path) -> None:
    # swap the first hip joints: the left leg's list then holds a right-leg joint
    text = copy_description(tmp_path).read_text()
    text = text.replace('"leg_left_1_joint"', '"@"').replace(
        '"leg_right_1_joint"', '"leg_left_1_joint"'
    )
    (tmp_path / "robot.toml").write_text(text.replace('"@"', '"leg_right_1_joint"'))
    with pytest.raises(
        RobotDescriptionError, match="'leg_right_1_joint' is listed for the left leg"
    ):
        Biped.load(tmp_path / "robot.toml")


def test_a_joint_moving_both_soles_is_not_a_leg_joint(tmp_path: Path) -> None:
    # the torso joint sits above both hips: it moves both soles
    path = copy_description(tmp_path, ('"leg_left_1_joint"', '"torso_1_joint"'))
    with pytest.raises(RobotDescriptionError, match="'torso_1_joint' is listed for the left leg"):
        Biped.load(path)
