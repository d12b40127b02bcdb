"""``plan_walk``: a walk plan for a biped in one call."""

from __future__ import annotations

from zmpq.biped import Biped
from zmpq.exceptions import UnknownChoiceError
from zmpq.footsteps import Footstep, FootstepPlan, WalkParameters, plan_footsteps
from zmpq.planners.placo_planner import PlacoPlanner
from zmpq.planners.planner import WalkPlanner
from zmpq.planners.preview_planner import PreviewPlanner
from zmpq.preview import DEFAULT_HORIZON
from zmpq.swing import DEFAULT_APEX_HEIGHT
from zmpq.walk_plan import WalkPlan
from zmpq.zmp_reference import DEFAULT_MARGIN

PLANNERS = ("placo", "preview")
"""Names accepted by ``plan_walk(planner=...)``."""


def robot_footsteps(biped: Biped, parameters: WalkParameters) -> FootstepPlan:
    """Footstep plan starting from the robot's reference foot placements."""
    placements = biped.foot_placements(biped.reference_configuration())
    return plan_footsteps(
        Footstep.from_placement("left", placements["left"]),
        Footstep.from_placement("right", placements["right"]),
        parameters,
        biped.sole_length,
        biped.sole_width,
    )


def make_planner(
    biped: Biped,
    planner: str = "preview",
    *,
    com_height: float | None = None,
    horizon: float = DEFAULT_HORIZON,
    zmp_margin: float = DEFAULT_MARGIN,
    apex_height: float = DEFAULT_APEX_HEIGHT,
) -> WalkPlanner:
    """The planner named ``planner`` (one of :data:`PLANNERS`) for ``biped``.

    Raises:
        UnknownChoiceError: Unknown planner name.
    """
    if planner == "preview":
        return PreviewPlanner(
            com_height=com_height,
            horizon=horizon,
            margin=zmp_margin,
            apex_height=apex_height,
        )
    if planner == "placo":
        return PlacoPlanner(
            biped, com_height=com_height, margin=zmp_margin, apex_height=apex_height
        )
    raise UnknownChoiceError("planner", planner, PLANNERS)


def plan_walk(
    biped: Biped,
    steps: int = 10,
    step_length: float = 0.2,
    dt: float = 0.005,
    *,
    step_width: float | None = None,
    step_yaw: float = 0.0,
    sideways: float = 0.0,
    single_support_duration: float = 0.6,
    double_support_duration: float = 0.2,
    initial_duration: float = 1.6,
    final_duration: float = 1.5,
    apex_height: float = DEFAULT_APEX_HEIGHT,
    zmp_margin: float = DEFAULT_MARGIN,
    planner: str = "preview",
    com_height: float | None = None,
    horizon: float = DEFAULT_HORIZON,
    first_side: str | None = None,
) -> WalkPlan:
    """Plan a walk of ``biped`` from its reference posture.

    The walk starts and ends standing still in double support, the feet on
    the robot's reference foot placements at the start.

    Args:
        biped: The robot.
        steps: Number of steps (the last one brings the feet side by side).
        step_length: Forward displacement per step, in m.
        dt: Control period, in s.
        step_width: Lateral distance between the feet, in m (``None``: the
            robot's reference stance width).
        step_yaw: Turn per step, in rad (left positive).
        sideways: Sideways displacement per step, in m (left positive).
        single_support_duration: In s.
        double_support_duration: In s.
        initial_duration: Standing time before the first weight shift, in s.
        final_duration: Standing time after the last step, in s.
        apex_height: Swing-foot apex height, in m.
        zmp_margin: Minimum distance of the ZMP reference to the support
            edges, in m.
        planner: ``"preview"`` (Kajita preview control) or ``"placo"``
            (PlaCo's walk pattern generator).
        com_height: CoM height above the ground, in m (``None``: the robot's
            CoM height at its reference configuration).
        horizon: Preview horizon, in s (preview planner).
        first_side: Foot that swings first (``None``: automatic).

    Returns:
        The walk plan sampled at ``dt``.
    """
    parameters = WalkParameters(
        steps=steps,
        step_length=step_length,
        step_width=step_width,
        step_yaw=step_yaw,
        sideways=sideways,
        single_support_duration=single_support_duration,
        double_support_duration=double_support_duration,
        initial_duration=initial_duration,
        final_duration=final_duration,
        first_side=first_side,
    )
    chosen = make_planner(
        biped,
        planner,
        com_height=com_height,
        horizon=horizon,
        zmp_margin=zmp_margin,
        apex_height=apex_height,
    )
    footsteps = robot_footsteps(biped, parameters)
    return chosen.plan(footsteps, biped.com(biped.reference_configuration()), dt)
