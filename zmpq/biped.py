"""A twelve-leg-joint biped: the Pinocchio model every other layer uses."""

from __future__ import annotations

from pathlib import Path
from typing import Literal

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from zmpq.description import SIDES, RobotDescription, load_description
from zmpq.exceptions import (
    FrameNotFoundError,
    JointCountError,
    RobotDescriptionError,
    UnknownChoiceError,
)
from zmpq.resources import share_dir
from zmpq.support import SupportPolygon
from zmpq.validation import vector
from zmpq.zmp import multibody_zmp

Side = Literal["left", "right"]


class Biped:
    """A free-floating biped with twelve actuated leg joints.

    Every joint of the URDF that is not one of the twelve leg joints is locked
    at the reference posture with ``pinocchio.buildReducedModel`` (their mass
    and inertia stay on the links they are fixed to). The configuration is
    ``q = [base position (m), base quaternion (x, y, z, w), 12 leg angles (rad)]``
    and the velocity ``v = [base linear (m/s), base angular (rad/s), 12 joint
    rates (rad/s)]``, both in Pinocchio's free-flyer conventions (base
    velocity in the base frame).

    Attributes:
        description: The robot description the model was built from.
        model: Reduced Pinocchio model (``nq = 19``, ``nv = 18``).
        data: Pinocchio data for ``model``, used by the methods below.
    """

    def __init__(self, description: RobotDescription) -> None:
        self.description = description
        full_model = _build_full_model(description)
        q_full = _reference_posture(full_model, description)
        self.model = _reduce(full_model, q_full, description)
        self.data = self.model.createData()
        self.sole_frame_ids = {
            side: _ensure_sole_frame(self.model, description, side) for side in SIDES
        }
        _check_leg_sides(self.model, description, self.sole_frame_ids)
        self.data = self.model.createData()
        self._q_reference = self._on_ground(self._reduced_posture(full_model, q_full))
        self.joint_q_indices = np.array(
            [self.model.joints[self.model.getJointId(n)].idx_q for n in self.joint_names]
        )
        self.joint_v_indices = np.array(
            [self.model.joints[self.model.getJointId(n)].idx_v for n in self.joint_names]
        )

    @classmethod
    def load(cls, name_or_path: str | Path = "talos") -> Biped:
        """Load a bundled robot by name (``"talos"``) or a robot TOML file.

        Raises:
            UnknownChoiceError: Unknown name (the message lists known robots).
            RobotDescriptionError: Bad file, missing frame or joint.
            JointCountError: Not exactly twelve actuated leg joints.
        """
        return cls(load_description(name_or_path))

    def __repr__(self) -> str:
        return f"Biped({self.name!r}, nq={self.nq}, nv={self.nv}, mass={self.mass:.2f} kg)"

    @property
    def name(self) -> str:
        """Robot name."""
        return self.description.name

    @property
    def joint_names(self) -> tuple[str, ...]:
        """The twelve leg joint names, in module order."""
        return self.description.joint_names

    @property
    def module_names(self) -> tuple[str, ...]:
        """The twelve module names, in module order."""
        return self.description.module_names

    @property
    def nq(self) -> int:
        """Configuration size (19)."""
        return int(self.model.nq)

    @property
    def nv(self) -> int:
        """Velocity size (18)."""
        return int(self.model.nv)

    @property
    def mass(self) -> float:
        """Total mass, in kg."""
        return float(sum(inertia.mass for inertia in self.model.inertias))

    @property
    def sole_length(self) -> float:
        """Sole rectangle length (forward), in m."""
        return self.description.sole_length

    @property
    def sole_width(self) -> float:
        """Sole rectangle width (lateral), in m."""
        return self.description.sole_width

    @property
    def friction(self) -> float:
        """Coulomb friction coefficient of the soles."""
        return self.description.friction

    def reference_configuration(self) -> NDArray:
        """Reference posture with both soles flat on the ground ``z = 0``.

        The base is placed so that the soles' mean height is zero and the
        point midway between the soles is at the world origin.
        """
        return self._q_reference.copy()

    def com(self, q: ArrayLike) -> NDArray:
        """Centre of mass in the world frame, in m."""
        q = vector("q", q, self.nq)
        return np.array(pin.centerOfMass(self.model, self.data, q))

    def sole_placement(self, q: ArrayLike, side: Side) -> pin.SE3:
        """Placement of a sole frame in the world (``transform_sole_to_world``)."""
        if side not in SIDES:
            raise UnknownChoiceError("side", side, SIDES)
        q = vector("q", q, self.nq)
        frame_id = self.sole_frame_ids[side]
        return pin.SE3(pin.updateFramePlacement(self.model, self._kinematics(q), frame_id))

    def foot_placements(self, q: ArrayLike) -> dict[str, pin.SE3]:
        """Placements of both soles in the world, keyed ``"left"``, ``"right"``."""
        q = vector("q", q, self.nq)
        self._kinematics(q)
        return {
            side: pin.SE3(pin.updateFramePlacement(self.model, self.data, frame_id))
            for side, frame_id in self.sole_frame_ids.items()
        }

    def support_polygon(self, q: ArrayLike, contacts: tuple[str, ...] = SIDES) -> SupportPolygon:
        """Support polygon of the soles in ``contacts`` at configuration ``q``."""
        for side in contacts:
            if side not in SIDES:
                raise UnknownChoiceError("contact side", side, SIDES)
        placements = self.foot_placements(q)
        return SupportPolygon.from_soles(
            [placements[side] for side in contacts], self.sole_length, self.sole_width
        )

    def zmp(self, q: ArrayLike, v: ArrayLike, a: ArrayLike, ground_height: float = 0.0) -> NDArray:
        """Multibody ZMP on the plane ``z = ground_height`` (see :mod:`zmpq.zmp`).

        Args:
            q: Configuration, shape ``(19,)``.
            v: Velocity, shape ``(18,)``.
            a: Acceleration, shape ``(18,)``.
            ground_height: Height of the ground plane, in m.

        Returns:
            ``[x, y]`` of the ZMP, in m.
        """
        return multibody_zmp(self.model, self.data, q, v, a, ground_height)

    def random_configuration(self, rng: np.random.Generator, spread: float = 0.3) -> NDArray:
        """A random configuration near the reference posture (for tests).

        Args:
            rng: Random generator.
            spread: Half-range of the joint perturbation, in rad, clipped to
                the URDF limits; the base gets a random orientation tilt of
                the same size and a random position offset of 0.1 m.
        """
        q = self.reference_configuration()
        q[:3] += rng.uniform(-0.1, 0.1, 3)
        quaternion = pin.Quaternion(pin.exp3(rng.uniform(-spread, spread, 3)))
        q[3:7] = quaternion.coeffs()
        idx = self.joint_q_indices
        low = self.model.lowerPositionLimit[idx]
        high = self.model.upperPositionLimit[idx]
        q[idx] = np.clip(q[idx] + rng.uniform(-spread, spread, 12), low, high)
        return q

    def visual_geometry(self) -> pin.GeometryModel:
        """Visual meshes of the reduced model, attached to its joints.

        The URDF's ``package://`` mesh URIs are resolved below the installed
        example-robot-data (no environment variable); meshes of locked links
        are moved onto the joint they are now fixed to. Loading takes about
        0.6 s on Talos, so it is done only on request.
        """
        full_model = _build_full_model(self.description)
        q_full = _reference_posture(full_model, self.description)
        try:
            geometry = pin.buildGeomFromUrdf(
                full_model,
                str(self.description.urdf),
                pin.GeometryType.VISUAL,
                package_dirs=[str(share_dir())],
            )
        except (RuntimeError, ValueError) as err:
            raise RobotDescriptionError(
                self.description.urdf, f"cannot load meshes: {err}"
            ) from err
        locked = _locked_joints(full_model, self.description)
        _, reduced = pin.buildReducedModel(full_model, geometry, locked, q_full)
        return reduced

    def _kinematics(self, q: NDArray) -> pin.Data:
        pin.forwardKinematics(self.model, self.data, q)
        return self.data

    def _reduced_posture(self, full_model: pin.Model, q_full: NDArray) -> NDArray:
        q = pin.neutral(self.model)
        q[:7] = q_full[:7]
        for name in self.joint_names:
            full_idx = full_model.joints[full_model.getJointId(name)].idx_q
            q[self.model.joints[self.model.getJointId(name)].idx_q] = q_full[full_idx]
        return q

    def _on_ground(self, q: NDArray) -> NDArray:
        q = q.copy()
        placements = self.foot_placements(q)
        middle = 0.5 * (placements["left"].translation + placements["right"].translation)
        q[:3] -= middle
        return q


