"""Whole-body quantities of the controller's model, computed once per tick."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from zmpq.biped import Biped
from zmpq.stabilizer.settings import StabilizerSettings

Index = slice | NDArray
"""Rows or columns of an array: a slice where they are contiguous (cheaper)."""

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
CORNER_SIGNS = ((1, 1), (-1, 1), (-1, -1), (1, -1))
"""Sole corners as signs of (x, y), counter-clockwise from front-left."""
NEGATIVE_SKEW = np.array(
    [
        [0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0],
        [0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    ]
)
"""Linear map ``r @ NEGATIVE_SKEW`` = the row-major entries of :math:`-[r]_\\times`."""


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
        half_l, half_w = 0.5 * biped.sole_length - cop_inset, 0.5 * biped.sole_width - cop_inset
        self._corner_offsets = np.array(
            [[sx * half_l, sy * half_w, 0.0] for sx, sy in CORNER_SIGNS]
        )  # [m] in the sole frame
        self._corner_maps: dict[tuple[str, ...], NDArray] = {}
        self.nv = int(self.model.nv)
        indices = tuple(int(i) for i in biped.joint_v_indices)
        self.leg_velocity_indices = (indices[:6], indices[6:])
        self.joint_q_index = compact_index(list(biped.joint_q_indices))
        self.joint_v_index = compact_index(list(biped.joint_v_indices))
        self.mass = biped.mass
        self.stance: tuple[str, ...] = ("left", "right")
        self.q = biped.reference_configuration()
        self.v = np.zeros(self.nv)
        self._zero = np.zeros(self.nv)
        self._lower = np.tril_indices(self.nv, -1)
        self._trunk_id = int(self.model.getFrameId(biped.description.trunk_frame))
        self.torque_limits = self.model.effortLimit[6:].copy()
        self.joint_lower_limits = self.model.lowerPositionLimit[biped.joint_q_indices].copy()
        self.joint_upper_limits = self.model.upperPositionLimit[biped.joint_q_indices].copy()
        self.sole_placements: dict[str, pin.SE3] = {}
        self.sole_rotations: dict[str, NDArray] = {}
        self.sole_positions: dict[str, NDArray] = {}
        self.sole_jacobians: dict[str, NDArray] = {}
        self.sole_drifts: dict[str, NDArray] = {}
        self.sole_velocities: dict[str, NDArray] = {}
        self.corner_jacobians: dict[str, NDArray] = {}
        self.corner_positions: dict[str, NDArray] = {}
        self.update(self.q, self.v, self.stance)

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
        self.mass_matrix = data.M  # upper triangle only: mirror it
        self.mass_matrix[self._lower] = self.mass_matrix.T[self._lower]
        self.nonlinear_effects = pin.nonLinearEffects(model, data, q, v)
        pin.forwardKinematics(model, data, q, v, self._zero)  # accelerations are the drifts
        pin.computeJointJacobians(model, data)
        self.com_jacobian = pin.jacobianCenterOfMass(model, data, False)
        pin.centerOfMass(model, data, pin.KinematicLevel.ACCELERATION, False)
        self.com_in_world = data.com[0].copy()
        self.com_velocity = data.vcom[0].copy()
        self.com_drift = data.acom[0].copy()
        pin.updateFramePlacements(model, data)
        for side, frame_id in self.biped.sole_frame_ids.items():
            placement = data.oMf[frame_id]
            self.sole_placements[side] = placement
            self.sole_rotations[side] = placement.rotation
            self.sole_positions[side] = placement.translation
            self.sole_jacobians[side] = pin.getFrameJacobian(model, data, frame_id, LWA)
            self.sole_drifts[side] = pin.getFrameClassicalAcceleration(
                model, data, frame_id, LWA
            ).vector
            self.sole_velocities[side] = pin.getFrameVelocity(model, data, frame_id, LWA).vector
        self._update_corners(stance)
        self.trunk_rotation = data.oMf[self._trunk_id].rotation
        self.trunk_jacobian = pin.getFrameJacobian(model, data, self._trunk_id, LWA)[3:]
        self.trunk_drift = pin.getFrameAcceleration(model, data, self._trunk_id, LWA).angular
        self.trunk_velocity = pin.getFrameVelocity(model, data, self._trunk_id, LWA).angular

    def _update_corners(self, stance: tuple[str, ...]) -> None:
        r"""Corner positions and Jacobians of the stance soles from the soles' own.

        A corner at :math:`p_k = p_s + r_k` moves with :math:`\dot p_k = \dot
        p_s + \omega_s \times r_k = [I, -[r_k]_\times] \nu_s`, so its Jacobian
        is that map times the sole Jacobian.
        """
        if stance not in self._corner_maps:
            self._corner_maps[stance] = _corner_map_template(len(stance))
        corner_map = self._corner_maps[stance]
        offsets = np.empty((4 * len(stance), 3))  # r_k [m], world axes
        for i, side in enumerate(stance):
            offsets[4 * i : 4 * i + 4] = self._corner_offsets.dot(self.sole_rotations[side].T)
        corner_map.reshape(-1, 3, 6)[:, :, 3:] = offsets.dot(NEGATIVE_SKEW).reshape(-1, 3, 3)
        self.contact_jacobian = np.empty((12 * len(stance), self.nv))
        self.contact_corners = offsets
        for i, side in enumerate(stance):
            rows, corners = slice(12 * i, 12 * i + 12), slice(4 * i, 4 * i + 4)
            self.contact_jacobian[rows] = corner_map[rows].dot(self.sole_jacobians[side])
            offsets[corners] += self.sole_positions[side]
            self.corner_jacobians[side] = self.contact_jacobian[rows]
            self.corner_positions[side] = offsets[corners]


def _corner_map_template(soles: int) -> NDArray:
    """Corner maps ``[I, -[r]x]``, ``(12 * soles, 6)``, with the identity blocks filled in."""
    corner_map = np.zeros((12 * soles, 6))
    corner_map[:, :3] = np.tile(np.eye(3), (4 * soles, 1))
    return corner_map


def compact_index(indices: list[int]) -> Index:
    """``indices`` as a slice if they are contiguous and ascending, else as an array."""
    values = [int(i) for i in indices]
    if values and values == list(range(values[0], values[0] + len(values))):
        return slice(values[0], values[0] + len(values))
    return np.array(values, dtype=int)
