"""MuJoCo plant: the same biped simulated by an engine zmpq did not write.

The model is generated from the robot TOML through :func:`zmpq.plants.mjcf.
build_mjcf` (reduced 12-joint model with a free joint, locked upper body
merged, sole boxes of the TOML size, torque motors with the URDF limits, a
floor). Contacts are MuJoCo's soft contacts between the sole boxes and the
floor: the plant decides by itself which soles touch the ground, the walk's
planned contacts are ignored.

Measured quantities come from MuJoCo's contact forces (``mj_contactForce``):
each contact point's force, expressed in the world, is summed per sole into a
wrench about the world origin, and the measured ZMP is the CoP of their sum.
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np
from numpy.typing import NDArray

from zmpq.biped import Biped
from zmpq.description import SIDES
from zmpq.exceptions import InvalidParameterError
from zmpq.plants.disturbances import Payload, Push
from zmpq.plants.mjcf import (
    MjcfSettings,
    build_mjcf,
    q_from_qpos,
    qpos_from_q,
    qvel_from_v,
    v_from_qvel,
)
from zmpq.plants.plant import Fall, Plant
from zmpq.validation import vector


class MujocoPlant(Plant):
    """A biped simulated by MuJoCo with soft sole-floor contacts.

    Args:
        biped: Robot to simulate (its model is not changed).
        q: Initial configuration (default: the reference posture).
        v: Initial velocity (default: zero).
        pushes: Forces on the trunk over time.
        payload: Mass welded to the trunk, unknown to the controller.
        settings: MuJoCo model options (time step, contact softness, floor).
        min_trunk_height: Trunk height below which the robot has fallen, in m
            (default: half its initial height).
        max_sole_tilt: Tilt of a loaded sole above which the foot is rolling
            over an edge (the CoP reached the sole boundary), in rad.
    """

    def __init__(
        self,
        biped: Biped,
        q: NDArray | None = None,
        v: NDArray | None = None,
        pushes: Sequence[Push] = (),
        payload: Payload | None = None,
        settings: MjcfSettings | None = None,
        min_trunk_height: float | None = None,
        max_sole_tilt: float = 0.05,
    ) -> None:
        super().__init__()
        self.biped = biped
        self.settings = settings or MjcfSettings()
        self.model = mujoco.MjModel.from_xml_string(build_mjcf(biped, self.settings, payload))
        self.data = mujoco.MjData(self.model)
        self.pushes = tuple(pushes)
        self.max_sole_tilt = max_sole_tilt
        trunk_frame = biped.model.frames[biped.model.getFrameId(biped.description.trunk_frame)]
        self._trunk_body = int(self.model.body(biped.model.names[trunk_frame.parentJoint]).id)
        self._trunk_offset = trunk_frame.placement
        self._sole_geoms = {int(self.model.geom(f"{side}_sole").id): side for side in SIDES}
        self._sole_sites = {side: int(self.model.site(f"{side}_sole").id) for side in SIDES}
        q0 = biped.reference_configuration() if q is None else vector("q", q, biped.nq)
        v0 = np.zeros(biped.nv) if v is None else vector("v", v, biped.nv)
        self.data.qpos[:] = qpos_from_q(q0)
        self.data.qvel[:] = qvel_from_v(q0, v0)
        mujoco.mj_forward(self.model, self.data)
        self._min_trunk_height = (
            0.5 * self._trunk_height() if min_trunk_height is None else min_trunk_height
        )
        self._wrenches = self._sole_wrenches()

    @property
    def time(self) -> float:
        """Simulated time, in s."""
        return float(self.data.time)

    @property
    def q(self) -> NDArray:
        """Configuration ``(19,)`` in Pinocchio's convention."""
        return q_from_qpos(self.data.qpos)

    @property
    def v(self) -> NDArray:
        """Velocity ``(18,)`` in Pinocchio's convention."""
        return v_from_qvel(self.q, self.data.qvel)

    @property
    def mass(self) -> float:
        """Plant mass (with payload), in kg."""
        return float(self.model.body_mass.sum())

    @property
    def contacts(self) -> tuple[str, ...]:
        """Soles that carry a normal force."""
        return tuple(side for side in SIDES if side in self._wrenches)

    def set_planned_contacts(self, sides: tuple[str, ...]) -> None:
        """Ignored: MuJoCo's contacts open and close by themselves."""

    def step(self, torques: NDArray, dt: float) -> None:
        """Advance by ``dt`` (s), a whole number of MuJoCo time steps, under ``torques``."""
        substeps = round(dt / self.model.opt.timestep)
        if substeps < 1 or abs(substeps * self.model.opt.timestep - dt) > 1e-9:
            raise InvalidParameterError(
                "dt", dt, f"a multiple of the MuJoCo time step {self.model.opt.timestep} s"
            )
        self.data.ctrl[:] = vector("torques", torques, self.model.nu)
        for _ in range(substeps):
            self._apply_pushes()
            mujoco.mj_step(self.model, self.data)
        mujoco.mj_forward(self.model, self.data)
        self._wrenches = self._sole_wrenches()
        if self._fall is None:
            self._fall = self._detect_fall()

    def _trunk_height(self) -> float:
        rotation = self.data.xmat[self._trunk_body].reshape(3, 3)
        position = self.data.xpos[self._trunk_body] + rotation @ self._trunk_offset.translation
        return float(position[2])

    def _apply_pushes(self) -> None:
        self.data.xfrc_applied[self._trunk_body] = 0.0
        for push in self.pushes:
            if not push.active(float(self.data.time)):
                continue
            rotation = self.data.xmat[self._trunk_body].reshape(3, 3)
            point_in_body = self._trunk_offset.act(np.asarray(push.point_in_trunk, dtype=float))
            point = self.data.xpos[self._trunk_body] + rotation @ point_in_body  # [m] world
            force = push.force_in_world  # [N]
            lever = point - self.data.xipos[self._trunk_body]  # about the body CoM
            self.data.xfrc_applied[self._trunk_body, :3] += force
            self.data.xfrc_applied[self._trunk_body, 3:] += np.cross(lever, force)

    def _sole_wrenches(self) -> dict[str, NDArray]:
        wrenches: dict[str, NDArray] = {}
        local = np.zeros(6)
        for index in range(self.data.ncon):
            contact = self.data.contact[index]
            side = self._sole_geoms.get(
                int(contact.geom1), self._sole_geoms.get(int(contact.geom2))
            )
            if side is None:
                continue
            mujoco.mj_contactForce(self.model, self.data, index, local)
            frame = contact.frame.reshape(3, 3)  # rows: normal, tangents (world)
            force = frame.T @ local[:3]  # [N] on geom2 from geom1
            if int(contact.geom1) in self._sole_geoms:
                force = -force  # make it the force of the floor on the sole
            wrench = np.concatenate([force, np.cross(contact.pos, force)])
            wrenches[side] = wrenches.get(side, np.zeros(6)) + wrench
        return {side: w for side, w in wrenches.items() if w[2] > 0.0}

    def _detect_fall(self) -> Fall | None:
        for side in self.contacts:
            rotation = self.data.site_xmat[self._sole_sites[side]].reshape(3, 3)
            tilt = float(np.arccos(np.clip(rotation[2, 2], -1.0, 1.0)))
            if tilt > self.max_sole_tilt:
                return Fall(self.time, f"{side} sole rolls over an edge (CoP on the sole boundary)")
        if self._trunk_height() < self._min_trunk_height:
            return Fall(self.time, "trunk below its minimum height")
        return None
