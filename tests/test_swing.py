"""Swing feet: endpoints on the footsteps, still at both ends, apex at the set height."""

from __future__ import annotations

import numpy as np
import pytest

from zmpq.exceptions import InvalidParameterError
from zmpq.footsteps import Footstep, WalkParameters, plan_footsteps
from zmpq.swing import foot_trajectories, minimum_jerk, swing_foot

START = Footstep("left", np.array([0.0, 0.1, 0.0]), 0.0)
LANDING = Footstep("left", np.array([0.4, 0.15, 0.0]), 0.3)


def test_minimum_jerk_derivatives_match_finite_differences() -> None:
    tau = np.linspace(0.0, 1.0, 2001)
    value, rate, curvature = minimum_jerk(tau)
    np.testing.assert_allclose(np.gradient(value, tau)[1:-1], rate[1:-1], atol=1e-5)
    np.testing.assert_allclose(np.gradient(rate, tau)[1:-1], curvature[1:-1], atol=1e-4)
    assert (value[0], value[-1]) == (0.0, 1.0)


@pytest.mark.parametrize("apex_time", [0.3, 0.5, 0.7])
def test_swing_endpoints_velocities_and_apex(apex_time: float) -> None:
    duration, height = 0.6, 0.07
    times = np.linspace(0.0, duration, 6001)
    foot = swing_foot(START, LANDING, duration, times, height, apex_time)
    np.testing.assert_allclose(foot.position[0], START.position, atol=1e-15)
    np.testing.assert_allclose(foot.position[-1], LANDING.position, atol=1e-15)
    assert foot.yaw[0] == START.yaw
    assert foot.yaw[-1] == pytest.approx(LANDING.yaw)
    for end in (0, -1):
        np.testing.assert_allclose(foot.velocity[end], 0.0, atol=1e-15)
        assert foot.yaw_rate[end] == pytest.approx(0.0, abs=1e-15)
    apex = int(np.argmax(foot.position[:, 2]))
    assert foot.position[apex, 2] == pytest.approx(height, abs=1e-12)
    assert times[apex] == pytest.approx(apex_time * duration, abs=1e-3)


def test_swing_velocity_and_acceleration_are_derivatives() -> None:
    times = np.linspace(0.0, 0.6, 6001)
    foot = swing_foot(START, LANDING, 0.6, times, 0.05, 0.4)
    velocity = np.gradient(foot.position, times, axis=0)
    acceleration = np.gradient(foot.velocity, times, axis=0)
    np.testing.assert_allclose(velocity[1:-1], foot.velocity[1:-1], atol=1e-4)
    np.testing.assert_allclose(acceleration[2:-2], foot.acceleration[2:-2], atol=0.05)
    np.testing.assert_allclose(np.gradient(foot.yaw, times)[1:-1], foot.yaw_rate[1:-1], atol=1e-5)


def test_swing_takes_the_short_way_round() -> None:
    start = Footstep("left", np.zeros(3), 3.0)
    landing = Footstep("left", np.zeros(3), -3.0)
    foot = swing_foot(start, landing, 0.5, np.array([0.5]), 0.05)
    assert foot.yaw[-1] == pytest.approx(3.0 + (2 * np.pi - 6.0))


def test_feet_land_on_the_planned_footsteps() -> None:
    left = Footstep("left", np.array([0.0, 0.09, 0.0]), 0.0)
    right = Footstep("right", np.array([0.0, -0.09, 0.0]), 0.0)
    plan = plan_footsteps(left, right, WalkParameters(steps=5, step_yaw=0.1), 0.2, 0.1)
    dt = 0.005
    feet = foot_trajectories(plan, dt, apex_height=0.06)
    ticks = plan.phase_ticks(dt)
    for index, phase in enumerate(plan.phases):
        landing = phase.landing
        if landing is None:
            continue
        foot = feet[landing.side]
        first, after = ticks[index], ticks[index + 1]
        np.testing.assert_allclose(foot.position[after], landing.position, atol=1e-12)
        np.testing.assert_allclose(foot.velocity[[first, after]], 0.0, atol=1e-12)
        assert foot.position[first:after, 2].max() == pytest.approx(0.06, abs=1e-4)
        stance = feet[phase.contact]
        np.testing.assert_allclose(stance.velocity[first:after], 0.0)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"duration": 0.0}, "`duration` must be a finite number > 0"),
        ({"apex_height": -0.01}, "`apex_height` must be a finite number > 0"),
        ({"apex_time": 1.0}, r"`apex_time` must be in \(0, 1\)"),
    ],
)
def test_invalid_swing_parameters(kwargs: dict[str, float], message: str) -> None:
    arguments = {"duration": 0.6, "apex_height": 0.05, "apex_time": 0.5} | kwargs
    with pytest.raises(InvalidParameterError, match=message):
        swing_foot(START, LANDING, times=np.zeros(1), **arguments)
