"""Walk planning with Kajita's ZMP preview controller (:mod:`zmpq.preview`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from zmpq.exceptions import InvalidParameterError
from zmpq.footsteps import FootstepPlan
from zmpq.planners.planner import WalkPlanner, assemble_plan
from zmpq.preview import DEFAULT_HORIZON, PreviewGains, preview_trajectory
from zmpq.swing import DEFAULT_APEX_HEIGHT, foot_trajectories
from zmpq.validation import positive, vector
from zmpq.walk_plan import WalkPlan
from zmpq.zmp import GRAVITY
from zmpq.zmp_reference import DEFAULT_MARGIN, zmp_reference


@dataclass(frozen=True)
class PreviewPlanner(WalkPlanner):
    """Cart-table preview control of the CoM on the ZMP reference.

    The walk starts at rest. If the initial standing phase is shorter than
    the horizon, the preview starts as long as that phase and grows to the
    horizon (``startup_ticks`` of :func:`~zmpq.preview.preview_trajectory`),
    so the planned ZMP does not kick away from the reference at the start.

    Attributes:
        com_height: CoM height above the ground, in m (``None``: the height
            of ``com_start`` above the soles).
        horizon: Preview horizon, in s; at least one step long.
        margin: ZMP reference margin inside the soles, in m.
        zmp_offset: Single-support ZMP offset from the sole centre, in the
            sole frame (``y`` towards the other foot), in m.
        apex_height: Swing-foot apex height, in m.
        apex_time: Swing apex time, as a fraction of single support.
        qe: ZMP error weight.
        qx: State increment weight.
        r: Jerk increment weight.
        gravity: Gravity, in m/s^2.
    """

    name = "preview"

    com_height: float | None = None
    horizon: float = DEFAULT_HORIZON
    margin: float = DEFAULT_MARGIN
    zmp_offset: tuple[float, float] = (0.0, 0.0)
    apex_height: float = DEFAULT_APEX_HEIGHT
    apex_time: float = 0.5
    qe: float = 1.0
    qx: float = 0.0
    r: float = 1e-6
    gravity: float = GRAVITY

    def gains(self, dt: float, com_height: float) -> PreviewGains:
        """Preview gains for period ``dt`` (s) and CoM height (m)."""
        return PreviewGains.compute(
            dt, com_height, self.horizon, self.qe, self.qx, self.r, self.gravity
        )

    def plan(self, footsteps: FootstepPlan, com_start: ArrayLike, dt: float) -> WalkPlan:
        """Plan the walk (see :meth:`WalkPlanner.plan`).

        Raises:
            InvalidParameterError: Horizon shorter than a step, non-positive
                period or CoM height, and any bad footstep or ZMP parameter.
        """
        com = vector("com_start", com_start, 3)
        gains = self.gains(positive("dt", dt), self._com_height(footsteps, com))
        return self.plan_with_gains(footsteps, com, gains)

    def plan_with_gains(
        self, footsteps: FootstepPlan, com_start: ArrayLike, gains: PreviewGains
    ) -> WalkPlan:
        """Plan the walk with precomputed gains (their period and CoM height).

        A controller that replans often computes :meth:`gains` once and
        calls this; the horizon checked is the one the gains were made for.

        Raises:
            InvalidParameterError: Horizon shorter than a step, and any bad
                footstep or ZMP parameter.
        """
        com = vector("com_start", com_start, 3)
        self._check_horizon(footsteps, gains.horizon)
        reference = zmp_reference(
            footsteps, gains.dt, self.margin, self.zmp_offset, self.standing_offset(footsteps, com)
        )
        initial = np.zeros((3, 2))
        initial[0] = com[:2]
        standing = footsteps.phases[0].standing
        startup = int(footsteps.phase_ticks(gains.dt)[1]) if standing else 1
        result = preview_trajectory(gains, reference.zmp, initial, startup_ticks=startup)
        feet = foot_trajectories(footsteps, gains.dt, self.apex_height, self.apex_time)
        return assemble_plan(reference, result.com, gains.com_height, feet, self.gravity)

    def _com_height(self, footsteps: FootstepPlan, com: np.ndarray) -> float:
        if self.com_height is not None:
            return positive("com_height", self.com_height)
        ground = float(footsteps.initial["left"].position[2])
        return positive("com_height", com[2] - ground)

    @staticmethod
    def _check_horizon(footsteps: FootstepPlan, horizon: float) -> None:
        step = footsteps.parameters.step_duration
        if horizon < step - 1e-12:
            raise InvalidParameterError(
                "horizon",
                horizon,
                f">= one step ({step:.3f} s) for the preview to see it",
            )
