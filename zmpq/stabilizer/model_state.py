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


class ModelState:
    """Dynamics, Jacobians and drifts of the controller's model at ``(q, v)``.

    :meth:`update` runs Pinocchio's CRBA (mass matrix), the nonlinear
    effects, and one forward pass at zero acceleration whose accelerations
    are the drifts :math:`\\dot{J}\\dot{q}` of every frame and of the CoM,
    then the joint and CoM Jacobians from that pass. Tasks and the QP
    read their inputs here, so the model is evaluated once per control tick.
    Frame Jacobians are in the ``LOCAL_WORLD_ALIGNED`` frame (origin at the
    frame, axes of the world).

    The four corners of each stance sole, inset by ``cop_inset`` (in m) from
    the sole edges, are the points where the QP applies its contact forces;
    their Jacobians follow from the sole Jacobian.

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
        sole_placements: ``transform_sole_to_world`` per side.
        sole_rotations: Sole-to-world rotation ``(3, 3)`` per side.
        sole_positions: Sole origin in the world ``(3,)`` per side, in m.
        sole_jacobians: ``(6, nv)`` per side.
        sole_drifts: Classical sole acceleration at zero joint acceleration ``(6,)``.
        sole_velocities: Sole spatial velocity ``(6,)`` in m/s and rad/s.
        soles: The sole quantities stacked in the order of
            :data:`~zmpq.description.SIDES` (the per-side entries above are
            views of it).
        corner_jacobians: Stacked linear Jacobians ``(12, nv)`` of the four
            corners of each stance sole (world axes).
        corner_positions: Corner positions ``(4, 3)`` of each stance sole, in m.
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
        indices = tuple(int(i) for i in biped.joint_v_indices)
        self.leg_velocity_indices = (indices[:6], indices[6:])
        self.joint_q_index = compact_index(list(biped.joint_q_indices))
        self.joint_v_index = compact_index(list(biped.joint_v_indices))
        self._zero = np.zeros(self.nv)
        self._trunk_id = int(self.model.getFrameId(biped.description.trunk_frame))
        self._sole_frames = [(side, biped.sole_frame_ids[side]) for side in SIDES]
        self.torque_limits = self.model.effortLimit[6:].copy()
        self.joint_lower_limits = self.model.lowerPositionLimit[biped.joint_q_indices].copy()
        self.joint_upper_limits = self.model.upperPositionLimit[biped.joint_q_indices].copy()
        self.soles = SoleStack.zeros(self.nv)
        self.sole_placements: dict[str, pin.SE3] = {}
        self.sole_rotations = _views(self.soles.rotations)
        self.sole_positions = _views(self.soles.positions)
        self.sole_jacobians = _views(self.soles.jacobians)
        self.sole_drifts = _views(self.soles.drifts)
        self.sole_velocities = _views(self.soles.velocities)
        self.corner_jacobians: dict[str, NDArray] = {}
        self.corner_positions: dict[str, NDArray] = {}
        self.update(biped.reference_configuration(), np.zeros(self.nv), ("left", "right"))

    def update(self, q: NDArray, v: NDArray, stance: tuple[str, ...]) -> None:
        """Evaluate the model at configuration ``q`` and velocity ``v``.

        Args:
            q: Configuration ``(nq,)``.
            v: Velocity ``(nv,)``.
            stance: Sides in contact, e.g. ``("left", "right")``.
        """
        model, data = self.model, self.data
        self.q, self.v, self.stance = q, v, stance
        pin.crba(model, data, q)
        self.mass_matrix = data.M
        symmetrize(self.mass_matrix)  # CRBA fills the upper triangle only
        self.nonlinear_effects = pin.nonLinearEffects(model, data, q, v)
        pin.forwardKinematics(model, data, q, v, self._zero)  # accelerations are the drifts
        pin.computeJointJacobians(model, data)
        self.com_jacobian = pin.jacobianCenterOfMass(model, data, False)
        self.com_in_world = pin.centerOfMass(model, data, pin.KinematicLevel.ACCELERATION, False)
        self.com_velocity = data.vcom[0].copy()
        self.com_drift = data.acom[0].copy()
        self._update_soles()
        self._update_corners(stance)
        self.trunk_rotation = pin.updateFramePlacement(model, data, self._trunk_id).rotation
        self.trunk_jacobian = pin.getFrameJacobian(model, data, self._trunk_id, LWA)[3:]
        self.trunk_drift = pin.getFrameAcceleration(model, data, self._trunk_id, LWA).angular
        self.trunk_velocity = pin.getFrameVelocity(model, data, self._trunk_id, LWA).angular

    def _update_soles(self) -> None:
        model, data, soles = self.model, self.data, self.soles
        for i, (side, frame_id) in enumerate(self._sole_frames):
            placement = pin.updateFramePlacement(model, data, frame_id)
            self.sole_placements[side] = placement
            soles.rotations[i] = placement.rotation
            soles.positions[i] = placement.translation
            soles.jacobians[i] = pin.getFrameJacobian(model, data, frame_id, LWA)
            soles.drifts[i] = pin.getFrameClassicalAcceleration(model, data, frame_id, LWA).vector
            soles.velocities[i] = pin.getFrameVelocity(model, data, frame_id, LWA).vector

    def _update_corners(self, stance: tuple[str, ...]) -> None:
        self.contact_jacobian, self.contact_corners = corner_terms(
            stance_indices(stance),
            self.soles.rotations,
            self.soles.positions,
            self.soles.jacobians,
            self._corner_offsets,
        )
        for i, side in enumerate(stance):
            self.corner_jacobians[side] = self.contact_jacobian[12 * i : 12 * i + 12]
            self.corner_positions[side] = self.contact_corners[4 * i : 4 * i + 4]


@dataclass(frozen=True)
class SoleStack:
    """Per-sole quantities stacked in the order of :data:`~zmpq.description.SIDES`.

    Attributes:
        rotations: Sole-to-world rotations ``(2, 3, 3)``.
        positions: Sole origins in the world ``(2, 3)``, in m.
        jacobians: ``LOCAL_WORLD_ALIGNED`` Jacobians ``(2, 6, nv)``.
        drifts: Classical accelerations at zero joint acceleration ``(2, 6)``.
        velocities: Spatial velocities ``(2, 6)``, in m/s and rad/s.
    """

    rotations: NDArray
    positions: NDArray
    jacobians: NDArray
    drifts: NDArray
    velocities: NDArray

    @classmethod
    def zeros(cls, nv: int) -> SoleStack:
        """Zero-filled stacks for a model with ``nv`` velocities."""
        sides = len(SIDES)
        return cls(
            np.zeros((sides, 3, 3)),
            np.zeros((sides, 3)),
            np.zeros((sides, 6, nv)),
            np.zeros((sides, 6)),
            np.zeros((sides, 6)),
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
        stance: Positions of the stance soles in the stacks below.
        rotations: Sole-to-world rotations ``(2, 3, 3)``.
        positions: Sole origins ``(2, 3)``, in m.
        jacobians: Sole Jacobians ``(2, 6, nv)`` (world axes).
        offsets: Corner offsets :math:`o_k` in the sole frame ``(4, 3)``, in m.
    """
    soles, nv = stance.shape[0], jacobians.shape[2]
    contact_jacobian = np.empty((12 * soles, nv))
    corners = np.empty((4 * soles, 3))
    for s in range(soles):
        side = stance[s]
        linear, angular = jacobians[side, :3], jacobians[side, 3:]
        for k in range(4):
            r = rotations[side] @ offsets[k]  # [m] world axes
            corners[4 * s + k] = positions[side] + r
            rows = contact_jacobian[12 * s + 3 * k : 12 * s + 3 * k + 3]
            rows[0] = linear[0] - r[1] * angular[2] + r[2] * angular[1]
            rows[1] = linear[1] - r[2] * angular[0] + r[0] * angular[2]
            rows[2] = linear[2] - r[0] * angular[1] + r[1] * angular[0]
    return contact_jacobian, corners


def compact_index(indices: list[int]) -> Index:
    """``indices`` as a slice if they are contiguous and ascending, else as an array."""
    values = [int(i) for i in indices]
    if values and values == list(range(values[0], values[0] + len(values))):
        return slice(values[0], values[0] + len(values))
    return np.array(values, dtype=int)
