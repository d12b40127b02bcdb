"""Footstep plans: geometry of straight, sideways, turning and in-place walks."""

from __future__ import annotations

import math

import numpy as np
import pytest

from zmpq.exceptions import InvalidParameterError, UnknownChoiceError
from zmpq.footsteps import (
    Footstep,
    FootstepPlan,
    WalkParameters,
    plan_footsteps,
    polygons_overlap,
    walking_frame,
)

LENGTH, WIDTH = 0.2, 0.1
LEFT = Footstep("left", np.array([0.0, 0.09, 0.0]), 0.0)
RIGHT = Footstep("right", np.array([0.0, -0.09, 0.0]), 0.0)


def _plan(**kwargs: object) -> FootstepPlan:
    return plan_footsteps(LEFT, RIGHT, WalkParameters(**kwargs), LENGTH, WIDTH)  # type: ignore[arg-type]


def test_straight_walk_alternates_and_ends_side_by_side() -> None:
    plan = _plan(steps=5, step_length=0.25)
    sides = [step.side for step in plan.steps]
    assert sides == ["left", "right", "left", "right", "left"]
    xs = [step.position[0] for step in plan.steps]
    np.testing.assert_allclose(xs, [0.25, 0.5, 0.75, 1.0, 1.0])
    np.testing.assert_allclose(plan.final["left"].position, [1.0, 0.09, 0.0])
    np.testing.assert_allclose(plan.final["right"].position, [1.0, -0.09, 0.0])


def test_timeline_covers_the_walk_without_gaps() -> None:
    parameters = WalkParameters(steps=3, single_support_duration=0.5, double_support_duration=0.1)
    plan = plan_footsteps(LEFT, RIGHT, parameters, LENGTH, WIDTH)
    contacts = [phase.contact for phase in plan.phases]
    single = ["right", "left", "right"]
    expected_contacts = ["double", "double", single[0], "double", single[1], "double", single[2]]
    assert contacts == [*expected_contacts, "double", "double"]
    for before, after in zip(plan.phases[:-1], plan.phases[1:], strict=True):
        assert after.start == pytest.approx(before.end)
    expected = parameters.initial_duration + 3 * 0.6 + 0.1 + parameters.final_duration
    assert plan.duration == pytest.approx(expected)
    assert plan.phases[0].standing and plan.phases[-1].standing
    contact = plan.contact(0.005)
    assert len(contact) == round(expected / 0.005)


def test_sideways_walk_keeps_the_width_and_moves_left() -> None:
    plan = _plan(steps=4, step_length=0.0, sideways=0.05)
    assert plan.steps[0].side == "left"
    assert plan.final["left"].position[1] - plan.final["right"].position[1] == pytest.approx(0.18)
    assert plan.final["left"].position[1] == pytest.approx(0.09 + 3 * 0.05)
    np.testing.assert_allclose([s.position[0] for s in plan.steps], 0.0, atol=1e-15)


def test_sideways_right_starts_with_the_right_foot() -> None:
    assert _plan(steps=2, step_length=0.0, sideways=-0.05).steps[0].side == "right"
    assert _plan(steps=2, step_yaw=-0.2).steps[0].side == "right"
    assert _plan(steps=2, first_side="right").steps[0].side == "right"


def test_turning_walk_turns_the_walking_frame() -> None:
    yaw = math.radians(10)
    plan = _plan(steps=7, step_length=0.1, step_yaw=yaw)
    for side in ("left", "right"):
        assert plan.final[side].yaw == pytest.approx(6 * yaw)
    left, right = plan.final["left"].position, plan.final["right"].position
    assert np.linalg.norm(left - right) == pytest.approx(0.18)
    lateral = np.array([-math.sin(6 * yaw), math.cos(6 * yaw), 0.0])
    assert (left - right) @ lateral == pytest.approx(0.18)


def test_walking_in_place_keeps_the_feet() -> None:
    plan = _plan(steps=4, step_length=0.0)
    for step in plan.steps:
        initial = plan.initial[step.side]
        np.testing.assert_allclose(step.position, initial.position)
        assert step.yaw == initial.yaw


def test_overlapping_steps_raise() -> None:
    with pytest.raises(
        InvalidParameterError, match=r"`step 2 \(right foot\)`.*clear of the other foot"
    ):
        _plan(steps=3, step_length=0.0, sideways=0.1)
    with pytest.raises(InvalidParameterError, match="clear of the other foot"):
        _plan(steps=3, step_width=0.05)


