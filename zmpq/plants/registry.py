"""Plants by name, so that the command line and scripts can choose one."""

from __future__ import annotations

from collections.abc import Sequence

from zmpq.biped import Biped
from zmpq.exceptions import UnknownChoiceError, ZmpqError
from zmpq.plants.disturbances import Payload, Push
from zmpq.plants.pinocchio_plant import PinocchioPlant
from zmpq.plants.plant import Plant

PLANTS = ("analytic", "mujoco")
"""Plant names: Pinocchio's rigid-contact dynamics, or MuJoCo (``zmpq[mujoco]``)."""


def create_plant(
    name: str, biped: Biped, pushes: Sequence[Push] = (), payload: Payload | None = None
) -> Plant:
    """A plant of the given name, starting at the robot's reference posture.

    Args:
        name: One of :data:`PLANTS`.
        biped: The robot.
        pushes: Pushes on the trunk.
        payload: Mass on the trunk, unknown to the controller.

    Raises:
        UnknownChoiceError: Unknown plant name.
        ZmpqError: MuJoCo asked for but not installed.
    """
    if name == "analytic":
        return PinocchioPlant(biped, pushes=pushes, payload=payload)
    if name == "mujoco":
        try:
            from zmpq.plants.mujoco_plant import MujocoPlant
        except ImportError as err:
            raise ZmpqError(
                "the MuJoCo plant needs the mujoco package: pip install 'zmpq[mujoco]'"
            ) from err
        return MujocoPlant(biped, pushes=pushes, payload=payload)
    raise UnknownChoiceError("plant", name, PLANTS)
