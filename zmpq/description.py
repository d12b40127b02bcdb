"""Robot descriptions: the ``robots/*.toml`` files.

A robot TOML names the URDF and SRDF, the reference posture, the twelve leg
joints in module order (left leg then right leg, hip to ankle), the sole frames
and their rectangle, and the friction coefficient. Example::

    name = "talos"
    urdf = "example-robot-data:robots/talos_data/robots/talos_reduced.urdf"
    srdf = "example-robot-data:robots/talos_data/srdf/talos.srdf"
    reference_posture = "half_sitting"
    trunk_frame = "torso_2_link"
    friction = 0.7

    [sole]
    length = 0.205  # along the sole frame's x axis, in m
    width = 0.122   # along the sole frame's y axis, in m

    [sole.left]
    frame = "left_sole_link"

    [sole.right]
    frame = "right_sole_link"

    [[joints]]
    name = "leg_left_1_joint"
    module = "left_hip_yaw"
    axis = "yaw"
    # ... twelve entries in all

A sole frame that the URDF lacks is added by giving ``parent`` (an existing
frame) and ``translation`` (in m, in the parent frame) next to ``frame``.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from zmpq.exceptions import (
    JointCountError,
    RobotDescriptionError,
    UnknownChoiceError,
)
from zmpq.resources import bundled_robots_dir, resolve_path

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

SIDES = ("left", "right")
JOINT_AXES = ("yaw", "roll", "pitch")
NUM_LEG_JOINTS = 12


@dataclass(frozen=True)
class LegJoint:
    """One leg joint, in module order.

    Attributes:
        name: Joint name in the URDF.
        module: Name of the learning module that drives this joint.
        axis: Rotation the joint mostly produces: ``"yaw"``, ``"roll"`` or
            ``"pitch"``. Roll joints move the ZMP laterally, pitch joints
            sagittally.
        side: ``"left"`` or ``"right"``.
    """

    name: str
    module: str
    axis: str
    side: str


@dataclass(frozen=True)
class SoleFrame:
    """A sole frame, existing in the URDF or added from a parent frame.

    Attributes:
        frame: Frame name (the sole centre, z axis up when the foot is flat).
        parent: Frame to attach a new sole frame to, or ``None`` if ``frame``
            exists in the URDF.
        translation: Offset of the new frame in ``parent``, in m.
    """

    frame: str
    parent: str | None = None
    translation: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class RobotDescription:
    """Everything zmpq needs to know about a biped, read from its TOML file.

    Attributes:
        name: Robot name.
        source: Path of the TOML file.
        urdf: Absolute path of the URDF.
        srdf: Absolute path of the SRDF, or ``None``.
        reference_posture: Name of the SRDF group state used as reference.
        posture_overrides: Joint angles (rad) that replace the SRDF's.
        joints: The twelve leg joints in module order.
        soles: Sole frame per side.
        sole_length: Sole rectangle length along the sole x axis, in m.
        sole_width: Sole rectangle width along the sole y axis, in m.
        friction: Coulomb friction coefficient between sole and floor.
        trunk_frame: Frame whose orientation is the trunk's.
        description: One-line human description.
    """

    name: str
    source: Path
    urdf: Path
    srdf: Path | None
    reference_posture: str
    joints: tuple[LegJoint, ...]
    soles: dict[str, SoleFrame]
    sole_length: float
    sole_width: float
    friction: float
    trunk_frame: str
    posture_overrides: dict[str, float] = field(default_factory=dict)
    description: str = ""

    @property
    def joint_names(self) -> tuple[str, ...]:
        """URDF names of the twelve leg joints, in module order."""
        return tuple(joint.name for joint in self.joints)

    @property
    def module_names(self) -> tuple[str, ...]:
        """Module names of the twelve leg joints, in module order."""
        return tuple(joint.module for joint in self.joints)


def known_robots() -> dict[str, Path]:
    """Names of the bundled robots and their TOML files."""
    return {path.stem: path for path in sorted(bundled_robots_dir().glob("*.toml"))}


def find_description(name_or_path: str | Path) -> Path:
    """Resolve a robot name or a TOML path to an existing TOML file.

    Raises:
        UnknownChoiceError: If a bare name is not a bundled robot.
        RobotDescriptionError: If a path does not exist.
    """
    text = str(name_or_path)
    looks_like_path = text.endswith(".toml") or "/" in text or "\\" in text
    if looks_like_path:
        path = Path(text).expanduser()
        if not path.is_file():
            raise RobotDescriptionError(path, "no such robot description file")
        return path.resolve()
    robots = known_robots()
    if text not in robots:
        raise UnknownChoiceError("robot", text, robots)
    return robots[text]


def load_description(name_or_path: str | Path) -> RobotDescription:
    """Read and validate a robot description.

    Args:
        name_or_path: A bundled robot name (``"talos"``) or a TOML path.

    Returns:
        The validated description; URDF and SRDF paths are absolute.

    Raises:
        UnknownChoiceError: Unknown robot name.
        RobotDescriptionError: Missing file, missing key, bad value.
        JointCountError: Not exactly twelve leg joints.
    """
    path = find_description(name_or_path)
    try:
        with path.open("rb") as stream:
            raw = tomllib.load(stream)
    except tomllib.TOMLDecodeError as err:
        raise RobotDescriptionError(path, f"invalid TOML: {err}") from err
    return _parse(raw, path)


def _require(raw: dict[str, Any], key: str, kind: type, source: Path) -> Any:
    if key not in raw:
        raise RobotDescriptionError(source, f"missing key {key!r}")
    value = raw[key]
    if kind is float and isinstance(value, int) and not isinstance(value, bool):
        value = float(value)
    if not isinstance(value, kind):
        raise RobotDescriptionError(source, f"key {key!r} must be a {kind.__name__}, got {value!r}")
    return value


def _positive(raw: dict[str, Any], key: str, source: Path) -> float:
    value = float(_require(raw, key, float, source))
    if not math.isfinite(value) or value <= 0.0:
        raise RobotDescriptionError(source, f"key {key!r} must be a positive number, got {value!r}")
    return value


def _parse_file(raw: dict[str, Any], key: str, source: Path) -> Path:
    path = resolve_path(_require(raw, key, str, source), source.parent)
    if not path.is_file():
        raise RobotDescriptionError(source, f"{key} file {path} does not exist")
    return path


def _parse_joints(raw: dict[str, Any], source: Path) -> tuple[LegJoint, ...]:
    entries = _require(raw, "joints", list, source)
    if len(entries) != NUM_LEG_JOINTS:
        raise JointCountError(source, len(entries), "entries in [[joints]]")
    joints = []
    for index, entry in enumerate(entries):
        axis = _require(entry, "axis", str, source)
        if axis not in JOINT_AXES:
            raise UnknownChoiceError("joint axis", axis, JOINT_AXES)
        side = SIDES[index // 6]
        joints.append(
            LegJoint(
                name=_require(entry, "name", str, source),
                module=_require(entry, "module", str, source),
                axis=axis,
                side=side,
            )
        )
    for attribute in ("name", "module"):
        values = [getattr(joint, attribute) for joint in joints]
        if len(set(values)) != len(values):
            raise RobotDescriptionError(source, f"joint {attribute}s must be unique")
    return tuple(joints)


def _parse_soles(raw: dict[str, Any], source: Path) -> dict[str, SoleFrame]:
    sole = _require(raw, "sole", dict, source)
    soles = {}
    for side in SIDES:
        entry = _require(sole, side, dict, source)
        translation = entry.get("translation", [0.0, 0.0, 0.0])
        if len(translation) != 3:
            raise RobotDescriptionError(source, f"sole.{side}.translation must have 3 numbers")
        soles[side] = SoleFrame(
            frame=_require(entry, "frame", str, source),
            parent=entry.get("parent"),
            translation=tuple(float(x) for x in translation),  # type: ignore[arg-type]
        )
    return soles


def _parse(raw: dict[str, Any], source: Path) -> RobotDescription:
    sole = _require(raw, "sole", dict, source)
    srdf = _parse_file(raw, "srdf", source) if "srdf" in raw else None
    overrides = {str(k): float(v) for k, v in raw.get("posture_overrides", {}).items()}
    return RobotDescription(
        name=_require(raw, "name", str, source),
        source=source,
        urdf=_parse_file(raw, "urdf", source),
        srdf=srdf,
        reference_posture=str(raw.get("reference_posture", "")),
        posture_overrides=overrides,
        joints=_parse_joints(raw, source),
        soles=_parse_soles(raw, source),
        sole_length=_positive(sole, "length", source),
        sole_width=_positive(sole, "width", source),
        friction=_positive(raw, "friction", source),
        trunk_frame=_require(raw, "trunk_frame", str, source),
        description=str(raw.get("description", "")),
    )
