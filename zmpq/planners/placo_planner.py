"""Walk planning with PlaCo's ``WalkPatternGenerator`` on zmpq's footsteps.

PlaCo plans the CoM of a linear inverted pendulum over the whole sequence of
supports as one quadratic program: the ZMP is a hard constraint inside each
support polygon shrunk by the margin, and softly pulled to the centre of the
support (the sole centre in single support, the middle of the feet in double
support); the last support ends at rest over the middle of the feet.

The footsteps, contact timeline and swing-foot curves are zmpq's, so a plan
from this planner and one from :class:`~zmpq.planners.preview_planner.PreviewPlanner`
can be compared tick by tick. PlaCo's first support (double) lasts the initial
standing time plus one double support; its last one the double support plus
the final standing time.
"""

from __future__ import annotations

import numpy as np
import placo
from numpy.typing import ArrayLike, NDArray

from zmpq.biped import Biped
from zmpq.exceptions import InvalidParameterError, PlanningError
from zmpq.footsteps import Footstep, FootstepPlan, Phase
from zmpq.placo_model import write_placo_urdf
from zmpq.planners.planner import WalkPlanner, assemble_plan
from zmpq.swing import DEFAULT_APEX_HEIGHT, foot_trajectories
from zmpq.validation import positive, vector
from zmpq.walk_plan import WalkPlan
from zmpq.zmp import GRAVITY
from zmpq.zmp_reference import DEFAULT_MARGIN, ZmpReference, zmp_reference


class PlacoPlanner(WalkPlanner):
    """CoM planning by PlaCo's walk pattern generator.

    Args:
        biped: The robot (its URDF is rewritten for PlaCo, see
            :mod:`zmpq.placo_model`; PlaCo's model is built once, here).
        com_height: CoM height above the ground, in m (``None``: the height
            of ``com_start`` above the soles).
        margin: Margin of the ZMP inside the support polygons, in m.
        apex_height: Swing-foot apex height, in m.
        apex_time: Swing apex time, as a fraction of single support.
        zmp_reference_weight: PlaCo's weight of the ZMP-to-centre objective.
        timestep: Period of PlaCo's pendulum (its QP has one jerk per period
            and support), in s; the plan is then sampled at the control
            period. Single and double support must be multiples of it.
    """

    name = "placo"

    def __init__(
        self,
        biped: Biped,
        com_height: float | None = None,
        margin: float = DEFAULT_MARGIN,
        apex_height: float = DEFAULT_APEX_HEIGHT,
        apex_time: float = 0.5,
        zmp_reference_weight: float = 1e-1,
        timestep: float = 0.05,
    ) -> None:
        self.biped = biped
        self.com_height = com_height
        self.margin = margin
        self.apex_height = apex_height
        self.apex_time = apex_time
        self.zmp_reference_weight = positive("zmp_reference_weight", zmp_reference_weight)
        self.timestep = positive("timestep", timestep)
        self.robot = placo.HumanoidRobot(str(write_placo_urdf(biped.description)))

    def plan(self, footsteps: FootstepPlan, com_start: ArrayLike, dt: float) -> WalkPlan:
        """Plan the walk (see :meth:`WalkPlanner.plan`).

        Raises:
            InvalidParameterError: Non-positive period or CoM height, bad margin.
            PlanningError: PlaCo's QP has no solution.
        """
        com = vector("com_start", com_start, 3)
        dt = positive("dt", dt)
        height = self._com_height(footsteps, com)
        reference = zmp_reference(footsteps, dt, self.margin)
        trajectory = self._solve(footsteps, com, height)
        states = _sample(trajectory, reference.time)
        feet = foot_trajectories(footsteps, dt, self.apex_height, self.apex_time)
        targets = placo_zmp_targets(reference)
        return assemble_plan(reference, states, height, feet, GRAVITY, targets)

    def _com_height(self, footsteps: FootstepPlan, com: NDArray) -> float:
        if self.com_height is not None:
            return positive("com_height", self.com_height)
        return positive("com_height", com[2] - float(footsteps.initial["left"].position[2]))

    def _solve(self, footsteps: FootstepPlan, com: NDArray, height: float) -> placo.WPGTrajectory:
        parameters = self._parameters(footsteps, height)
        generator = placo.WalkPatternGenerator(self.robot, parameters)
        supports = placo.FootstepsPlanner.make_supports(
            _placo_footsteps(footsteps), 0.0, True, True, True
        )
        walk = footsteps.parameters
        start = walk.initial_duration + walk.double_support_duration
        supports[len(supports) - 1].time_ratio = (
            walk.double_support_duration + walk.final_duration
        ) / start
        try:
            return generator.plan(supports, com, 0.0)
        except RuntimeError as err:
            raise PlanningError(f"PlaCo could not plan the walk: {err}") from err

    def _parameters(self, footsteps: FootstepPlan, height: float) -> placo.HumanoidParameters:
        walk = footsteps.parameters
        start = walk.initial_duration + walk.double_support_duration
        ticks = self._ticks("single_support_duration", walk.single_support_duration)
        self._ticks("double_support_duration", walk.double_support_duration)
        self._ticks("initial_duration + double_support_duration", start)
        parameters = placo.HumanoidParameters()
        parameters.single_support_timesteps = ticks
        parameters.single_support_duration = walk.single_support_duration
        parameters.double_support_ratio = (
            walk.double_support_duration / walk.single_support_duration
        )
        parameters.startend_double_support_ratio = start / walk.single_support_duration
        parameters.walk_com_height = height
        parameters.foot_length = footsteps.sole_length
        parameters.foot_width = footsteps.sole_width
        parameters.zmp_margin = self.margin
        parameters.zmp_reference_weight = self.zmp_reference_weight
        parameters.foot_zmp_target_x = 0.0
        parameters.foot_zmp_target_y = 0.0
        return parameters

    def _ticks(self, name: str, duration: float) -> int:
        ticks = round(duration / self.timestep)
        if ticks < 1 or abs(ticks * self.timestep - duration) > 1e-9:
            raise InvalidParameterError(
                name, duration, f"a multiple of PlaCo's timestep {self.timestep} s"
            )
        return int(ticks)