def test_polygons_overlap_against_hand_cases() -> None:
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    assert polygons_overlap(square, square + 0.5)
    assert not polygons_overlap(square, square + np.array([1.5, 0.0]))
    diamond = np.array([[2.1, 0.5], [2.6, 0.0], [3.1, 0.5], [2.6, 1.0]]) - [1.0, 0.0]
    assert not polygons_overlap(square, diamond + np.array([0.1, 0.0]))
    assert polygons_overlap(square, diamond - np.array([0.2, 0.0]))


def test_footstep_round_trips_its_placement() -> None:
    step = Footstep("left", np.array([0.3, -0.2, 0.0]), 0.7)
    again = Footstep.from_placement("left", step.transform_sole_to_world)
    np.testing.assert_allclose(again.position, step.position)
    assert again.yaw == pytest.approx(0.7)
    np.testing.assert_allclose(
        step.point([0.1, 0.0]), [0.3 + 0.1 * math.cos(0.7), -0.2 + 0.1 * math.sin(0.7)]
    )


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"steps": 0}, "`steps` must be an integer >= 1"),
        ({"steps": 2.5}, "`steps` must be an integer >= 1"),
        ({"step_width": 0.0}, "`step_width` must be a finite number > 0"),
        ({"step_length": float("nan")}, "`step_length` must be a finite number"),
        ({"step_yaw": 2.0}, r"`step_yaw` must be in \(-pi/2, pi/2\)"),
        ({"single_support_duration": 0.0}, "`single_support_duration` must be a finite number > 0"),
        (
            {"double_support_duration": -0.1},
            "`double_support_duration` must be a finite number > 0",
        ),
        ({"initial_duration": -1.0}, "`initial_duration` must be a finite number >= 0"),
        ({"final_duration": float("inf")}, "`final_duration` must be a finite number >= 0"),
    ],
)
def test_invalid_walk_parameters(kwargs: dict[str, object], message: str) -> None:
    with pytest.raises(InvalidParameterError, match=message):
        WalkParameters(**kwargs)  # type: ignore[arg-type]


def test_unknown_first_side() -> None:
    with pytest.raises(UnknownChoiceError, match="unknown first side 'middle'; known: left, right"):
        WalkParameters(first_side="middle")


@pytest.mark.parametrize(
    ("step_length", "sideways", "steps"), [(0.2, 0.0, 5), (0.0, 0.04, 4), (0.15, -0.03, 6)]
)
def test_matches_placo_repetitive_planner_without_turning(
    step_length: float, sideways: float, steps: int
) -> None:
    """PlaCo's FootstepsPlannerRepetitive places the same landings when not turning."""
    import placo

    parameters = placo.HumanoidParameters()
    parameters.feet_spacing = 0.18
    parameters.foot_length, parameters.foot_width = LENGTH, WIDTH
    parameters.walk_max_dx_forward = parameters.walk_max_dy = parameters.walk_max_dtheta = 1.0
    parameters.walk_dtheta_spacing = 0.0
    planner = placo.FootstepsPlannerRepetitive(parameters)
    planner.configure(step_length, sideways, 0.0, steps)
    ours = _plan(steps=steps, step_length=step_length, sideways=sideways)
    flying = placo.HumanoidRobot_Side.names[ours.steps[0].side]
    theirs = planner.plan(
        flying, LEFT.transform_sole_to_world.homogeneous, RIGHT.transform_sole_to_world.homogeneous
    )
    assert len(theirs) == len(ours.steps) + 2
    for mine, placo_step in zip(ours.steps, list(theirs)[2:], strict=True):
        assert str(placo_step.side).endswith(mine.side)
        np.testing.assert_allclose(np.array(placo_step.frame)[:3, 3], mine.position, atol=1e-12)


def test_period_longer_than_a_phase_is_rejected() -> None:
    plan = _plan(steps=2, double_support_duration=0.1)
    with pytest.raises(
        InvalidParameterError, match=r"`dt` must be <= the shortest phase \(0.1 s\)"
    ):
        plan.phase_ticks(0.3)


def test_walking_frame_is_midway_with_the_mean_yaw() -> None:
    left = Footstep("left", np.array([0.1, 0.2, 0.0]), 3.0)
    right = Footstep("right", np.array([0.3, 0.0, 0.0]), -3.0)
    x, y, yaw = walking_frame(left, right)
    assert (x, y) == pytest.approx((0.2, 0.1))
    assert abs(yaw) == pytest.approx(np.pi)  # the mean of +-3 rad, across the wrap