def _build_full_model(description: RobotDescription) -> pin.Model:
    try:
        return pin.buildModelFromUrdf(str(description.urdf), pin.JointModelFreeFlyer())
    except (RuntimeError, ValueError) as err:
        raise RobotDescriptionError(description.urdf, f"Pinocchio cannot load it: {err}") from err


def _reference_posture(model: pin.Model, description: RobotDescription) -> NDArray:
    q = pin.neutral(model)
    if description.srdf is not None and description.reference_posture:
        try:
            pin.loadReferenceConfigurations(model, str(description.srdf), False)
        except (RuntimeError, ValueError) as err:
            raise RobotDescriptionError(description.srdf, f"cannot read SRDF: {err}") from err
        postures = model.referenceConfigurations
        if description.reference_posture not in postures:
            raise UnknownChoiceError(
                "reference posture",
                description.reference_posture,
                [item.key() for item in postures],
            )
        q = np.array(postures[description.reference_posture])
    for name, angle in description.posture_overrides.items():
        if not model.existJointName(name):
            raise FrameNotFoundError(description.source, name, kind="joint")
        q[model.joints[model.getJointId(name)].idx_q] = angle
    return q


def _reduce(model: pin.Model, q_full: NDArray, description: RobotDescription) -> pin.Model:
    reduced = pin.buildReducedModel(model, _locked_joints(model, description), q_full)
    if reduced.nv != 18:
        raise JointCountError(description.source, reduced.nv - 6, "degrees of freedom left")
    return reduced


