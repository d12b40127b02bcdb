r"""Zero-moment point and centre of pressure.

All quantities are in the world frame, SI units; the ground is the horizontal
plane :math:`z = h` (``ground_height``, in m). A wrench is given as a 6-vector
``[f, n]``: force (N) and moment (N m) about the world origin.

For a wrench :math:`(f, n_O)` the point :math:`p` of the plane about which the
horizontal moment vanishes is

.. math::

    p_x = \frac{h f_x - n_{O,y}}{f_z}, \qquad
    p_y = \frac{h f_y + n_{O,x}}{f_z}.

Applied to the sum of the contact wrenches it is the centre of pressure (CoP);
applied to the contact wrench that the motion requires it is the zero-moment
point (ZMP). By Newton-Euler, the contact wrench needed by a multibody system
of mass :math:`m`, CoM :math:`c`, linear momentum rate :math:`\dot{p} = m\ddot
c` and centroidal angular momentum rate :math:`\dot{L}_G` is

.. math::

    f = m(\ddot{c} - g), \qquad n_O = \dot{L}_G + c \times f,

with :math:`g = (0, 0, -9.81)\,\mathrm{m/s^2}`.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from zmpq.exceptions import InvalidInputError
from zmpq.validation import matrix, vector

GRAVITY = 9.81
"""Standard gravity used by zmpq, in m/s^2 (Pinocchio's default)."""

MIN_NORMAL_FORCE = 1e-9
"""Vertical force below which no CoP/ZMP exists, in N."""


def center_of_pressure(wrench: ArrayLike, ground_height: float = 0.0) -> NDArray:
    r"""Point of the plane :math:`z = h` about which a wrench has no horizontal moment.

    Args:
        wrench: ``[fx, fy, fz, nx, ny, nz]``, force in N and moment about the
            world origin in N m.
        ground_height: Height :math:`h` of the ground plane, in m.

    Returns:
        ``[x, y]`` of the point, in m.

    Raises:
        InvalidInputError: Bad shape, NaN, or vertical force :math:`f_z \le 0`
            (no contact can produce such a wrench, so it has no CoP).
    """
    w = vector("wrench", wrench, 6)
    if w[2] <= MIN_NORMAL_FORCE:
        raise InvalidInputError("wrench", wrench, "must have a positive vertical force")
    return _point_of_zero_moment(w, float(ground_height))


def _point_of_zero_moment(w: NDArray, h: float) -> NDArray:
    fx, fy, fz, nx, ny, _ = w
    return np.array([(h * fx - ny) / fz, (h * fy + nx) / fz])


def contact_cop(wrenches: ArrayLike, ground_height: float = 0.0) -> NDArray:
    """Centre of pressure of a set of contact wrenches.

    Args:
        wrenches: Array of shape ``(n, 6)``, one wrench ``[f, n]`` per contact,
            moments about the world origin (see :func:`wrench_about_origin`).
        ground_height: Height of the ground plane, in m.

    Returns:
        ``[x, y]`` of the CoP, in m.
    """
    total = matrix("wrenches", wrenches, 6).sum(axis=0)
    return center_of_pressure(total, ground_height)


def wrench_about_origin(force: ArrayLike, point: ArrayLike) -> NDArray:
    """Wrench ``[f, p x f]`` about the world origin of a force applied at a point.

    Args:
        force: Force in N, world frame.
        point: Application point in m, world frame.
    """
    f = vector("force", force, 3)
    p = vector("point", point, 3)
    return np.concatenate([f, np.cross(p, f)])


def cart_table_zmp(
    com: ArrayLike,
    com_acceleration: ArrayLike,
    ground_height: float = 0.0,
    gravity: float = GRAVITY,
) -> NDArray:
    r"""ZMP of the cart-table (linear inverted pendulum) model.

    .. math::

        p = c_{xy} - \frac{c_z - h}{g}\, \ddot{c}_{xy}

    It equals the multibody ZMP when the CoM height is constant and the
    centroidal angular momentum does not change.

    Args:
        com: CoM position ``[x, y, z]``, in m.
        com_acceleration: CoM acceleration, in m/s^2 (``[ax, ay]`` or with z).
        ground_height: Height of the ground plane, in m.
        gravity: Gravity magnitude, in m/s^2.

    Returns:
        ``[x, y]`` of the ZMP, in m.
    """
    c = vector("com", com, 3)
    acc = np.asarray(com_acceleration, dtype=np.float64)
    if acc.shape not in ((2,), (3,)):
        raise InvalidInputError("com_acceleration", com_acceleration, "must have 2 or 3 entries")
    acc = vector("com_acceleration", acc, acc.shape[0])
    height = c[2] - ground_height  # [m]
    return c[:2] - (height / gravity) * acc[:2]


def multibody_zmp(
    model: pin.Model,
    data: pin.Data,
    q: ArrayLike,
    v: ArrayLike,
    a: ArrayLike,
    ground_height: float = 0.0,
) -> NDArray:
    r"""ZMP of a free-floating multibody system from its centroidal momentum rate.

    Uses Pinocchio's ``computeCentroidalMomentumTimeVariation`` for
    :math:`\dot{h}_G = (m \ddot{c}, \dot{L}_G)` and the CoM :math:`c`, then
    the formula of this module's docstring.

    Args:
        model: Pinocchio model with a free-flyer root joint.
        data: Its data (overwritten).
        q: Configuration, shape ``(nq,)``.
        v: Velocity, shape ``(nv,)``, in m/s and rad/s.
        a: Acceleration, shape ``(nv,)``, in m/s^2 and rad/s^2.
        ground_height: Height of the ground plane, in m.

    Returns:
        ``[x, y]`` of the ZMP, in m.

    Raises:
        InvalidInputError: Bad shapes, NaN, or a motion that needs a pulling
            contact (no ZMP exists then).
    """
    q = vector("q", q, model.nq)
    v = vector("v", v, model.nv)
    a = vector("a", a, model.nv)
    dhg = pin.computeCentroidalMomentumTimeVariation(model, data, q, v, a)
    mass = data.mass[0]  # [kg]
    com = data.com[0]  # [m]
    force = dhg.linear - mass * model.gravity.linear  # [N]
    moment = dhg.angular + np.cross(com, force)  # [N m] about the origin
    if force[2] <= MIN_NORMAL_FORCE:
        raise InvalidInputError("a", a, "needs a non-positive vertical contact force")
    h = float(ground_height)
    fz = force[2]
    return np.array(
        [(h * force[0] - moment[1]) / fz, (h * force[1] + moment[0]) / fz]
    )


def base_wrench_zmp(
    model: pin.Model,
    data: pin.Data,
    q: ArrayLike,
    v: ArrayLike,
    a: ArrayLike,
    ground_height: float = 0.0,
) -> NDArray:
    """ZMP from the base wrench that inverse dynamics (RNEA) asks for.

    The first six entries of ``rnea(q, v, a)`` are the wrench that an external
    agent must apply to the free-flyer base, in the base frame. Expressed in
    the world frame it is the total contact wrench, so its CoP is the ZMP: an
    independent route to :func:`multibody_zmp`, used as a cross-check.

    Returns:
        ``[x, y]`` of the ZMP, in m.
    """
    q = vector("q", q, model.nq)
    v = vector("v", v, model.nv)
    a = vector("a", a, model.nv)
    tau = pin.rnea(model, data, q, v, a)
    wrench = data.oMi[1].act(pin.Force(tau[:6]))
    total = np.concatenate([wrench.linear, wrench.angular])
    if not math.isfinite(total.sum()):
        raise InvalidInputError("q", q, "gives a non-finite base wrench")
    return center_of_pressure(total, ground_height)
