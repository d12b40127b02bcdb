"""Walk planners: the planned walk tracks its ZMP reference inside the supports."""

from __future__ import annotations

import numpy as np
import pytest

from zmpq.biped import Biped
from zmpq.exceptions import InvalidParameterError, PlanningError, UnknownChoiceError
from zmpq.footsteps import WalkParameters
from zmpq.pattern import plan_walk, robot_footsteps
from zmpq.planners.placo_planner import PlacoPlanner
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


@pytest.fixture(scope="module")
def placo_planner(talos: Biped) -> PlacoPlanner:
    return PlacoPlanner(talos)


@pytest.fixture(scope="module")
def both_plans(talos: Biped, placo_planner: PlacoPlanner) -> tuple[WalkPlan, WalkPlan, object]:
    footsteps = robot_footsteps(talos, WalkParameters(steps=6, step_yaw=0.05))
    com = talos.com(talos.reference_configuration())
    preview = PreviewPlanner().plan(footsteps, com, 0.005)
    placo_plan = placo_planner.plan(footsteps, com, 0.005)
    return preview, placo_plan, footsteps


def test_placo_plans_on_the_same_footsteps_and_timeline(both_plans: tuple) -> None:
    preview, placo_plan, _ = both_plans
    assert len(placo_plan) == len(preview)
    np.testing.assert_array_equal(placo_plan.contact, preview.contact)
    for side in ("left", "right"):
        np.testing.assert_allclose(placo_plan.foot(side).position, preview.foot(side).position)
    double = placo_plan.contact == "double"
    middle = 0.5 * (placo_plan.left_foot.position + placo_plan.right_foot.position)[:, :2]
    np.testing.assert_allclose(placo_plan.zmp_reference[double], middle[double], atol=1e-12)
    np.testing.assert_allclose(placo_plan.zmp_reference[~double], preview.zmp_reference[~double])


def test_placo_and_preview_com_agree(both_plans: tuple) -> None:
    """Two planners of the same pendulum on the same steps: CoM within 2.5 cm."""
    preview, placo_plan, _ = both_plans
    difference = np.linalg.norm(placo_plan.com_position - preview.com_position, axis=1)
    assert difference.max() < 0.025
    singles = [(s, e) for phase, s, e in _segments(preview.contact) if phase != "double"]
    for start, end in singles:
        middle = (start + end) // 2
        error = np.linalg.norm(placo_plan.zmp_planned[middle] - preview.zmp_reference[middle])
        assert error < 1e-3


def test_placo_zmp_respects_the_margin_at_its_knots(
    both_plans: tuple, placo_planner: PlacoPlanner
) -> None:
    _, placo_plan, footsteps = both_plans
    reference = zmp_reference(footsteps, 0.005, placo_planner.margin)
    stride = round(placo_planner.timestep / 0.005)
    for tick in range(stride, len(placo_plan), stride):
        polygon = reference.support_polygon(tick - 1)
        assert polygon.margin(placo_plan.zmp_planned[tick]) >= placo_planner.margin - 1e-6


def test_placo_walk_ends_still_over_the_feet(both_plans: tuple) -> None:
    _, placo_plan, footsteps = both_plans
    final = footsteps.final
    middle = 0.5 * (final["left"].position[:2] + final["right"].position[:2])
    np.testing.assert_allclose(placo_plan.com_position[-1, :2], middle, atol=1e-4)
    assert np.abs(placo_plan.com_velocity[-1]).max() < 1e-4


def test_placo_rejects_durations_off_its_timestep(
    talos: Biped, placo_planner: PlacoPlanner
) -> None:
    footsteps = robot_footsteps(talos, WalkParameters(steps=2, single_support_duration=0.63))
    with pytest.raises(InvalidParameterError, match="multiple of PlaCo's timestep 0.05 s"):
        placo_planner.plan(footsteps, talos.com(talos.reference_configuration()), 0.005)


