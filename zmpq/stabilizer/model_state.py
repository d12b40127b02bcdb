"""Whole-body quantities of the controller's model, computed once per tick."""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import pinocchio as pin
from numba import njit
from numpy.typing import NDArray

from zmpq.biped import Biped
from zmpq.description import SIDES
from zmpq.stabilizer.settings import StabilizerSettings

Index = slice | NDArray
"""Rows or columns of an array: a slice where they are contiguous (cheaper)."""

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
CORNER_SIGNS = ((1, 1), (-1, 1), (-1, -1), (1, -1))
"""Sole corners as signs of (x, y), counter-clockwise from front-left."""

CORNERS_PER_SOLE = len(CORNER_SIGNS)
"""Points of a stance sole where the QP applies contact forces."""

FORCES_PER_SOLE = 3 * CORNERS_PER_SOLE
"""Contact-force variables of one stance sole: a 3-vector per corner."""


class ModelState:
    """Dynamics, Jacobians and drifts of the controller's model at ``(q, v)``.

    :meth:`update` runs Pinocchio's CRBA in the world convention (mass
    matrix, and on the way the joint Jacobians and the CoM), the nonlinear
    effects, and one forward pass at zero acceleration whose accelerations
    are the drifts :math:`\\dot{J}\\dot{q}` of the frames. The frame
    Jacobians and velocities, the CoM terms and the corner terms then follow
    in one compiled call (:func:`kinematics`). Tasks and the QP read their
    inputs here, so the model is evaluated once per control tick.
    Frame Jacobians are in the ``LOCAL_WORLD_ALIGNED`` frame (origin at the
    frame, axes of the world).

    The four corners of each stance sole, inset by ``cop_inset`` (in m) from
    the sole edges, are the points where the QP applies its contact forces;
    their Jacobians follow from the sole Jacobian.

    The arrays below belong to the state: :meth:`update` overwrites them in
    place (or replaces them), so copy what must outlive the tick. The root
    joint is the biped's free flyer (velocities 0 to 5), and gravity is the
    model's at construction.

    Attributes:
        biped: The controller's robot model.
        stance: Sides whose soles are in contact this tick.
        mass: Model mass, in kg.
        mass_matrix: Joint-space inertia ``(nv, nv)``.
        nonlinear_effects: Coriolis, centrifugal and gravity terms ``(nv,)``.
        com_in_world: CoM, in m.
        com_velocity: CoM velocity, in m/s.
        com_jacobian: ``(3, nv)``.
        com_drift: CoM acceleration at zero joint acceleration, in m/s^2.
        torque_limits: Joint torque bounds ``(12,)`` from the URDF, in N m.
        joint_lower_limits: Lower joint limits ``(12,)`` (module order), in rad.
        joint_upper_limits: Upper joint limits ``(12,)``, in rad.
        sole_rotations: Sole-to-world rotation ``(3, 3)`` per side.
        sole_positions: Sole origin in the world ``(3,)`` per side, in m.
        sole_jacobians: ``(6, nv)`` per side.
        sole_drifts: Classical sole acceleration at zero joint acceleration ``(6,)``.
        sole_velocities: Sole spatial velocity ``(6,)`` in m/s and rad/s.
        frames: The frame quantities stacked: both soles in the order of
            :data:`~zmpq.description.SIDES`, then the trunk.
        soles: The soles' part of ``frames`` (the per-side entries above
            are views of it).
        contact_jacobian: The stance soles' corner Jacobians stacked in
            stance order ``(12 * len(stance), nv)``.
        contact_corners: Their corners stacked ``(4 * len(stance), 3)``, in m.
        leg_velocity_indices: Velocity indices of the left and the right leg
            joints (module order).
        joint_q_index: ``biped.joint_q_indices`` as an :data:`Index`.
        joint_v_index: ``biped.joint_v_indices`` as an :data:`Index`.
        trunk_rotation: Trunk-to-world rotation ``(3, 3)``.
        trunk_jacobian: Angular rows ``(3, nv)`` of the trunk frame Jacobian.
        trunk_drift: Trunk angular acceleration at zero joint acceleration, in rad/s^2.
        trunk_velocity: Trunk angular velocity in the world, in rad/s.
    """

    def __init__(self, biped: Biped, cop_inset: float = StabilizerSettings.cop_inset) -> None:
        self.biped = biped
        self.model = biped.model
        self.data = self.model.createData()
        self.nv = int(self.model.nv)
        self.mass = biped.mass
        half_l, half_w = 0.5 * biped.sole_length - cop_inset, 0.5 * biped.sole_width - cop_inset
        self._corner_offsets = np.array(
            [[sx * half_l, sy * half_w, 0.0] for sx, sy in CORNER_SIGNS]
        )  # [m] in the sole frame
        joints = tuple(zip(biped.description.joints, biped.joint_v_indices, strict=True))
        left, right = (tuple(int(i) for joint, i in joints if joint.side == s) for s in SIDES)
        self.leg_velocity_indices = (left, right)
        self.joint_q_index = compact_index(list(biped.joint_q_indices))
        self.joint_v_index = compact_index(list(biped.joint_v_indices))
        self._zero = np.zeros(self.nv)
        self._gravity = self.model.gravity.linear.copy()  # [m/s^2]
        trunk_id = int(self.model.getFrameId(biped.description.trunk_frame))
        self._frame_ids = [biped.sole_frame_ids[side] for side in SIDES] + [trunk_id]
        self._supports = np.array([self._support_columns(i) for i in self._frame_ids])
        self.torque_limits = self.model.effortLimit[6:].copy()
        self.joint_lower_limits = self.model.lowerPositionLimit[biped.joint_q_indices].copy()
        self.joint_upper_limits = self.model.upperPositionLimit[biped.joint_q_indices].copy()
        self.frames = FrameStack.zeros(self.nv, len(self._frame_ids))
        self.soles = self.frames.first(len(SIDES))
        self.sole_rotations = _views(self.soles.rotations)
        self.sole_positions = _views(self.soles.positions)
        self.sole_jacobians = _views(self.soles.jacobians)
        self.sole_drifts = _views(self.soles.drifts)
        self.sole_velocities = _views(self.soles.velocities)
        trunk = len(SIDES)
        self.trunk_rotation = self.frames.rotations[trunk]
        self.trunk_jacobian = self.frames.jacobians[trunk, 3:]
        self.trunk_drift = self.frames.drifts[trunk, 3:]
        self.trunk_velocity = self.frames.velocities[trunk, 3:]
        self.com_in_world = np.zeros(3)
        self.com_jacobian = np.zeros((3, self.nv))
        self.com_velocity = np.zeros(3)
        self.com_drift = np.zeros(3)
        self.update(biped.reference_configuration(), np.zeros(self.nv), ("left", "right"))

    def _support_columns(self, frame_id: int) -> NDArray:
        """Which velocities move the frame: those of the joints from the root to its parent."""
        columns = np.zeros(self.nv, dtype=np.bool_)
        for joint in self.model.supports[self.model.frames[frame_id].parentJoint]:
            if joint > 0:
                start = self.model.joints[joint].idx_v
                columns[start : start + self.model.joints[joint].nv] = True
        return columns

    def update(self, q: NDArray, v: NDArray, stance: tuple[str, ...]) -> None:
        """Evaluate the model at configuration ``q`` and velocity ``v``.

        Args:
            q: Configuration ``(nq,)``.
            v: Velocity ``(nv,)``.
            stance: Sides in contact, e.g. ``("left", "right")``.
        """
        model, data, frames = self.model, self.data, self.frames
        self.q, self.v, self.stance = q, v, stance
        # world convention: the pass also leaves the joint Jacobians (world axes, about
        # the origin) in data.J and the total composite inertia in data.oYcrb[0]
        pin.crba(model, data, q, pin.Convention.WORLD)
        self.nonlinear_effects = pin.nonLinearEffects(model, data, q, v)
        pin.forwardKinematics(model, data, q, v, self._zero)  # accelerations are the drifts
        for i, frame_id in enumerate(self._frame_ids):
            placement = pin.updateFramePlacement(model, data, frame_id)
            frames.rotations[i] = placement.rotation
            frames.positions[i] = placement.translation
            frames.drifts[i] = pin.getFrameClassicalAcceleration(model, data, frame_id, LWA).vector
        self.mass_matrix = data.M
        composite = data.oYcrb[0]  # the whole robot's inertia, world frame
        self.com_in_world[:] = composite.lever
        self.contact_jacobian, self.contact_corners = kinematics(
            (self.mass_matrix, self.nonlinear_effects, data.oMi[1].rotation, data.J, v),
            (composite.mass, self._gravity),
            (frames.positions, frames.rotations, self._supports, self._corner_offsets),
            stance_indices(stance),
            (frames.jacobians, frames.velocities, self.com_jacobian, self.com_velocity),
            self.com_drift,
        )

    @property
    def corner_jacobians(self) -> dict[str, NDArray]:
        """Corner Jacobians ``(12, nv)`` per stance sole (rows of :attr:`contact_jacobian`)."""
        return {
            side: self.contact_jacobian[FORCES_PER_SOLE * i : FORCES_PER_SOLE * (i + 1)]
            for i, side in enumerate(self.stance)
        }

    @property
    def corner_positions(self) -> dict[str, NDArray]:
        """Corner positions ``(4, 3)`` per stance sole, in m (rows of :attr:`contact_corners`)."""
        return {
            side: self.contact_corners[CORNERS_PER_SOLE * i : CORNERS_PER_SOLE * (i + 1)]
            for i, side in enumerate(self.stance)
        }


