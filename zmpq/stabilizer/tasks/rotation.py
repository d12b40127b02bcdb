"""Small rotation helpers shared by the orientation tasks."""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray


@lru_cache(maxsize=64)
def yaw_rotation(yaw: float) -> NDArray:
    """Rotation about the world vertical by ``yaw`` (rad); read-only, cached (yaws repeat)."""
    c, s = math.cos(yaw), math.sin(yaw)
    rotation = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    rotation.flags.writeable = False
    return rotation


def rotation_error_in_world(target: NDArray, rotation: NDArray) -> NDArray:
    r"""Rotation vector :math:`\log(R^* R^\top)` from ``rotation`` to ``target``, rad.

    Both rotations map their frame to the world; the error is in world axes.
    """
    return np.asarray(pin.log3(target.dot(rotation.T)))
