"""Walk planners: the planned walk tracks its ZMP reference inside the supports."""

from __future__ import annotations

import numpy as np
import pytest

from zmpq.biped import Biped
from zmpq.exceptions import InvalidParameterError, UnknownChoiceError
from zmpq.footsteps import WalkParameters
from zmpq.pattern import plan_walk, robot_footsteps
from zmpq.planners.preview_planner import PreviewPlanner
from zmpq.walk_plan import WalkPlan
from zmpq.zmp import GRAVITY
from zmpq.zmp_reference import zmp_reference


@pytest.fixture(scope="module")
def walk(talos: Biped) -> WalkPlan:
    return plan_walk(talos, steps=10, step_length=0.2, dt=0.005)


def _segments(contact: np.ndarray) -> list[tuple[str, int, int]]:
    """``(phase, first tick, end tick)`` of each run of equal contact phases."""
    edges = np.flatnonzero(contact[1:] != contact[:-1]) + 1
    starts = np.concatenate([[0], edges])
    ends = np.concatenate([edges, [len(contact)]])
    return [(str(contact[s]), int(s), int(e)) for s, e in zip(starts, ends, strict=True)]


def test_planned_zmp_is_within_1mm_mid_single_support(walk: WalkPlan) -> None:
    singles = [(s, e) for phase, s, e in _segments(walk.contact) if phase != "double"]
    assert len(singles) == 10
    for start, end in singles:
        middle = (start + end) // 2
        error = np.linalg.norm(walk.zmp_planned[middle] - walk.zmp_reference[middle])
        assert error < 1e-3


def test_planned_zmp_stays_in_support_with_margin(talos: Biped) -> None:
    margin = 0.02
    footsteps = robot_footsteps(talos, WalkParameters(steps=10))
    com = talos.com(talos.reference_configuration())
    planner = PreviewPlanner(margin=margin)
    plan = planner.plan(footsteps, com, 0.005)
    reference = zmp_reference(
        footsteps, 0.005, margin, standing_offset=planner.standing_offset(footsteps, com)
    )
    np.testing.assert_allclose(reference.zmp, plan.zmp_reference)
    margins = reference.support_margins(plan.zmp_planned)
    assert margins.min() >= margin


def test_walk_starts_and_ends_standing_still(talos: Biped, walk: WalkPlan) -> None:
    q = talos.reference_configuration()
    start_com = talos.com(q)
    np.testing.assert_allclose(walk.com_position[0], start_com, atol=1e-12)
    for index in (0, -1):
        assert walk.contact[index] == "double"
        assert np.abs(walk.com_velocity[index]).max() < 2e-3
        assert np.abs(walk.com_acceleration[index]).max() < 1e-2
    placements = talos.foot_placements(q)
    for side in ("left", "right"):
        np.testing.assert_allclose(
            walk.foot(side).position[0], placements[side].translation, atol=1e-12
        )
    forward = walk.com_position[-1, 0] - walk.com_position[0, 0]
    assert forward == pytest.approx(9 * 0.2, abs=1e-3)


def test_com_is_at_the_robots_height_and_zmp_is_cart_table(talos: Biped, walk: WalkPlan) -> None:
    height = talos.com(talos.reference_configuration())[2]
    np.testing.assert_allclose(walk.com_position[:, 2], height)
    expected = walk.com_position[:, :2] - height / GRAVITY * walk.com_acceleration[:, :2]
    np.testing.assert_allclose(walk.zmp_planned, expected, atol=1e-12)


def test_com_velocity_is_the_derivative_of_position(walk: WalkPlan) -> None:
    finite_difference = np.gradient(walk.com_position[:, :2], walk.dt, axis=0)
    np.testing.assert_allclose(finite_difference[1:-1], walk.com_velocity[1:-1, :2], atol=2e-3)


def test_one_millisecond_plan(talos: Biped) -> None:
    plan = plan_walk(talos, steps=20, step_length=0.2, dt=0.001)
    assert plan.dt == 0.001
    assert np.abs(plan.zmp_planned - plan.zmp_reference).max() < 0.01


def test_horizon_shorter_than_a_step_is_rejected(talos: Biped) -> None:
    with pytest.raises(InvalidParameterError, match=r"`horizon` must be >= one step \(0.800 s\)"):
        plan_walk(talos, steps=4, horizon=0.5)


def test_unknown_planner_is_rejected(talos: Biped) -> None:
    with pytest.raises(UnknownChoiceError, match="unknown planner 'kajita'; known: .*preview"):
        plan_walk(talos, steps=2, planner="kajita")


@pytest.mark.parametrize(("name", "value"), [("dt", 0.0), ("com_height", -0.8), ("horizon", 0.0)])
def test_non_positive_parameters_are_rejected(talos: Biped, name: str, value: float) -> None:
    with pytest.raises(InvalidParameterError, match=f"`{name}` must be a finite number > 0"):
        plan_walk(talos, steps=2, **{name: value})