@dataclass(frozen=True)
class FrameStack:
    """Per-frame quantities stacked: the soles in the order of
    :data:`~zmpq.description.SIDES`, then (in :attr:`ModelState.frames`) the trunk.

    Attributes:
        rotations: Frame-to-world rotations ``(k, 3, 3)``.
        positions: Frame origins in the world ``(k, 3)``, in m.
        jacobians: ``LOCAL_WORLD_ALIGNED`` Jacobians ``(k, 6, nv)``.
        drifts: Classical accelerations at zero joint acceleration ``(k, 6)``.
        velocities: Spatial velocities ``(k, 6)``, in m/s and rad/s.
    """

    rotations: NDArray
    positions: NDArray
    jacobians: NDArray
    drifts: NDArray
    velocities: NDArray

    @classmethod
    def zeros(cls, nv: int, frames: int = len(SIDES)) -> FrameStack:
        """Zero-filled stacks of ``frames`` frames for a model with ``nv`` velocities."""
        return cls(
            np.zeros((frames, 3, 3)),
            np.zeros((frames, 3)),
            np.zeros((frames, 6, nv)),
            np.zeros((frames, 6)),
            np.zeros((frames, 6)),
        )

    def first(self, count: int) -> FrameStack:
        """The stacks of the first ``count`` frames (views, not copies)."""
        return FrameStack(
            self.rotations[:count],
            self.positions[:count],
            self.jacobians[:count],
            self.drifts[:count],
            self.velocities[:count],
        )


