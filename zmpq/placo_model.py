"""The URDF that PlaCo's ``HumanoidRobot`` needs, generated from a robot TOML.

PlaCo's humanoid classes look up frames named ``left_foot``, ``right_foot``
and ``trunk``. This module rewrites the robot's URDF so that:

- every joint that is not one of the twelve leg joints becomes ``fixed`` at
  its angle in the reference posture (the same posture :class:`~zmpq.biped.Biped`
  locks), so PlaCo sees the same twelve-joint legs as zmpq;
- links ``left_foot`` and ``right_foot`` are attached to the sole frames and
  ``trunk`` to the trunk frame by fixed joints;
- visual and collision meshes are dropped (planning needs none), as are the
  Gazebo and transmission blocks.

The file is written to a cache directory under a name derived from its
content, through a temporary file and a rename, and is never edited by hand.
"""

from __future__ import annotations

import hashlib
import os
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from zmpq.biped import _build_full_model, _reference_posture
from zmpq.description import RobotDescription
from zmpq.exceptions import FrameNotFoundError, RobotDescriptionError

PLACO_FRAMES = ("left_foot", "right_foot", "trunk")
"""Frame names PlaCo's ``HumanoidRobot`` requires."""

DROPPED_TAGS = ("gazebo", "transmission")
DROPPED_LINK_TAGS = ("visual", "collision")


def default_cache_dir() -> Path:
    """Directory where generated URDFs go: ``<tmp>/zmpq-placo``."""
    return Path(tempfile.gettempdir()) / "zmpq-placo"


def locked_joint_angles(description: RobotDescription) -> dict[str, float]:
    """Reference-posture angles (rad or m) of the one-dof joints of the URDF."""
    model = _build_full_model(description)
    q = _reference_posture(model, description)
    angles = {}
    for joint_id in range(2, model.njoints):
        joint = model.joints[joint_id]
        if joint.nq == 1:
            angles[model.names[joint_id]] = float(q[joint.idx_q])
    return angles


def placo_urdf(description: RobotDescription) -> str:
    """URDF text for PlaCo: leg joints free, the rest fixed, PlaCo frames added.

    Raises:
        RobotDescriptionError: The URDF cannot be parsed, or already has a
            link named like a PlaCo frame.
        FrameNotFoundError: A sole or trunk frame is not a URDF link.
    """
    try:
        tree = ET.parse(description.urdf)
    except ET.ParseError as err:
        raise RobotDescriptionError(description.urdf, f"invalid URDF XML: {err}") from err
    robot = tree.getroot()
    _drop_meshes_and_plugins(robot)
    _lock_joints(robot, set(description.joint_names), locked_joint_angles(description))
    links = {link.get("name") for link in robot.iter("link")}
    for side in ("left", "right"):
        sole = description.soles[side]
        parent = sole.frame if sole.parent is None else sole.parent
        offset = (0.0, 0.0, 0.0) if sole.parent is None else sole.translation
        _attach(robot, links, description, f"{side}_foot", parent, offset)
    _attach(robot, links, description, "trunk", description.trunk_frame, (0.0, 0.0, 0.0))
    return ET.tostring(robot, encoding="unicode")


def write_placo_urdf(description: RobotDescription, cache_dir: Path | None = None) -> Path:
    """Write :func:`placo_urdf` to the cache (atomically) and return its path.

    Args:
        description: The robot description.
        cache_dir: Target directory (default :func:`default_cache_dir`).
    """
    text = placo_urdf(description)
    digest = hashlib.sha1(text.encode()).hexdigest()[:12]
    directory = default_cache_dir() if cache_dir is None else Path(cache_dir)
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / f"{description.name}-{digest}.urdf"
    if not path.is_file():
        handle, temporary = tempfile.mkstemp(dir=directory, suffix=".urdf.tmp")
        with os.fdopen(handle, "w") as stream:
            stream.write(text)
        os.replace(temporary, path)
    return path


def _drop_meshes_and_plugins(robot: ET.Element) -> None:
    for tag in DROPPED_TAGS:
        for element in robot.findall(tag):
            robot.remove(element)
    for link in robot.iter("link"):
        for tag in DROPPED_LINK_TAGS:
            for element in link.findall(tag):
                link.remove(element)


def _lock_joints(robot: ET.Element, free: set[str], angles: dict[str, float]) -> None:
    for joint in robot.iter("joint"):
        name, kind = joint.get("name", ""), joint.get("type", "")
        if name in free or kind == "fixed":
            continue
        axis = _axis(joint)
        motion = angles.get(name, 0.0)
        if kind in ("revolute", "continuous"):
            locked = pin.SE3(pin.exp3(axis * motion), np.zeros(3))
        else:
            locked = pin.SE3(np.eye(3), axis * motion)
        _set_origin(joint, _origin(joint) * locked)
        joint.set("type", "fixed")
        for tag in ("axis", "limit", "dynamics", "mimic", "safety_controller", "calibration"):
            for element in joint.findall(tag):
                joint.remove(element)


def _axis(joint: ET.Element) -> NDArray:
    element = joint.find("axis")
    text = "1 0 0" if element is None else element.get("xyz", "1 0 0")
    axis = np.array([float(v) for v in text.split()])
    return axis / np.linalg.norm(axis)


def _origin(joint: ET.Element) -> pin.SE3:
    element = joint.find("origin")
    xyz = "0 0 0" if element is None else element.get("xyz", "0 0 0")
    rpy = "0 0 0" if element is None else element.get("rpy", "0 0 0")
    rotation = pin.rpy.rpyToMatrix(*[float(v) for v in rpy.split()])
    return pin.SE3(rotation, np.array([float(v) for v in xyz.split()]))


def _set_origin(joint: ET.Element, placement: pin.SE3) -> None:
    element = joint.find("origin")
    if element is None:
        element = ET.SubElement(joint, "origin")
    element.set("xyz", " ".join(repr(float(v)) for v in placement.translation))
    rpy = pin.rpy.matrixToRpy(placement.rotation)
    element.set("rpy", " ".join(repr(float(v)) for v in rpy))


def _attach(
    robot: ET.Element,
    links: set[str | None],
    description: RobotDescription,
    name: str,
    parent: str,
    offset: tuple[float, float, float],
) -> None:
    if name in links:
        raise RobotDescriptionError(
            description.urdf, f"already has a link {name!r}, which PlaCo reserves"
        )
    if parent not in links:
        raise FrameNotFoundError(description.source, parent, kind="link")
    ET.SubElement(robot, "link", name=name)
    joint = ET.SubElement(robot, "joint", name=f"{name}_placo_joint", type="fixed")
    ET.SubElement(joint, "parent", link=parent)
    ET.SubElement(joint, "child", link=name)
    ET.SubElement(joint, "origin", xyz=" ".join(repr(float(v)) for v in offset), rpy="0 0 0")
