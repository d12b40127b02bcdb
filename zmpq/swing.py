r"""Swing-foot trajectories: lift-off, apex, touch-down.

During a single-support phase of duration :math:`T` the swing sole moves
from its footstep to its landing footstep. With :math:`\tau = t / T` and the
minimum-jerk profile

.. math::

    s(\tau) = 10\tau^3 - 15\tau^4 + 6\tau^5,

whose velocity and acceleration vanish at :math:`\tau = 0` and
:math:`\tau = 1`, the horizontal position and the yaw follow
:math:`(1 - s)\,\mathrm{start} + s\,\mathrm{landing}`, and the height rises
to the apex :math:`h` at :math:`\tau_a` and comes back down:

.. math::

    z(\tau) = \begin{cases}
        h\, s(\tau / \tau_a) & \tau \le \tau_a \\
        h\, \bigl(1 - s\bigl(\tfrac{\tau - \tau_a}{1 - \tau_a}\bigr)\bigr) & \tau > \tau_a
    \end{cases}

so the foot has zero velocity and acceleration at lift-off, apex and
touch-down, and its highest point is exactly :math:`h` above the ground.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from zmpq.exceptions import InvalidParameterError
from zmpq.footsteps import Footstep, FootstepPlan
from zmpq.validation import positive
from zmpq.walk_plan import FootTrajectory

DEFAULT_APEX_HEIGHT = 0.05
"""Swing-foot apex height above the ground, in m."""


def minimum_jerk(tau: NDArray) -> tuple[NDArray, NDArray, NDArray]:
    """Minimum-jerk profile ``s``, ``ds/dtau`` and ``d2s/dtau2`` on ``[0, 1]``."""
    tau = np.clip(tau, 0.0, 1.0)
    value = tau**3 * (10.0 - 15.0 * tau + 6.0 * tau**2)
    rate = 30.0 * tau**2 * (1.0 - tau) ** 2
    curvature = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau)
    return value, rate, curvature


def swing_foot(
    start: Footstep,
    landing: Footstep,
    duration: float,
    times: NDArray,
    apex_height: float = DEFAULT_APEX_HEIGHT,
    apex_time: float = 0.5,
) -> FootTrajectory:
    """The swing sole from ``start`` to ``landing``, sampled at ``times``.

    Args:
        start: Footstep the foot lifts off from.
        landing: Footstep it lands on.
        duration: Single-support duration, in s.
        times: ``(n,)`` sample times from lift-off, in s, within ``[0, duration]``.
        apex_height: Height of the highest point above the ground, in m.
        apex_time: When the apex is reached, as a fraction of ``duration``.

    Raises:
        InvalidParameterError: Non-positive duration or apex height, apex
            time outside ``(0, 1)``.
    """
    duration = positive("duration", duration)
    apex_height = positive("apex_height", apex_height)
    if not (math.isfinite(apex_time) and 0.0 < apex_time < 1.0):
        raise InvalidParameterError("apex_time", apex_time, "in (0, 1) (a fraction of the swing)")
    tau = np.asarray(times, dtype=float) / duration
    s, ds, dds = minimum_jerk(tau)
    delta = landing.position - start.position
    position = start.position + s[:, None] * delta
    velocity = (ds / duration)[:, None] * delta
    acceleration = (dds / duration**2)[:, None] * delta
    height, rate, curvature = _height(tau, duration, apex_height, apex_time)
    position[:, 2] += height
    velocity[:, 2] += rate
    acceleration[:, 2] += curvature
    turn = math.remainder(landing.yaw - start.yaw, 2.0 * math.pi)
    return FootTrajectory(
        position, velocity, acceleration, start.yaw + s * turn, ds / duration * turn
    )


def _height(
    tau: NDArray, duration: float, apex_height: float, apex_time: float
) -> tuple[NDArray, NDArray, NDArray]:
    rising = tau <= apex_time
    up = minimum_jerk(tau / apex_time)
    down = minimum_jerk((tau - apex_time) / (1.0 - apex_time))
    rise_time, fall_time = apex_time * duration, (1.0 - apex_time) * duration
    height = apex_height * np.where(rising, up[0], 1.0 - down[0])
    rate = apex_height * np.where(rising, up[1] / rise_time, -down[1] / fall_time)
    curvature = apex_height * np.where(rising, up[2] / rise_time**2, -down[2] / fall_time**2)
    return height, rate, curvature


def foot_trajectories(
    plan: FootstepPlan,
    dt: float,
    apex_height: float = DEFAULT_APEX_HEIGHT,
    apex_time: float = 0.5,
) -> dict[str, FootTrajectory]:
    """Both feet over a whole footstep plan, sampled at ``dt`` (s).

    A foot stays on its footstep except during the single-support phases in
    which it swings (see :func:`swing_foot`).
    """
    ticks = plan.phase_ticks(dt)
    return {
        side: _concatenate(
            [
                _phase_foot(plan, index, side, ticks, dt, apex_height, apex_time)
                for index in range(len(plan.phases))
            ]
        )
        for side in ("left", "right")
    }


def _phase_foot(
    plan: FootstepPlan,
    index: int,
    side: str,
    ticks: NDArray,
    dt: float,
    apex_height: float,
    apex_time: float,
) -> FootTrajectory:
    phase = plan.phases[index]
    count = int(ticks[index + 1] - ticks[index])
    footstep = phase.foot(side)
    if phase.swing_side != side or phase.landing is None:
        return FootTrajectory.still(footstep.position, footstep.yaw, count)
    times = np.arange(count) * dt
    return swing_foot(footstep, phase.landing, count * dt, times, apex_height, apex_time)


def _concatenate(parts: list[FootTrajectory]) -> FootTrajectory:
    return FootTrajectory(
        position=np.concatenate([p.position for p in parts]),
        velocity=np.concatenate([p.velocity for p in parts]),
        acceleration=np.concatenate([p.acceleration for p in parts]),
        yaw=np.concatenate([p.yaw for p in parts]),
        yaw_rate=np.concatenate([p.yaw_rate for p in parts]),
    )
