"""Rotation helpers of the orientation tasks, compiled (they run every tick).

A task's target is a handful of 3-vector operations; run one by one from
NumPy each costs about half a microsecond of dispatch, so the orientation
tasks compute theirs in one compiled call built from these helpers.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

SMALL_ANGLE = 1e-4
"""Below this angle (rad) the rotation vector uses its series expansion."""


@njit(cache=True)
def yaw_rotation(yaw: float) -> NDArray:
    """Rotation about the world vertical by ``yaw`` (rad), ``(3, 3)``."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


@njit(cache=True)
def rotation_vector(rotation: NDArray) -> NDArray:
    r"""The rotation vector :math:`\theta a = \log(R)`, :math:`\theta \in [0, \pi]`, in rad.

    From :math:`R - R^\top = 2 \sin\theta\, [a]_\times` away from 0 and
    :math:`\pi`; by the series :math:`\theta / (2 \sin\theta) \approx (1 +
    \theta^2 / 6) / 2` near 0; from the diagonal, :math:`R_{ii} = \cos\theta +
    (1 - \cos\theta) a_i^2`, near :math:`\pi`, where :math:`\sin\theta`
    vanishes.
    """
    cosine = min(1.0, max(-1.0, 0.5 * (rotation[0, 0] + rotation[1, 1] + rotation[2, 2] - 1.0)))
    skew = np.array(
        [
            rotation[2, 1] - rotation[1, 2],
            rotation[0, 2] - rotation[2, 0],
            rotation[1, 0] - rotation[0, 1],
        ]
    )
    # atan2 keeps the angle accurate at both ends, where acos(cosine) is not
    angle = math.atan2(0.5 * math.sqrt(skew @ skew), cosine)
    if angle < SMALL_ANGLE:
        return 0.5 * (1.0 + angle * angle / 6.0) * skew
    if angle < math.pi - SMALL_ANGLE:
        return (0.5 * angle / math.sin(angle)) * skew
    axis = np.empty(3)
    for i in range(3):
        axis[i] = math.sqrt(max(0.0, (rotation[i, i] - cosine) / (1.0 - cosine)))
    k = int(np.argmax(axis))
    for j in range(3):  # the off-diagonal sums fix the signs relative to axis k
        if j != k:
            axis[j] = (rotation[k, j] + rotation[j, k]) / (2.0 * (1.0 - cosine) * axis[k])
    if axis @ skew < 0.0:  # the sign of sin(theta) a, while it still has one
        axis = -axis
    return angle * axis


@njit(cache=True)
def yaw_error(yaw: float, rotation: NDArray) -> NDArray:
    r"""Rotation vector :math:`\log(R_z(\psi) R^\top)` from ``rotation`` to yaw ``yaw``, rad.

    ``rotation`` maps its frame to the world; the error is in world axes.
    """
    target, relative = yaw_rotation(yaw), np.empty((3, 3))
    for i in range(3):  # R_z R^T, written out: rotation.T is not contiguous
        for j in range(3):
            relative[i, j] = (
                target[i, 0] * rotation[j, 0]
                + target[i, 1] * rotation[j, 1]
                + target[i, 2] * rotation[j, 2]
            )
    return rotation_vector(relative)
