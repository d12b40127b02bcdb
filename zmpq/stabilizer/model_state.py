"""Whole-body quantities of the controller's model, computed once per tick."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from zmpq.biped import Biped
from zmpq.description import SIDES
from zmpq.stabilizer.settings import StabilizerSettings

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
CORNER_SIGNS = ((1, 1), (-1, 1), (-1, -1), (1, -1))
"""Sole corners as signs of (x, y), counter-clockwise from front-left."""


class ModelState:
    """Dynamics, Jacobians and drifts of the controller's model at ``(q, v)``.

    :meth:`update` runs Pinocchio's ``computeAllTerms`` (mass matrix,
    nonlinear effects, joint Jacobians, CoM Jacobian) and one forward pass at
    zero acceleration whose accelerations are the drifts
    :math:`\\dot{J}\\dot{q}` of every frame and of the CoM. Tasks and the QP
    read their inputs here, so the model is evaluated once per control tick.
    Frame Jacobians are in the ``LOCAL_WORLD_ALIGNED`` frame (origin at the
    frame, axes of the world).

    The model is a copy of ``biped.model`` with one extra frame at each of
    the four sole corners, inset by ``cop_inset`` (in m) from the sole edges:
    the points where the QP applies its contact forces.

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
        trunk_rotation: Trunk-to-world rotation ``(3, 3)``.
        trunk_jacobian: Angular rows ``(3, nv)`` of the trunk frame Jacobian.
        trunk_drift: Trunk angular acceleration at zero joint acceleration, in rad/s^2.
        trunk_velocity: Trunk angular velocity in the world, in rad/s.
    """

    def __init__(self, biped: Biped, cop_inset: float = StabilizerSettings.cop_inset) -> None:
        self.biped = biped
        self.model = pin.Model(biped.model)
        self._corner_ids = {
            side: _add_corner_frames(self.model, biped, side, cop_inset) for side in SIDES
        }
        self.data = self.model.createData()
        half_l, half_w = 0.5 * biped.sole_length - cop_inset, 0.5 * biped.sole_width - cop_inset
        self._corner_offsets = np.array(
            [[sx * half_l, sy * half_w, 0.0] for sx, sy in CORNER_SIGNS]
        )  # [m] in the sole frame
        self.nv = int(self.model.nv)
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
        pin.computeAllTerms(model, data, q, v)
        self.mass_matrix = data.M  # upper triangle only: mirror it
        self.mass_matrix[self._lower] = self.mass_matrix.T[self._lower]
        self.nonlinear_effects = data.nle
        self.com_in_world = data.com[0].copy()
        self.com_velocity = data.vcom[0].copy()
        self.com_jacobian = data.Jcom
        pin.centerOfMass(model, data, q, v, self._zero)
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
        for side in stance:
            corners = self._corner_ids[side]
            self.corner_jacobians[side] = np.vstack(
                [pin.getFrameJacobian(model, data, corner, LWA)[:3] for corner in corners]
            )
            rotation, origin = self.sole_rotations[side], self.sole_positions[side]
            self.corner_positions[side] = self._corner_offsets @ rotation.T + origin
        self.trunk_rotation = data.oMf[self._trunk_id].rotation
        self.trunk_jacobian = pin.getFrameJacobian(model, data, self._trunk_id, LWA)[3:]
        self.trunk_drift = pin.getFrameAcceleration(model, data, self._trunk_id, LWA).angular
        self.trunk_velocity = pin.getFrameVelocity(model, data, self._trunk_id, LWA).angular


def _add_corner_frames(model: pin.Model, biped: Biped, side: str, inset: float) -> list[int]:
    """Add the four inset corner frames of a sole to ``model``; return their ids."""
    sole_id = biped.sole_frame_ids[side]
    sole = model.frames[sole_id]
    half_l, half_w = 0.5 * biped.sole_length - inset, 0.5 * biped.sole_width - inset
    ids = []
    for k, (sx, sy) in enumerate(CORNER_SIGNS):
        offset = pin.SE3(np.eye(3), np.array([sx * half_l, sy * half_w, 0.0]))
        frame = pin.Frame(
            f"{side}_sole_corner_{k}",
            sole.parentJoint,
            sole_id,
            sole.placement * offset,
            pin.FrameType.OP_FRAME,
        )
        ids.append(int(model.addFrame(frame)))
    return ids