@lru_cache(maxsize=8)
def stance_indices(stance: tuple[str, ...]) -> NDArray:
    """Positions of the ``stance`` sides in :data:`~zmpq.description.SIDES` (read-only, cached)."""
    indices = np.array([SIDES.index(side) for side in stance], dtype=np.int64)
    indices.flags.writeable = False
    return indices


def _views(stack: NDArray) -> dict[str, NDArray]:
    return {side: stack[i] for i, side in enumerate(SIDES)}


@njit(cache=True)
def symmetrize(matrix: NDArray) -> None:
    """Copy the upper triangle of a square ``matrix`` onto its lower one, in place."""
    for i in range(matrix.shape[0]):
        for j in range(i):
            matrix[i, j] = matrix[j, i]


@njit(cache=True)
def corner_terms(
    stance: NDArray, rotations: NDArray, positions: NDArray, jacobians: NDArray, offsets: NDArray
) -> tuple[NDArray, NDArray]:
    r"""Corner Jacobians ``(12 s, nv)`` and positions ``(4 s, 3)`` of the ``s`` stance soles.

    A corner at :math:`p_k = p_s + r_k`, :math:`r_k = R_s o_k`, moves with
    :math:`\dot p_k = \dot p_s + \omega_s \times r_k`, so its linear Jacobian
    is :math:`J_{s,lin} - [r_k]_\times J_{s,ang}`.

    Args:
        stance: Positions of the stance soles in the stacks below (only
            those rows are read).
        rotations: Frame-to-world rotations ``(k, 3, 3)``.
        positions: Frame origins ``(k, 3)``, in m.
        jacobians: Frame Jacobians ``(k, 6, nv)`` (world axes).
        offsets: Corner offsets :math:`o_k` in the sole frame ``(4, 3)``, in m.
    """
    soles, nv = stance.shape[0], jacobians.shape[2]
    contact_jacobian = np.empty((FORCES_PER_SOLE * soles, nv))
    corners = np.empty((CORNERS_PER_SOLE * soles, 3))
    for s in range(soles):
        side = stance[s]
        linear, angular = jacobians[side, :3], jacobians[side, 3:]
        for k in range(CORNERS_PER_SOLE):
            r = rotations[side] @ offsets[k]  # [m] world axes
            corners[CORNERS_PER_SOLE * s + k] = positions[side] + r
            start = FORCES_PER_SOLE * s + 3 * k
            rows = contact_jacobian[start : start + 3]
            rows[0] = linear[0] - r[1] * angular[2] + r[2] * angular[1]
            rows[1] = linear[1] - r[2] * angular[0] + r[0] * angular[2]
            rows[2] = linear[2] - r[0] * angular[1] + r[1] * angular[0]
    return contact_jacobian, corners


