r"""Changing environments for the joint modules: payload shift, floor tilt, periodic pushes.

Each scenario describes the plant before and from its ``change_episode`` on;
the controller's model never knows about the change.

* ``"payload-shift"``: a payload fixed to the trunk appears (or moves): by
  default none before, 10 kg at 5 cm in front of the trunk after.
* ``"floor-tilt"``: the floor tilts by ``tilt_deg`` about the lateral axis,
  front edge up. The analytic plant has a flat floor at ``z = 0``, so the
  tilt is modelled by tilting its gravity vector in the floor frame:

  .. math:: g_{floor} = g\,(-\sin\beta,\; 0,\; -\cos\beta),

  which is exact for a robot whose contacts all lie on the floor (the world
  frame of the plant is the floor frame; the measured ZMP is in it).
* ``"periodic-pushes"``: a forward force ``push_force`` on the trunk for
  ``push_duration`` every ``push_period`` seconds of each episode.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from zmpq.biped import Biped
from zmpq.exceptions import InvalidParameterError, UnknownChoiceError
from zmpq.plants.disturbances import Payload, Push
from zmpq.plants.pinocchio_plant import PinocchioPlant
from zmpq.validation import finite, positive
from zmpq.zmp import GRAVITY

SCENARIOS = ("payload-shift", "floor-tilt", "periodic-pushes")
"""Names of the changing environments."""

DEFAULT_PAYLOAD = Payload(10.0, (0.05, 0.0, 0.0))
"""The payload that appears in ``payload-shift``: 10 kg, 5 cm in front of the trunk."""


@dataclass(frozen=True)
class Scenario:
    """A standing environment that changes once, at a known episode.

    Attributes:
        name: One of :data:`SCENARIOS`.
        change_episode: First episode (from 0) of the changed environment.
        payload_before: Payload before the change (``payload-shift``), or ``None``.
        payload_after: Payload from the change on (``payload-shift``).
        tilt_deg: Floor tilt after the change (``floor-tilt``), in degrees;
            positive raises the front.
        push_force: Forward push force after the change, in N.
        push_duration: Length of each push, in s.
        push_period: Time between push starts, in s.
    """

    name: str
    change_episode: int
    payload_before: Payload | None = None
    payload_after: Payload = DEFAULT_PAYLOAD
    tilt_deg: float = 1.0
    push_force: float = 40.0
    push_duration: float = 0.5
    push_period: float = 1.0

    def __post_init__(self) -> None:
        if self.name not in SCENARIOS:
            raise UnknownChoiceError("scenario", self.name, SCENARIOS)
        if isinstance(self.change_episode, bool) or not isinstance(self.change_episode, int):
            raise InvalidParameterError("change_episode", self.change_episode, "an integer >= 0")
        if self.change_episode < 0:
            raise InvalidParameterError("change_episode", self.change_episode, "an integer >= 0")
        finite("tilt_deg", self.tilt_deg)
        finite("push_force", self.push_force)
        positive("push_duration", self.push_duration)
        positive("push_period", self.push_period)

    @classmethod
    def named(cls, name: str, episodes: int) -> Scenario:
        """Scenario ``name`` with its change at episode ``episodes // 2``.

        Raises:
            UnknownChoiceError: ``name`` is not in :data:`SCENARIOS`.
            InvalidParameterError: ``episodes`` < 2.
        """
        if isinstance(episodes, bool) or not isinstance(episodes, int) or episodes < 2:
            raise InvalidParameterError("episodes", episodes, "an integer >= 2")
        return cls(name, episodes // 2)

    def changed(self, episode: int) -> bool:
        """Whether ``episode`` runs in the changed environment."""
        return episode >= self.change_episode

    def plant(self, biped: Biped, episode: int, duration: float) -> PinocchioPlant:
        """A fresh plant standing at the reference posture, environment of ``episode``.

        Args:
            biped: Robot.
            episode: Episode index (from 0).
            duration: Episode length, in s (the span of the periodic pushes).
        """
        changed = self.changed(episode)
        payload = self.payload_before
        pushes: tuple[Push, ...] = ()
        if changed and self.name == "payload-shift":
            payload = self.payload_after
        if changed and self.name == "periodic-pushes":
            pushes = self.pushes(duration)
        plant = PinocchioPlant(biped, pushes=pushes, payload=payload)
        if changed and self.name == "floor-tilt":
            tilt_gravity(plant, self.tilt_deg)
        return plant

    def pushes(self, duration: float) -> tuple[Push, ...]:
        """The forward pushes of one episode of ``duration`` s."""
        starts = np.arange(self.push_period / 2, duration, self.push_period)
        return tuple(
            Push(self.push_force, "x", float(start), self.push_duration) for start in starts
        )


def tilt_gravity(plant: PinocchioPlant, tilt_deg: float) -> None:
    """Model a floor tilted by ``tilt_deg`` (front up) by tilting the plant's gravity."""
    beta = math.radians(tilt_deg)
    plant.model.gravity = pin.Motion(
        np.array([-GRAVITY * math.sin(beta), 0.0, -GRAVITY * math.cos(beta)]), np.zeros(3)
    )