@pytest.mark.parametrize("name", ["talos", "romeo", "alexander"])
def test_every_robot_walks_inside_its_supports(bipeds: dict[str, Biped], name: str) -> None:
    biped = bipeds[name]
    parameters = WalkParameters(steps=5, step_length=0.15, step_yaw=0.1)
    footsteps = robot_footsteps(biped, parameters)
    com = biped.com(biped.reference_configuration())
    planner = PreviewPlanner()
    plan = planner.plan(footsteps, com, 0.005)
    reference = zmp_reference(
        footsteps, 0.005, planner.margin, standing_offset=planner.standing_offset(footsteps, com)
    )
    assert reference.support_margins(plan.zmp_planned).min() >= planner.margin
    for phase, start, end in _segments(plan.contact):
        if phase != "double":
            middle = (start + end) // 2
            assert np.linalg.norm(plan.zmp_planned[middle] - plan.zmp_reference[middle]) < 1e-3


def test_placo_failure_is_a_planning_error(
    talos: Biped, placo_planner: PlacoPlanner, monkeypatch: pytest.MonkeyPatch
) -> None:
    import placo

    class FailingGenerator:
        def __init__(self, *args: object) -> None:
            pass

        def plan(self, *args: object) -> None:
            raise RuntimeError("Failed to plan CoM trajectory")

    monkeypatch.setattr(placo, "WalkPatternGenerator", FailingGenerator)
    footsteps = robot_footsteps(talos, WalkParameters(steps=2))
    with pytest.raises(PlanningError, match="PlaCo could not plan the walk: Failed to plan"):
        placo_planner.plan(footsteps, talos.com(talos.reference_configuration()), 0.005)


def test_planning_is_deterministic(talos: Biped, walk: WalkPlan) -> None:
    again = plan_walk(talos, steps=10, step_length=0.2, dt=0.005)
    for name in ("com_position", "com_velocity", "com_acceleration", "zmp_planned"):
        np.testing.assert_array_equal(getattr(again, name), getattr(walk, name))


@pytest.mark.parametrize("initial_duration", [0.5, 0.8, 1.0])
def test_short_standing_start_stays_inside_the_supports(
    talos: Biped, initial_duration: float
) -> None:
    footsteps = robot_footsteps(talos, WalkParameters(steps=4, initial_duration=initial_duration))
    com = talos.com(talos.reference_configuration())
    planner = PreviewPlanner()
    plan = planner.plan(footsteps, com, 0.005)
    reference = zmp_reference(
        footsteps, 0.005, planner.margin, standing_offset=planner.standing_offset(footsteps, com)
    )
    assert reference.support_margins(plan.zmp_planned).min() >= planner.margin
    np.testing.assert_array_equal(plan.com_velocity[0], 0.0)
    np.testing.assert_array_equal(plan.com_acceleration[0], 0.0)


@pytest.mark.parametrize(
    ("kwargs", "error", "message"),
    [
        ({"apex_height": 0.0}, InvalidParameterError, "`apex_height` must be a finite number > 0"),
        ({"zmp_margin": 0.07}, InvalidParameterError, r"`margin` must be in \[0, 0.061\) m"),
        ({"sideways": float("inf")}, InvalidParameterError, "`sideways` must be a finite number"),
        ({"steps": 0}, InvalidParameterError, "`steps` must be an integer >= 1"),
        ({"first_side": "up"}, UnknownChoiceError, "unknown first side 'up'; known: left, right"),
        ({"dt": 0.5}, InvalidParameterError, r"`dt` must be <= the shortest phase \(0.2 s\)"),
    ],
)
def test_plan_walk_reports_bad_parameters(
    talos: Biped, kwargs: dict[str, object], error: type[Exception], message: str
) -> None:
    with pytest.raises(error, match=message):
        plan_walk(talos, **{"steps": 2, **kwargs})  # type: ignore[arg-type]
