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
    q, v, a = _state(model, q, v, a)
    dhg = pin.computeCentroidalMomentumTimeVariation(model, data, q, v, a)
    mass = data.mass[0]  # [kg]
    cx, cy, cz = data.com[0].tolist()  # [m]
    gx, gy, gz = model.gravity.linear.tolist()  # [m/s^2]
    dpx, dpy, dpz = dhg.linear.tolist()  # [N]
    dlx, dly, _ = dhg.angular.tolist()  # [N m]
    fx, fy, fz = dpx - mass * gx, dpy - mass * gy, dpz - mass * gz  # [N]
    nx = dlx + cy * fz - cz * fy  # [N m] about the world origin
    ny = dly + cz * fx - cx * fz  # [N m]
    if not fz > MIN_NORMAL_FORCE:
        if not math.isfinite(fz):
            _check_finite(q, v, a)
        raise InvalidInputError("a", a, "needs a non-positive vertical contact force")
    h = float(ground_height)
    zmp = np.array([(h * fx - ny) / fz, (h * fy + nx) / fz])
    if not math.isfinite(zmp[0] + zmp[1]):
        _check_finite(q, v, a)
    return zmp


def _state(
    model: pin.Model, q: ArrayLike, v: ArrayLike, a: ArrayLike
) -> tuple[NDArray, NDArray, NDArray]:
    """Check the shapes of (q, v, a); finiteness is checked on the result."""
    arrays = []
    for name, value, size in (("q", q, model.nq), ("v", v, model.nv), ("a", a, model.nv)):
        array = np.asarray(value, dtype=np.float64)
        if array.shape != (size,):
            raise InvalidInputError(name, value, f"must have shape ({size},)")
        arrays.append(array)
    return arrays[0], arrays[1], arrays[2]


def _check_finite(q: NDArray, v: NDArray, a: NDArray) -> None:
    """Raise on the first of (q, v, a) that holds NaN or infinite values."""
    for name, value in (("q", q), ("v", v), ("a", a)):
        vector(name, value, value.shape[0])
