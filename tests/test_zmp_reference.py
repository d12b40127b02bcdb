"""ZMP reference: in the stance sole, on the line between soles, with margins."""

from __future__ import annotations

import numpy as np
import pytest

from zmpq.exceptions import InvalidParameterError
from zmpq.footsteps import Footstep, FootstepPlan, WalkParameters, plan_footsteps
from zmpq.zmp_reference import zmp_reference

LENGTH, WIDTH = 0.2, 0.1
LEFT = Footstep("left", np.array([0.0, 0.09, 0.0]), 0.0)
RIGHT = Footstep("right", np.array([0.0, -0.09, 0.0]), 0.0)


@pytest.fixture(scope="module")
def plan() -> FootstepPlan:
    parameters = WalkParameters(steps=6, step_length=0.15, step_yaw=0.1)
    return plan_footsteps(LEFT, RIGHT, parameters, LENGTH, WIDTH)


def test_single_support_reference_is_the_stance_sole_centre(plan: FootstepPlan) -> None:
    reference = zmp_reference(plan, 0.005, margin=0.02)
    for tick in np.flatnonzero(reference.contact != "double"):
        phase = plan.phases[reference.phase_index[tick]]
        np.testing.assert_allclose(reference.zmp[tick], phase.foot(phase.contact).position[:2])


def test_offset_is_in_the_sole_frame_towards_the_other_foot(plan: FootstepPlan) -> None:
    reference = zmp_reference(plan, 0.005, margin=0.01, zmp_offset=(0.03, 0.02))
    for tick in np.flatnonzero(reference.contact != "double")[::50]:
        phase = plan.phases[reference.phase_index[tick]]
        stance = phase.foot(phase.contact)
        c, s = np.cos(stance.yaw), np.sin(stance.yaw)
        delta = reference.zmp[tick] - stance.position[:2]
        local = np.array([c * delta[0] + s * delta[1], -s * delta[0] + c * delta[1]])
        inward = -0.02 if stance.side == "left" else 0.02
        np.testing.assert_allclose(local, [0.03, inward], atol=1e-12)


def test_double_support_moves_at_constant_speed_between_soles(plan: FootstepPlan) -> None:
    reference = zmp_reference(plan, 0.005)
    steps = np.linalg.norm(np.diff(reference.zmp, axis=0), axis=1)
    moving = steps > 1e-12
    assert np.all(reference.contact[1:][moving] == "double")
    for index, phase in enumerate(plan.phases):
        ticks = np.flatnonzero(reference.phase_index == index)
        if phase.contact == "double" and not phase.standing:
            speeds = steps[ticks[0] - 1 : ticks[-1]]
            np.testing.assert_allclose(speeds, speeds.mean(), rtol=1e-9)


def test_reference_keeps_the_margin_everywhere(plan: FootstepPlan) -> None:
    for margin in (0.0, 0.02, 0.04):
        reference = zmp_reference(plan, 0.005, margin=margin, zmp_offset=(0.06 - margin, 0.0))
        assert reference.support_margins(reference.zmp).min() >= margin - 1e-12


def test_support_margins_match_the_polygon(plan: FootstepPlan) -> None:
    reference = zmp_reference(plan, 0.01)
    rng = np.random.default_rng(0)
    points = reference.zmp + rng.normal(0.0, 0.03, reference.zmp.shape)
    margins = reference.support_margins(points)
    for tick in range(0, len(reference), 37):
        polygon = reference.support_polygon(tick)
        if polygon.contains(points[tick]):
            assert margins[tick] == pytest.approx(polygon.margin(points[tick]))
        else:
            assert margins[tick] < 0.0


def test_standing_point_follows_the_walking_frame(plan: FootstepPlan) -> None:
    reference = zmp_reference(plan, 0.005, standing_offset=(0.01, 0.0))
    np.testing.assert_allclose(reference.zmp[0], [0.01, 0.0])
    final = plan.final
    middle = 0.5 * (final["left"].position[:2] + final["right"].position[:2])
    yaw = final["left"].yaw
    np.testing.assert_allclose(
        reference.zmp[-1], middle + 0.01 * np.array([np.cos(yaw), np.sin(yaw)])
    )


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"dt": 0.0}, "`dt` must be a finite number > 0"),
        ({"margin": -0.01}, r"`margin` must be in \[0, 0.05\) m"),
        ({"margin": 0.05}, r"`margin` must be in \[0, 0.05\) m"),
        ({"zmp_offset": (0.09, 0.0)}, r"`zmp_offset` must be within \+-0.0800 m \(x\)"),
        ({"standing_offset": (0.0, 0.2)}, "`standing_offset` must be a standing ZMP"),
    ],
)
def test_invalid_reference_parameters(
    plan: FootstepPlan, kwargs: dict[str, object], message: str
) -> None:
    arguments: dict[str, object] = {"dt": 0.005, "margin": 0.02} | kwargs
    with pytest.raises(InvalidParameterError, match=message):
        zmp_reference(plan, **arguments)  # type: ignore[arg-type]
