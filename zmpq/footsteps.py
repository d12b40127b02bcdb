r"""Footstep plans and the contact timeline of a walk on flat ground.

A walk is described by a *walking frame* :math:`W_k` on the ground (the point
midway between the feet, x forward). Each step moves it by the same
displacement :math:`(\delta x, \delta y, \delta\theta)` expressed in the
current walking frame,

.. math::

    W_{k+1} = W_k \, T(\delta x, \delta y)\, R_z(\delta\theta),

and the swing foot lands at :math:`W_{k+1}\,T(0, \pm w/2)` (``+`` for the
left foot), :math:`w` being the step width. Feet alternate, the first to
swing being the one on the side the walk moves or turns towards; the last
step brings the swing foot beside the other one, and the walk ends standing. A walk of ``n`` steps
advances the walking frame ``n - 1`` times.

The timeline is: an initial standing phase (double support), then per step
a double-support phase (the ZMP moves onto the next stance foot) followed by
a single-support phase (the other foot swings), then a last double-support
phase back to the middle of the feet and a final standing phase.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from zmpq.exceptions import InvalidParameterError, UnknownChoiceError
from zmpq.support import sole_corners
from zmpq.validation import finite, positive, vector

SIDES = ("left", "right")


@dataclass(frozen=True)
class Footstep:
    """Placement of one sole flat on the ground.

    Attributes:
        side: ``"left"`` or ``"right"``.
        position: ``(3,)`` sole origin in the world, in m.
        yaw: Sole yaw about the vertical, in rad.
    """

    side: str
    position: NDArray
    yaw: float

    @classmethod
    def from_placement(cls, side: str, transform_sole_to_world: pin.SE3) -> Footstep:
        """Footstep of a sole placement (its yaw only; roll and pitch dropped)."""
        rotation = transform_sole_to_world.rotation
        yaw = math.atan2(rotation[1, 0], rotation[0, 0])
        return cls(side, np.array(transform_sole_to_world.translation, dtype=float), yaw)

    @property
    def transform_sole_to_world(self) -> pin.SE3:
        """Placement of the sole frame in the world."""
        return pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.0, self.yaw), self.position.copy())

    def corners(self, length: float, width: float) -> NDArray:
        """``(4, 2)`` ground corners of the sole rectangle, CCW, in m."""
        return sole_corners(self.transform_sole_to_world, length, width)

    def point(self, offset_in_sole: ArrayLike) -> NDArray:
        """World ``[x, y]`` of a point given in the sole frame, in m."""
        offset = vector("offset_in_sole", offset_in_sole, 2)
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return self.position[:2] + np.array(
            [c * offset[0] - s * offset[1], s * offset[0] + c * offset[1]]
        )


@dataclass(frozen=True)
class Phase:
    """One contact phase of a walk.

    Attributes:
        contact: ``"double"``, or the supporting foot ``"left"``/``"right"``.
        start: Start time, in s.
        duration: Duration, in s.
        left: Left footstep at the start of the phase.
        right: Right footstep at the start of the phase.
        landing: Where the swing foot lands (single support only).
        standing: Whether this is a standing phase (start or end of walk).
    """

    contact: str
    start: float
    duration: float
    left: Footstep
    right: Footstep
    landing: Footstep | None = None
    standing: bool = False

    @property
    def end(self) -> float:
        """End time, in s."""
        return self.start + self.duration

    @property
    def swing_side(self) -> str | None:
        """The foot in the air, or ``None`` in double support."""
        if self.contact == "double":
            return None
        return "right" if self.contact == "left" else "left"

    def foot(self, side: str) -> Footstep:
        """The footstep of ``side`` at the start of the phase."""
        return self.left if side == "left" else self.right


@dataclass(frozen=True)
class WalkParameters:
    """Geometry and timing of a walk.

    Attributes:
        steps: Number of steps (>= 1).
        step_length: Forward displacement of the walking frame per step, in m.
        step_width: Lateral distance between the feet, in m (``None``: the
            initial distance).
        step_yaw: Yaw of the walking frame per step, in rad.
        sideways: Sideways displacement per step (left positive), in m.
        single_support_duration: In s.
        double_support_duration: In s.
        initial_duration: Standing time before the first weight shift, in s.
        final_duration: Standing time after the last step, in s.
        first_side: Foot that swings first; ``None`` picks the side the walk
            moves or turns towards (left when straight).
    """

    steps: int = 10
    step_length: float = 0.2
    step_width: float | None = None
    step_yaw: float = 0.0
    sideways: float = 0.0
    single_support_duration: float = 0.6
    double_support_duration: float = 0.2
    initial_duration: float = 1.6
    final_duration: float = 1.5
    first_side: str | None = None

    def __post_init__(self) -> None:
        if isinstance(self.steps, bool) or not isinstance(self.steps, (int, np.integer)):
            raise InvalidParameterError("steps", self.steps, "an integer >= 1")
        if self.steps < 1:
            raise InvalidParameterError("steps", self.steps, "an integer >= 1")
        for name in ("step_length", "step_yaw", "sideways"):
            finite(name, getattr(self, name))
        if self.step_width is not None:
            positive("step_width", self.step_width)
        if abs(self.step_yaw) >= math.pi / 2:
            raise InvalidParameterError("step_yaw", self.step_yaw, "in (-pi/2, pi/2) rad")
        positive("single_support_duration", self.single_support_duration)
        positive("double_support_duration", self.double_support_duration)
        for name in ("initial_duration", "final_duration"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise InvalidParameterError(name, value, "a finite number >= 0")
        if self.first_side is not None and self.first_side not in SIDES:
            raise UnknownChoiceError("first side", self.first_side, SIDES)

    @property
    def step_duration(self) -> float:
        """Double plus single support, in s."""
        return self.single_support_duration + self.double_support_duration

    def first_swing_side(self) -> str:
        """The foot that swings first."""
        if self.first_side is not None:
            return self.first_side
        if self.sideways < 0.0 or (self.sideways == 0.0 and self.step_yaw < 0.0):
            return "right"
        return "left"


@dataclass(frozen=True)
class FootstepPlan:
    """Footsteps and contact phases of a walk.

    Attributes:
        initial: Initial footsteps, keyed by side.
        steps: Landing footsteps, in order.
        final: Final footsteps, keyed by side.
        phases: Contact phases covering ``[0, duration)``.
        sole_length: Sole rectangle length, in m.
        sole_width: Sole rectangle width, in m.
        parameters: The walk parameters the plan was made from.
    """

    initial: dict[str, Footstep]
    steps: tuple[Footstep, ...]
    final: dict[str, Footstep]
    phases: tuple[Phase, ...]
    sole_length: float
    sole_width: float
    parameters: WalkParameters

    @property
    def duration(self) -> float:
        """Total duration, in s."""
        return self.phases[-1].end

    def phase_ticks(self, dt: float) -> NDArray:
        """``(len(phases) + 1,)`` tick index where each phase starts, then the end.

        Phase boundaries are rounded to the nearest tick of period ``dt`` (s).

        Raises:
            InvalidParameterError: ``dt`` not positive, or so long that a
                phase would get no tick.
        """
        positive("dt", dt)
        boundaries = [phase.start for phase in self.phases] + [self.duration]
        ticks = np.round(np.array(boundaries) / dt).astype(int)
        if np.any(np.diff(ticks) < 1):
            shortest = min(phase.duration for phase in self.phases)
            raise InvalidParameterError("dt", dt, f"<= the shortest phase ({shortest} s)")
        return ticks

    def contact(self, dt: float) -> NDArray:
        """``(N,)`` contact phase per tick of period ``dt`` (s)."""
        ticks = self.phase_ticks(dt)
        return np.repeat([phase.contact for phase in self.phases], np.diff(ticks))


def plan_footsteps(
    initial_left: Footstep,
    initial_right: Footstep,
    parameters: WalkParameters,
    sole_length: float,
    sole_width: float,
) -> FootstepPlan:
    """Footsteps and contact timeline of a walk (see the module docstring).

    Args:
        initial_left: Where the left foot starts.
        initial_right: Where the right foot starts.
        parameters: Walk geometry and timing.
        sole_length: Sole rectangle length, in m (for overlap checks).
        sole_width: Sole rectangle width, in m.

    Raises:
        InvalidParameterError: A landing footstep overlaps the stance foot
            (the message names the step and the parameters to change).
    """
    positive("sole_length", sole_length)
    positive("sole_width", sole_width)
    frames = _walking_frames(initial_left, initial_right, parameters)
    width = parameters.step_width
    if width is None:
        width = float(np.linalg.norm(initial_left.position[:2] - initial_right.position[:2]))
    feet = {"left": initial_left, "right": initial_right}
    swing = parameters.first_swing_side()
    steps = []
    for index, frame in enumerate(frames[1:]):
        landing = _foot_in_frame(swing, frame, width, initial_left.position[2])
        stance = feet[_other(swing)]
        _check_overlap(index, landing, stance, sole_length, sole_width)
        steps.append(landing)
        feet[swing] = landing
        swing = _other(swing)
    plan_steps = tuple(steps)
    phases = _timeline(initial_left, initial_right, plan_steps, parameters)
    return FootstepPlan(
        initial={"left": initial_left, "right": initial_right},
        steps=plan_steps,
        phases=phases,
        sole_length=sole_length,
        sole_width=sole_width,
        final=feet,
        parameters=parameters,
    )


def walking_frame(left: Footstep, right: Footstep) -> tuple[float, float, float]:
    """The walking frame ``(x, y, yaw)`` of a stance.

    ``(x, y)`` is the point midway between the sole origins, in m; ``yaw`` the
    mean yaw of the feet, in rad.
    """
    x, y = 0.5 * (left.position[:2] + right.position[:2])
    yaw = math.atan2(
        math.sin(left.yaw) + math.sin(right.yaw),
        math.cos(left.yaw) + math.cos(right.yaw),
    )
    return float(x), float(y), yaw


def _walking_frames(
    left: Footstep, right: Footstep, parameters: WalkParameters
) -> list[tuple[float, float, float]]:
    """Walking frames ``(x, y, yaw)``: initial, then one per landing."""
    x, y, yaw = walking_frame(left, right)
    frames = [(x, y, yaw)]
    for _ in range(parameters.steps - 1):
        c, s = math.cos(yaw), math.sin(yaw)
        x += c * parameters.step_length - s * parameters.sideways
        y += s * parameters.step_length + c * parameters.sideways
        yaw += parameters.step_yaw
        frames.append((float(x), float(y), yaw))
    frames.append(frames[-1])
    return frames


def _foot_in_frame(
    side: str, frame: tuple[float, float, float], width: float, height: float
) -> Footstep:
    x, y, yaw = frame
    lateral = 0.5 * width if side == "left" else -0.5 * width
    position = np.array([x - math.sin(yaw) * lateral, y + math.cos(yaw) * lateral, height])
    return Footstep(side, position, yaw)


def _other(side: str) -> str:
    return "right" if side == "left" else "left"


def _check_overlap(
    index: int, landing: Footstep, stance: Footstep, length: float, width: float
) -> None:
    if polygons_overlap(landing.corners(length, width), stance.corners(length, width)):
        raise InvalidParameterError(
            f"step {index + 1} ({landing.side} foot)",
            landing.position[:2].round(4).tolist(),
            "a landing clear of the other foot: reduce `sideways`, `step_yaw` "
            "or increase `step_width`",
        )


def polygons_overlap(first: NDArray, second: NDArray) -> bool:
    """Whether two convex polygons ``(k, 2)`` (CCW) overlap (separating axes)."""
    for polygon in (first, second):
        edges = np.roll(polygon, -1, axis=0) - polygon
        normals = np.stack([-edges[:, 1], edges[:, 0]], axis=1)
        a = first @ normals.T
        b = second @ normals.T
        if np.any((a.max(axis=0) <= b.min(axis=0)) | (b.max(axis=0) <= a.min(axis=0))):
            return False
    return True


def _timeline(
    left: Footstep,
    right: Footstep,
    steps: tuple[Footstep, ...],
    parameters: WalkParameters,
) -> tuple[Phase, ...]:
    feet = {"left": left, "right": right}
    phases = [Phase("double", 0.0, parameters.initial_duration, left, right, standing=True)]
    time = parameters.initial_duration
    for landing in steps:
        support = _other(landing.side)
        ds = Phase(
            "double",
            time,
            parameters.double_support_duration,
            feet["left"],
            feet["right"],
        )
        time += ds.duration
        ss = Phase(
            support,
            time,
            parameters.single_support_duration,
            feet["left"],
            feet["right"],
            landing,
        )
        time += ss.duration
        phases += [ds, ss]
        feet[landing.side] = landing
    phases.append(
        Phase(
            "double",
            time,
            parameters.double_support_duration,
            feet["left"],
            feet["right"],
        )
    )
    time += parameters.double_support_duration
    phases.append(
        Phase(
            "double",
            time,
            parameters.final_duration,
            feet["left"],
            feet["right"],
            standing=True,
        )
    )
    return tuple(phase for phase in phases if phase.duration > 0.0)
