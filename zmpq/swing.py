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
    times = np.asarray(times, dtype=float)
    count = len(times)
    return _swing_samples(
        np.tile(start.position, (count, 1)),
        np.tile(landing.position - start.position, (count, 1)),
        np.full(count, start.yaw),
        np.full(count, math.remainder(landing.yaw - start.yaw, 2.0 * math.pi)),
        times,
        np.full(count, duration),
        _check_apex(apex_height, apex_time),
    )


def _check_apex(apex_height: float, apex_time: float) -> tuple[float, float]:
    height = positive("apex_height", apex_height)
    if not (math.isfinite(apex_time) and 0.0 < apex_time < 1.0):
        raise InvalidParameterError("apex_time", apex_time, "in (0, 1) (a fraction of the swing)")
    return height, float(apex_time)


def _swing_samples(
    start: NDArray,
    delta: NDArray,
    start_yaw: NDArray,
    turn: NDArray,
    times: NDArray,
    durations: NDArray,
    apex: tuple[float, float],
) -> FootTrajectory:
    """Swing samples, one row per tick: each row has its own start, step and duration."""
    tau = times / durations
    s, ds, dds = minimum_jerk(tau)
    position = start + s[:, None] * delta
    velocity = (ds / durations)[:, None] * delta
    acceleration = (dds / durations**2)[:, None] * delta
    height, rate, curvature = _height(tau, durations, *apex)
    position[:, 2] += height
    velocity[:, 2] += rate
    acceleration[:, 2] += curvature
    return FootTrajectory(
        position, velocity, acceleration, start_yaw + s * turn, ds / durations * turn
    )


def _height(
    tau: NDArray, duration: NDArray, apex_height: float, apex_time: float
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
    which it swings (see :func:`swing_foot`); a swing lasts its phase's
    ticks, so the foot lands on the first tick of the next phase.
    """
    apex = _check_apex(apex_height, apex_time)
    ticks = plan.phase_ticks(dt)
    return {side: _side_trajectory(plan, side, ticks, dt, apex) for side in ("left", "right")}


def _side_trajectory(
    plan: FootstepPlan, side: str, ticks: NDArray, dt: float, apex: tuple[float, float]
) -> FootTrajectory:
    counts = np.diff(ticks)
    lifts = [phase.foot(side) for phase in plan.phases]
    position = np.repeat([step.position for step in lifts], counts, axis=0)
    yaw = np.repeat([step.yaw for step in lifts], counts)
    still = FootTrajectory(
        position, np.zeros_like(position), np.zeros_like(position), yaw, np.zeros_like(yaw)
    )
    swings = [i for i, phase in enumerate(plan.phases) if phase.swing_side == side]
    if not swings:
        return still
    lengths = counts[swings]
    where = np.concatenate([np.arange(ticks[i], ticks[i + 1]) for i in swings])
    landings = [plan.phases[i].landing or lifts[i] for i in swings]
    starts = [lifts[i] for i in swings]
    swing = _swing_samples(
        np.repeat([a.position for a in starts], lengths, axis=0),
        np.repeat(
            [b.position - a.position for a, b in zip(starts, landings, strict=True)],
            lengths,
            axis=0,
        ),
        np.repeat([a.yaw for a in starts], lengths),
        np.repeat(
            [
                math.remainder(b.yaw - a.yaw, 2.0 * math.pi)
                for a, b in zip(starts, landings, strict=True)
            ],
            lengths,
        ),
        (where - np.repeat(ticks[swings], lengths)) * dt,
        np.repeat(lengths * dt, lengths),
        apex,
    )
    for name in ("position", "velocity", "acceleration", "yaw", "yaw_rate"):
        getattr(still, name)[where] = getattr(swing, name)
    return still