def _locked_joints(model: pin.Model, description: RobotDescription) -> list[int]:
    """Ids of the joints to lock: all but the root and the twelve leg joints."""
    leg_ids = []
    for name in description.joint_names:
        if not model.existJointName(name):
            raise FrameNotFoundError(description.source, name, kind="joint")
        joint_id = model.getJointId(name)
        if model.joints[joint_id].nv != 1:
            raise JointCountError(
                description.source,
                len(description.joints),
                f"joint {name!r} has {model.joints[joint_id].nv} degrees of freedom, not 1",
            )
        leg_ids.append(joint_id)
    if len(set(leg_ids)) != len(leg_ids):
        raise JointCountError(description.source, len(set(leg_ids)), "repeated joints")
    return [j for j in range(2, model.njoints) if j not in leg_ids]


def _check_leg_sides(
    model: pin.Model, description: RobotDescription, sole_frame_ids: dict[str, int]
) -> None:
    """Each joint listed for a leg moves that sole and not the other (the QP splits by it)."""
    moves = {
        side: set(model.supports[model.frames[frame_id].parentJoint])
        for side, frame_id in sole_frame_ids.items()
    }
    for joint in description.joints:
        joint_id = model.getJointId(joint.name)
        other = SIDES[1 - SIDES.index(joint.side)]
        if joint_id not in moves[joint.side] or joint_id in moves[other]:
            raise RobotDescriptionError(
                description.source,
                f"joint {joint.name!r} is listed for the {joint.side} leg (module order: six "
                f"left-leg joints, then six right) but does not move the {joint.side} sole "
                "alone",
            )


def _ensure_sole_frame(model: pin.Model, description: RobotDescription, side: str) -> int:
    sole = description.soles[side]
    if sole.parent is not None and not model.existFrame(sole.frame):
        if not model.existFrame(sole.parent):
            raise FrameNotFoundError(description.source, sole.parent)
        parent = model.frames[model.getFrameId(sole.parent)]
        placement = parent.placement * pin.SE3(np.eye(3), np.array(sole.translation))
        frame = pin.Frame(
            sole.frame,
            parent.parentJoint,
            model.getFrameId(sole.parent),
            placement,
            pin.FrameType.OP_FRAME,
        )
        model.addFrame(frame)
    if not model.existFrame(sole.frame):
        raise FrameNotFoundError(description.source, sole.frame)
    return int(model.getFrameId(sole.frame))
