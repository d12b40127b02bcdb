r"""Analytic plant: Pinocchio floating-base dynamics with rigid sole contacts.

Each sole in contact is a 6D rigid constraint
(``pin.RigidConstraintModel(CONTACT_6D)``) anchored flat on the ground ``z = 0``
where it touched down. ``pin.constraintDynamics`` solves

.. math::

    M \ddot q + h = S^\top \tau + \tau_{ext} + J_c^\top \lambda, \qquad
    J_c \ddot q + \dot J_c \dot q = -K_p e - K_d \dot e

(Baumgarte stabilisation of the contact placement error :math:`e`), and the
state is integrated with semi-implicit Euler at ``dt`` (1 kHz by default).
A sole touches down when the walk wants it on the ground and it is within
``touchdown_height`` of it; the impact is plastic (``pin.impulseDynamics``
with zero restitution). A sole lifts off when the walk releases it, unless
it is the last one on the ground.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from zmpq.biped import Biped
from zmpq.plants.disturbances import Payload, Push
from zmpq.plants.plant import Fall, Plant
from zmpq.validation import positive, vector

SIDES = ("left", "right")
LOCAL = pin.ReferenceFrame.LOCAL
LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


class PinocchioPlant(Plant):
    """Rigid-contact biped simulated with Pinocchio's constraint dynamics.

    The plant owns a copy of the robot model; a :class:`Payload` changes that
    copy only, so it stays unknown to a controller using ``biped.model``.

    Args:
        biped: Robot to simulate.
        q: Initial configuration (default: the reference posture, both soles down).
        v: Initial velocity (default: zero).
        pushes: Forces on the trunk over time.
        payload: Mass fixed to the trunk.
        baumgarte_stiffness: Contact position correction, in 1/s^2.
        baumgarte_damping: Contact velocity correction, in 1/s.
        touchdown_height: Sole height below which a wanted contact closes, in m.
        min_trunk_height: Trunk height below which the robot has fallen, in m
            (default: half its initial height).
        cop_tolerance: Distance a sole CoP may exceed its sole edge, in m.
    """

    def __init__(
        self,
        biped: Biped,
        q: NDArray | None = None,
        v: NDArray | None = None,
        pushes: Sequence[Push] = (),
        payload: Payload | None = None,
        baumgarte_stiffness: float = 100.0,
        baumgarte_damping: float = 20.0,
        touchdown_height: float = 0.002,
        min_trunk_height: float | None = None,
        cop_tolerance: float = 1e-4,
    ) -> None:
        super().__init__()
        self.biped = biped
        self.model, self._trunk_id = _plant_model(biped, payload)
        trunk = self.model.frames[self._trunk_id]
        self._trunk_in_joint = (trunk.parentJoint, trunk.placement.translation.copy())
        self.data = self.model.createData()
        self.pushes = tuple(pushes)
        self.gains = (
            positive("baumgarte_stiffness", baumgarte_stiffness),
            positive("baumgarte_damping", baumgarte_damping),
        )
        self.touchdown_height = touchdown_height
        self.cop_tolerance = cop_tolerance
        self._cop_limits = (
            0.5 * biped.sole_length + cop_tolerance,
            0.5 * biped.sole_width + cop_tolerance,
        )
        self._q = biped.reference_configuration() if q is None else vector("q", q, biped.nq).copy()
        self._v = np.zeros(biped.nv) if v is None else vector("v", v, biped.nv).copy()
        self._time = 0.0
        self._tau = np.zeros(biped.nv)
        self._prox = pin.ProximalSettings(1e-12, 1e-12, 0.0, 1)
        self._local: dict[str, NDArray] = {}
        self._min_trunk_height = (
            0.5 * self._trunk_height_at(self._q) if min_trunk_height is None else min_trunk_height
        )
        self._constraints: dict[str, pin.RigidConstraintModel] = {
            side: self._anchor(side)
            for side in SIDES
            if self._sole_height(side) <= touchdown_height
        }
        self._rebuild()

    @property
    def time(self) -> float:
        """Simulated time, in s."""
        return self._time

    @property
    def q(self) -> NDArray:
        """Configuration ``(19,)``."""
        return self._q

    @property
    def v(self) -> NDArray:
        """Velocity ``(18,)``."""
        return self._v

    @property
    def mass(self) -> float:
        """Plant mass (with payload), in kg."""
        return float(sum(inertia.mass for inertia in self.model.inertias))

    @property
    def contacts(self) -> tuple[str, ...]:
        """Soles in contact, in the order ``("left", "right")``."""
        return tuple(side for side in SIDES if side in self._constraints)

    @property
    def anchors(self) -> dict[str, pin.SE3]:
        """Where each sole in contact is held (``transform_sole_to_world``)."""
        return {side: c.joint2_placement for side, c in self._constraints.items()}

    def set_planned_contacts(self, sides: tuple[str, ...]) -> None:
        """Touch down the soles of ``sides`` that reach the ground; lift off the others.

        A sole lifts off only if another sole stays on the ground: when the
        planned touchdown is late, the stance foot keeps carrying the robot
        (the controller, which uses :attr:`contacts`, keeps it as stance).
        """
        landing = [
            side
            for side in sides
            if side not in self._constraints and self._sole_height(side) <= self.touchdown_height
        ]
        for side in landing:
            self._constraints[side] = self._anchor(side)
        leaving = [side for side in self.contacts if side not in sides]
        if leaving and len(leaving) < len(self._constraints):
            for side in leaving:
                del self._constraints[side]
        else:
            leaving = []
        if leaving or landing:
            self._rebuild()
        if landing:
            self._v = pin.impulseDynamics(
                self.model,
                self.data,
                self._q,
                self._v,
                self._models,
                self._datas,
                0.0,
                self._prox,
            ).copy()

    def step(self, torques: NDArray, dt: float) -> None:
        """Advance by ``dt`` (s) under joint ``torques`` (N m) and the active pushes."""
        self._tau[:6] = 0.0
        self._tau[6:] = torques
        self._add_pushes()
        if self._constraints:
            acceleration = pin.constraintDynamics(
                self.model,
                self.data,
                self._q,
                self._v,
                self._tau,
                self._models,
                self._datas,
                self._prox,
            )
        else:
            acceleration = pin.aba(self.model, self.data, self._q, self._v, self._tau)
        self._record_wrenches()
        self._v = self._v + acceleration * dt
        self._q = pin.integrate(self.model, self._q, self._v * dt)
        self._time += dt
        if self._fall is None:
            self._fall = self._detect_fall()

    def _anchor(self, side: str) -> pin.RigidConstraintModel:
        frame = self.model.frames[self.biped.sole_frame_ids[side]]
        placement = self.data.oMf[self.biped.sole_frame_ids[side]]
        rotation = placement.rotation
        yaw = np.arctan2(rotation[1, 0], rotation[0, 0])
        flat = pin.SE3(pin.utils.rpyToMatrix(0.0, 0.0, yaw), placement.translation * [1, 1, 0])
        constraint = pin.RigidConstraintModel(
            pin.ContactType.CONTACT_6D,
            self.model,
            frame.parentJoint,
            frame.placement,
            0,
            flat,
            LOCAL,
        )
        constraint.corrector.Kp[:] = self.gains[0]
        constraint.corrector.Kd[:] = self.gains[1]
        constraint.name = side
        return constraint

    def _rebuild(self) -> None:
        self._models = pin.StdVec_RigidConstraintModel()
        self._datas = pin.StdVec_RigidConstraintData()
        for side in self.contacts:
            self._models.append(self._constraints[side])
            self._datas.append(self._constraints[side].createData())
        # indexing a StdVec copies its element: keep references to the datas
        self._contact_datas = [(side, self._datas[i]) for i, side in enumerate(self.contacts)]
        pin.initConstraintDynamics(self.model, self.data, self._models)

    def _sole_height(self, side: str) -> float:
        pin.framesForwardKinematics(self.model, self.data, self._q)
        return float(self.data.oMf[self.biped.sole_frame_ids[side]].translation[2])

    def _add_pushes(self) -> None:
        active = [push for push in self.pushes if push.active(self._time)]
        if not active:
            return
        pin.computeJointJacobians(self.model, self.data, self._q)
        pin.updateFramePlacements(self.model, self.data)
        jacobian = pin.getFrameJacobian(self.model, self.data, self._trunk_id, LWA)
        rotation = self.data.oMf[self._trunk_id].rotation
        for push in active:
            force = push.force_in_world
            lever = rotation @ np.asarray(push.point_in_trunk, dtype=float)  # [m]
            self._tau += jacobian[:3].T @ force + jacobian[3:].T @ np.cross(lever, force)

    def _record_wrenches(self) -> None:
        self._wrenches = {}
        self._local = {}
        for side, data in self._contact_datas:
            force_in_sole = data.contact_force
            # SE3.act on a force: world axes, moment about the world origin
            self._wrenches[side] = data.oMc1.act(force_in_sole).vector
            self._local[side] = force_in_sole.vector

    def _detect_fall(self) -> Fall | None:
        half_length, half_width = self._cop_limits
        for side, local in self._local.items():
            if local[2] <= 0.0:
                return Fall(self._time, f"negative normal force on the {side} sole")
            cop_x, cop_y = -local[4] / local[2], local[3] / local[2]  # [m] sole frame
            if abs(cop_x) > half_length or abs(cop_y) > half_width:
                return Fall(self._time, f"{side} sole CoP left the sole")
        if self._trunk_height() < self._min_trunk_height:
            return Fall(self._time, "trunk below its minimum height")
        return None

    def _trunk_height_at(self, q: NDArray) -> float:
        pin.framesForwardKinematics(self.model, self.data, q)
        return float(self.data.oMf[self._trunk_id].translation[2])

    def _trunk_height(self) -> float:
        """Trunk height at the start of the last step (from its joint placements), in m."""
        joint, offset = self._trunk_in_joint
        return float(self.data.oMi[joint].act(offset)[2])


def _cross(a: NDArray, b: NDArray) -> NDArray:
    """Cross product of two 3-vectors (faster than ``np.cross`` on tiny arrays)."""
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


def _plant_model(biped: Biped, payload: Payload | None) -> tuple[pin.Model, int]:
    """A copy of the robot model (with the payload, if any) and its trunk frame id."""
    model = pin.Model(biped.model)
    trunk_id = int(model.getFrameId(biped.description.trunk_frame))
    if payload is not None:
        _add_payload(model, trunk_id, payload)
    return model, trunk_id


def _add_payload(model: pin.Model, frame_id: int, payload: Payload) -> None:
    frame = model.frames[frame_id]
    offset = frame.placement.act(np.asarray(payload.offset_in_trunk, dtype=float))
    sphere = pin.Inertia.FromSphere(payload.mass, payload.radius)
    model.inertias[frame.parentJoint] += pin.Inertia(payload.mass, offset, sphere.inertia)
