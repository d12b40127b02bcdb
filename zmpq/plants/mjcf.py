"""Generate a MuJoCo model (MJCF) of a biped from its Pinocchio model.

The MJCF is written from the reduced model of :class:`zmpq.biped.Biped`, never
from hand-edited files: one MuJoCo body per Pinocchio joint (a free joint for
the base, hinges for the twelve leg joints), each carrying the merged inertia
of every link locked onto it; a box collision geom under each sole, of the
TOML's sole length and width; a motor per leg joint limited to the URDF
effort; a site at each sole frame; and a floor plane.

Coordinates: MuJoCo's ``qpos`` has the base quaternion as ``(w, x, y, z)``
while Pinocchio's ``q`` has ``(x, y, z, w)``; MuJoCo's free-joint ``qvel``
has the base linear velocity in the world frame while Pinocchio's ``v`` has
it in the base frame. :func:`qpos_from_q`, :func:`qvel_from_v` and their
inverses convert.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from zmpq.biped import Biped
from zmpq.description import SIDES
from zmpq.exceptions import RobotDescriptionError
from zmpq.plants.disturbances import Payload
from zmpq.validation import in_range, positive

MESH_SUFFIXES = (".stl", ".obj")
"""Mesh formats MuJoCo reads; other visual meshes (e.g. COLLADA) are skipped."""

HINGE_AXES = {"JointModelRX": "1 0 0", "JointModelRY": "0 1 0", "JointModelRZ": "0 0 1"}


@dataclass(frozen=True)
class MjcfSettings:
    """Options of the generated MuJoCo model.

    Attributes:
        timestep: Simulation time step, in s.
        sole_thickness: Height of the sole collision boxes, in m.
        contact_time_constant: MuJoCo ``solref`` time constant of the sole
            contacts, in s (stiffer when smaller; at least two time steps).
        contact_damping_ratio: MuJoCo ``solref`` damping ratio.
        floor_pitch: Floor inclination about the world y axis, in rad.
        floor_roll: Floor inclination about the world x axis, in rad.
        joint_damping: Viscous damping of the leg joints, in N m s/rad.
        armature: Rotor inertia added to each leg joint, in kg m^2.
        visual_meshes: Add the URDF's visual meshes (STL and OBJ files,
            ``package://`` URIs resolved) as massless, non-colliding geoms,
            for viewers; the physics does not change.
    """

    timestep: float = 0.001
    sole_thickness: float = 0.02
    contact_time_constant: float = 0.005
    contact_damping_ratio: float = 1.0
    floor_pitch: float = 0.0
    floor_roll: float = 0.0
    joint_damping: float = 0.0
    armature: float = 0.0
    visual_meshes: bool = False

    def __post_init__(self) -> None:
        positive("timestep", self.timestep)
        positive("sole_thickness", self.sole_thickness)
        positive("contact_damping_ratio", self.contact_damping_ratio)
        if self.contact_time_constant < 2 * self.timestep:
            raise RobotDescriptionError(
                "MjcfSettings",
                f"contact_time_constant {self.contact_time_constant} s must be at least "
                f"twice the timestep {self.timestep} s",
            )
        in_range("floor_pitch", self.floor_pitch, -0.5, 0.5)
        in_range("floor_roll", self.floor_roll, -0.5, 0.5)
        in_range("joint_damping", self.joint_damping, 0.0, 1e3)
        in_range("armature", self.armature, 0.0, 10.0)


def _numbers(values: NDArray | list[float]) -> str:
    return " ".join(f"{float(x):.12g}" for x in values)


def _quaternion_wxyz(rotation: NDArray) -> NDArray:
    coeffs = pin.Quaternion(rotation).coeffs()  # x, y, z, w
    return np.array([coeffs[3], coeffs[0], coeffs[1], coeffs[2]])


def _inertial(parent: ElementTree.Element, inertia: pin.Inertia) -> None:
    matrix = inertia.inertia  # [kg m^2] about the CoM, joint-frame axes
    full = [matrix[0, 0], matrix[1, 1], matrix[2, 2], matrix[0, 1], matrix[0, 2], matrix[1, 2]]
    ElementTree.SubElement(
        parent,
        "inertial",
        pos=_numbers(inertia.lever),
        mass=f"{inertia.mass:.12g}",
        fullinertia=_numbers(full),
    )


def _sole_elements(
    bodies: dict[int, ElementTree.Element], biped: Biped, settings: MjcfSettings
) -> None:
    model = biped.model
    half_thickness = 0.5 * settings.sole_thickness  # [m]
    solref = f"{settings.contact_time_constant:.6g} {settings.contact_damping_ratio:.6g}"
    for side in SIDES:
        frame = model.frames[biped.sole_frame_ids[side]]
        body = bodies[frame.parentJoint]
        placement = frame.placement  # sole frame in the joint frame
        box_centre = placement.act(np.array([0.0, 0.0, half_thickness]))  # bottom face on the sole
        ElementTree.SubElement(
            body,
            "geom",
            name=f"{side}_sole",
            type="box",
            size=_numbers([0.5 * biped.sole_length, 0.5 * biped.sole_width, half_thickness]),
            pos=_numbers(box_centre),
            quat=_numbers(_quaternion_wxyz(placement.rotation)),
            friction=f"{biped.friction:.6g} 0.005 0.0001",
            solref=solref,
            condim="3",
            rgba="0.3 0.3 0.8 1",
        )
        ElementTree.SubElement(
            body,
            "site",
            name=f"{side}_sole",
            pos=_numbers(placement.translation),
            quat=_numbers(_quaternion_wxyz(placement.rotation)),
            size="0.01",
        )


def build_mjcf(
    biped: Biped, settings: MjcfSettings | None = None, payload: Payload | None = None
) -> str:
    """MJCF text of a biped standing on a floor.

    Args:
        biped: The robot.
        settings: Model options; defaults to :class:`MjcfSettings`.
        payload: A mass welded to the trunk (a solid sphere), or ``None``.

    Returns:
        The MJCF XML as a string.

    Raises:
        RobotDescriptionError: A leg joint that is not a revolute joint about
            a frame axis.
    """
    settings = settings or MjcfSettings()
    model = biped.model
    root = ElementTree.Element("mujoco", model=biped.name)
    ElementTree.SubElement(root, "compiler", angle="radian", autolimits="true")
    ElementTree.SubElement(
        root, "option", timestep=f"{settings.timestep:.6g}", integrator="implicitfast"
    )
    world = ElementTree.SubElement(root, "worldbody")
    floor_rotation = pin.utils.rotate("y", settings.floor_pitch) @ pin.utils.rotate(
        "x", settings.floor_roll
    )
    ElementTree.SubElement(
        world,
        "geom",
        name="floor",
        type="plane",
        size="0 0 1",
        quat=_numbers(_quaternion_wxyz(floor_rotation)),
        rgba="0.8 0.8 0.8 1",
    )
    bodies: dict[int, ElementTree.Element] = {0: world}
    actuators = ElementTree.SubElement(root, "actuator")
    for joint_id in range(1, model.njoints):
        placement = model.jointPlacements[joint_id]
        name = model.names[joint_id]
        body = ElementTree.SubElement(
            bodies[model.parents[joint_id]],
            "body",
            name=name,
            pos=_numbers(placement.translation),
            quat=_numbers(_quaternion_wxyz(placement.rotation)),
        )
        bodies[joint_id] = body
        _inertial(body, model.inertias[joint_id])
        if joint_id == 1:
            ElementTree.SubElement(body, "freejoint", name=name)
            continue
        _hinge(body, actuators, biped, joint_id, settings)
    _sole_elements(bodies, biped, settings)
    if payload is not None:
        _payload_body(bodies, biped, payload)
    if settings.visual_meshes:
        _visual_meshes(root, bodies, biped)
    return ElementTree.tostring(root, encoding="unicode")


def _visual_meshes(
    root: ElementTree.Element, bodies: dict[int, ElementTree.Element], biped: Biped
) -> None:
    assets = ElementTree.SubElement(root, "asset")
    for index, geometry in enumerate(biped.visual_geometry().geometryObjects):
        path = Path(geometry.meshPath)
        if path.suffix.lower() not in MESH_SUFFIXES:
            continue
        name = f"visual_{index}"
        ElementTree.SubElement(
            assets, "mesh", name=name, file=str(path), scale=_numbers(geometry.meshScale)
        )
        placement = geometry.placement  # in the frame of its parent joint
        ElementTree.SubElement(
            bodies[geometry.parentJoint],
            "geom",
            name=name,
            type="mesh",
            mesh=name,
            pos=_numbers(placement.translation),
            quat=_numbers(_quaternion_wxyz(placement.rotation)),
            contype="0",
            conaffinity="0",
            group="1",
            mass="0",
        )


def _payload_body(bodies: dict[int, ElementTree.Element], biped: Biped, payload: Payload) -> None:
    frame = biped.model.frames[biped.model.getFrameId(biped.description.trunk_frame)]
    centre = frame.placement.act(np.asarray(payload.offset_in_trunk, dtype=float))
    body = ElementTree.SubElement(
        bodies[frame.parentJoint], "body", name="payload", pos=_numbers(centre)
    )
    _inertial(body, pin.Inertia.FromSphere(payload.mass, payload.radius))


def _hinge(
    body: ElementTree.Element,
    actuators: ElementTree.Element,
    biped: Biped,
    joint_id: int,
    settings: MjcfSettings,
) -> None:
    model = biped.model
    name = model.names[joint_id]
    kind = model.joints[joint_id].shortname()
    if kind not in HINGE_AXES:
        raise RobotDescriptionError(
            biped.description.source,
            f"joint {name!r} is {kind}; MJCF export supports {sorted(HINGE_AXES)}",
        )
    idx_q, idx_v = model.joints[joint_id].idx_q, model.joints[joint_id].idx_v
    ElementTree.SubElement(
        body,
        "joint",
        name=name,
        type="hinge",
        axis=HINGE_AXES[kind],
        range=_numbers([model.lowerPositionLimit[idx_q], model.upperPositionLimit[idx_q]]),
        damping=f"{settings.joint_damping:.6g}",
        armature=f"{settings.armature:.6g}",
    )
    effort = float(model.effortLimit[idx_v])  # [N m]
    ElementTree.SubElement(
        actuators, "motor", name=name, joint=name, ctrlrange=_numbers([-effort, effort])
    )


def qpos_from_q(q: NDArray) -> NDArray:
    """MuJoCo ``qpos`` from a Pinocchio free-flyer configuration."""
    qpos = np.array(q, dtype=float)
    qpos[3] = q[6]
    qpos[4:7] = q[3:6]
    return qpos


def q_from_qpos(qpos: NDArray) -> NDArray:
    """Pinocchio configuration from a MuJoCo ``qpos`` (same joint order)."""
    q = np.array(qpos, dtype=float)
    q[3:6] = qpos[4:7]
    q[6] = qpos[3]
    return q


def qvel_from_v(q: NDArray, v: NDArray) -> NDArray:
    """MuJoCo ``qvel`` (base linear velocity in world) from Pinocchio ``v``."""
    rotation = pin.Quaternion(q[6], q[3], q[4], q[5]).toRotationMatrix()
    qvel = np.array(v, dtype=float)
    qvel[:3] = rotation @ v[:3]
    return qvel


def v_from_qvel(q: NDArray, qvel: NDArray) -> NDArray:
    """Pinocchio ``v`` (base linear velocity in base frame) from MuJoCo ``qvel``."""
    rotation = pin.Quaternion(q[6], q[3], q[4], q[5]).toRotationMatrix()
    v = np.array(qvel, dtype=float)
    v[:3] = rotation.T @ qvel[:3]
    return v