@njit(cache=True)
def kinematics(
    dynamics: tuple[NDArray, NDArray, NDArray, NDArray, NDArray],
    body: tuple[float, NDArray],
    frames: tuple[NDArray, NDArray, NDArray, NDArray],
    stance: NDArray,
    out: tuple[NDArray, NDArray, NDArray, NDArray],
    com_drift: NDArray,
) -> tuple[NDArray, NDArray]:
    r"""The tick's kinematic quantities from one CRBA and one forward pass, in one call.

    Symmetrizes the mass matrix in place; writes the frames' Jacobians and
    velocities (:func:`frame_jacobians`) and the CoM Jacobian, velocity and
    drift into ``out`` and ``com_drift``. The CoM terms follow from the base
    rows of the dynamics: the floating base's first three velocities are its
    linear velocity in its own axes :math:`R_b`, so the top rows of
    :math:`M` are the linear momentum :math:`m \dot c = R_b M_{0:3} v` and
    those of :math:`h` its rate at zero acceleration,
    :math:`m (\ddot c - g) = R_b h_{0:3}`.

    Args:
        dynamics: Mass matrix (upper triangle filled), nonlinear effects,
            base-to-world rotation :math:`R_b`, the joints' Jacobians (world
            axes, about the world origin) ``(6, nv)``, velocity ``(nv,)``.
        body: Mass (kg) and gravity ``(3,)`` (m/s^2).
        frames: Frame origins ``(k, 3)`` and rotations ``(k, 3, 3)``, which
            velocities move each frame ``(k, nv)``, corner offsets ``(4, 3)``.
        stance: Positions of the stance soles among the frames.
        out: Frame Jacobians ``(k, 6, nv)`` and velocities ``(k, 6)``, CoM
            Jacobian ``(3, nv)`` and velocity ``(3,)``, written in place.
        com_drift: CoM acceleration at zero joint acceleration ``(3,)``, written.

    Returns:
        The stance soles' corner Jacobians and corners (:func:`corner_terms`).
    """
    mass_matrix, nonlinear_effects, base_rotation, joint_jacobians, v = dynamics
    mass, gravity = body
    origins, rotations, supports, offsets = frames
    jacobians, velocities, com_jacobian, com_velocity = out
    symmetrize(mass_matrix)
    frame_jacobians(joint_jacobians, origins, supports, jacobians)
    for f in range(jacobians.shape[0]):
        velocities[f] = jacobians[f] @ v
    com_jacobian[:] = base_rotation @ np.ascontiguousarray(mass_matrix[:3]) / mass
    com_velocity[:] = com_jacobian @ v
    com_drift[:] = base_rotation @ nonlinear_effects[:3] / mass + gravity
    return corner_terms(stance, rotations, origins, jacobians, offsets)


@njit(cache=True)
def frame_jacobians(
    joint_jacobians: NDArray, origins: NDArray, supports: NDArray, jacobians: NDArray
) -> None:
    r"""``LOCAL_WORLD_ALIGNED`` frame Jacobians from the joints' world Jacobian, in place.

    A column of the world Jacobian is the motion of the world origin
    :math:`(v_O, \omega)`; at a frame origin :math:`p` it is :math:`v_O +
    \omega \times p`. Columns of velocities that do not move the frame
    (``supports[f]`` false) are zero.
    """
    for f in range(origins.shape[0]):
        p = origins[f]
        for j in range(joint_jacobians.shape[1]):
            column = joint_jacobians[:, j]
            if not supports[f, j]:
                jacobians[f, :, j] = 0.0
                continue
            jacobians[f, 0, j] = column[0] + column[4] * p[2] - column[5] * p[1]
            jacobians[f, 1, j] = column[1] + column[5] * p[0] - column[3] * p[2]
            jacobians[f, 2, j] = column[2] + column[3] * p[1] - column[4] * p[0]
            jacobians[f, 3:, j] = column[3:]


def compact_index(indices: list[int]) -> Index:
    """``indices`` as a slice if they are contiguous and ascending, else as an array."""
    values = [int(i) for i in indices]
    if values and values == list(range(values[0], values[0] + len(values))):
        return slice(values[0], values[0] + len(values))
    return np.array(values, dtype=int)
