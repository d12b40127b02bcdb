r"""Balance bounds of the linear inverted pendulum.

A robot standing with its CoM at height :math:`z_c` above the ground, pushed
by an impulse :math:`I` (in N s), starts moving at :math:`\dot x_0 = I / m`.
The ankle strategy can stop it without stepping only if its capture point
:math:`x + \dot x / \omega` stays in the support polygon, so

.. math::

    I \le m \, \omega \, d, \qquad \omega = \sqrt{g / z_c},

where :math:`d` is the distance from the CoM ground projection to the
polygon edge in the push direction.
"""

from __future__ import annotations

import math

from numpy.typing import ArrayLike

from zmpq.biped import Biped
from zmpq.zmp import GRAVITY


def ankle_impulse_bound(
    biped: Biped, direction: ArrayLike, contacts: tuple[str, ...] = ("left", "right")
) -> float:
    """Largest push impulse the ankle strategy can absorb at the reference posture.

    Args:
        biped: The robot, standing at its reference configuration.
        direction: Horizontal push direction ``[x, y]`` (any length).
        contacts: Soles on the ground.

    Returns:
        :math:`m \\omega d`, in N s.
    """
    q = biped.reference_configuration()
    com_in_world = biped.com(q)
    polygon = biped.support_polygon(q, contacts)
    distance = polygon.exit_distance(com_in_world[:2], direction)  # [m]
    omega = math.sqrt(GRAVITY / com_in_world[2])  # [1/s]
    return biped.mass * omega * distance