def _placo_footsteps(footsteps: FootstepPlan) -> placo.Footsteps:
    first = footsteps.steps[0].side
    other = "right" if first == "left" else "left"
    sequence = [footsteps.initial[first], footsteps.initial[other], *footsteps.steps]
    result = placo.Footsteps()
    for step in sequence:
        result.append(_placo_footstep(step, footsteps))
    return result


def _placo_footstep(step: Footstep, footsteps: FootstepPlan) -> placo.Footstep:
    footstep = placo.Footstep(footsteps.sole_width, footsteps.sole_length)
    footstep.side = placo.HumanoidRobot_Side.names[step.side]
    footstep.frame = step.transform_sole_to_world.homogeneous
    return footstep


def _sample(trajectory: placo.WPGTrajectory, times: NDArray) -> NDArray:
    """``(N, 3, 2)`` CoM position, velocity, acceleration at ``times`` (s)."""
    end = trajectory.t_end - 1e-9
    states = np.empty((len(times), 3, 2))
    for tick, time in enumerate(np.minimum(times, end)):
        states[tick, 0] = trajectory.get_p_world_CoM(time)[:2]
        states[tick, 1] = trajectory.get_v_world_CoM(time)[:2]
        states[tick, 2] = trajectory.get_a_world_CoM(time)[:2]
    return states


def placo_zmp_targets(reference: ZmpReference) -> NDArray:
    """``(N, 2)`` ZMP targets of PlaCo: the support centre at each tick, in m.

    In single support it is zmpq's reference (the stance sole centre); in
    double support, standing included, the middle of the two feet.
    """
    targets = reference.zmp.copy()
    for index, phase in enumerate(reference.footsteps.phases):
        if phase.contact == "double":
            targets[reference.phase_index == index] = _middle(phase)
    return targets


def _middle(phase: Phase) -> NDArray:
    return np.asarray(0.5 * (phase.left.position[:2] + phase.right.position[:2]))
