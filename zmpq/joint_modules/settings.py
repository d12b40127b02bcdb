r"""Settings of the joint modules: actions, state bins, axis assignment, reward, learner.

Each module's state is the pair (its own offset, the ZMP error on the axis
its joint influences), both binned. The axis of a joint follows its rotation
axis in the robot's TOML (``JointSpec.axis``) through :attr:`ModuleSettings.axes`:

* ``"pitch"`` joints (hip pitch, knee, ankle pitch) move the CoM forward and
  back: they see the sagittal error ``"x"``;
* ``"roll"`` joints move it sideways: they see the lateral error ``"y"``;
* ``"yaw"`` joints barely move the CoM of a robot standing on both soles (a
  hip-yaw offset twists the pelvis); they see the unsigned distance
  ``"distance"`` between the ZMP and the polygon centre, so they can learn
  that moving is not worth it.

The reward of a decision step is the paper's

.. math:: r = e^{-\alpha\, g},

with :math:`\alpha` = ``reward_alpha`` in 1/m and the gap :math:`g` set by
``reward_gap``: by default (``"own-axis"``) the absolute ZMP error on the
module's own axis, :math:`g = |p_x - p_{c,x}|` for pitch modules and
:math:`|p_y - p_{c,y}|` for roll modules (the distance for yaw modules);
with ``"distance"`` the distance :math:`g = \lVert p - p_c \rVert` shared by
all modules. Here :math:`p` is the mean measured ZMP over the step and
:math:`p_c` the centre (centroid) of the support polygon. Modules act in
turns, one per axis at a time (``acting``), so the own-axis error changes
only through the one module of that axis that acted: the distance would mix
in the step the module of the other axis took in the same decision. The
default 100 /m is 1 per cm: a 2 mm gap gives 0.82, 6 mm 0.55, 1 cm 0.37, so
the reward separates the gaps one 1-degree step makes.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from zmpq.exceptions import InvalidParameterError, UnknownChoiceError, ZmpqError
from zmpq.learning.agent import AgentSettings
from zmpq.learning.exploration import Exploration
from zmpq.validation import in_range, positive

LEARNERS = ("forgetting", "plain")
"""Tabular learners a module can use: forgetting Q-learning or plain Q-learning."""

ZMP_AXES = ("x", "y", "distance", "none")
"""What a module observes of the ZMP error: sagittal, lateral, unsigned distance, nothing."""

REWARD_GAPS = ("distance", "own-axis")
"""Gap of the reward: the ZMP distance to the centre (shared by all modules), or
the absolute error on the module's own axis (the distance for yaw modules)."""

JOINT_AXES = ("yaw", "roll", "pitch")
"""Rotation axes of leg joints, as in the robot TOML."""

DEFAULT_AXES: Mapping[str, str] = MappingProxyType({"pitch": "x", "roll": "y", "yaw": "distance"})
"""Axis assignment: the ZMP error each kind of joint observes."""

DEFAULT_ZMP_EDGES = (-0.006, -0.002, 0.002, 0.006)
"""Bin edges of a signed ZMP error, in m (5 bins; the middle one is +-2 mm, the
outer ones beyond 6 mm, about the 6.7 mm one 1-degree ankle step moves the CoM)."""

DEFAULT_DISTANCE_EDGES = (0.002, 0.006, 0.012)
"""Bin edges of the unsigned ZMP distance, in m (4 bins)."""

DEFAULT_OFFSET_EDGES = (-0.5, 0.5)
"""Bin edges of a module's own offset, in degrees (3 bins on the default
1-degree grid: negative, zero, positive)."""

ACTING = ("one-per-axis", "one", "all")
"""Which modules act at a decision step: in each group of modules that observe
the same ZMP axis, one module in turn (the others hold their offsets); a single
module in turn; or every module at once."""

MODULE_AGENT_SETTINGS = AgentSettings(
    learning_rate=0.3,
    gamma=0.3,
    epsilon=0.2,
    epsilon_decay=0.95,
    exploration=Exploration.epsilon_greedy(),
)
"""Default hyper-parameters of every module's agent (see docs/joint_modules.md)."""


class MissingZmpStateError(ZmpqError):
    """A joint module whose state would not contain the ZMP error.

    Attributes:
        module: Name of the module.
    """

    def __init__(self, module: str) -> None:
        self.module = module
        super().__init__(
            f"module {module!r} is assigned the ZMP axis 'none': its state would hold "
            "only its own offset, and independent learners that never see the ZMP "
            f"cannot balance; assign it one of {ZMP_AXES[:-1]}"
        )


def _edges(name: str, edges: tuple[float, ...]) -> tuple[float, ...]:
    values = tuple(float(edge) for edge in edges)
    if not values or not all(math.isfinite(v) for v in values) or np.any(np.diff(values) <= 0):
        raise InvalidParameterError(name, edges, "a non-empty strictly increasing tuple, in m")
    return values


@dataclass(frozen=True)
class ModuleSettings:
    """How every joint module acts, observes, is rewarded and learns.

    Attributes:
        actions_deg: Offset increment of each action, in degrees (the
            issue's -1, 0, +1 by default).
        offset_step_deg: Grid spacing of a module's offset, in degrees (the
            actions must be multiples of it).
        max_offset_deg: Offsets are clipped to ``[-max, max]``, in degrees.
        acting: One of :data:`ACTING`: which modules act at each decision.
        axes: ZMP error observed by each joint kind (keys :data:`JOINT_AXES`,
            values :data:`ZMP_AXES`).
        module_axes: Per-module overrides of ``axes``, by module name.
        offset_edges_deg: Bin edges of the module's own offset, in degrees.
        zmp_edges: Bin edges of a signed error, in m.
        distance_edges: Bin edges of the unsigned distance, in m.
        reward_alpha: :math:`\\alpha` of the reward, in 1/m.
        reward_gap: One of :data:`REWARD_GAPS`.
        learner: One of :data:`LEARNERS`.
        agent: Hyper-parameters of every module's agent.
        value_forgetting: Value-forgetting factor of the forgetting learner, in (0, 1].
        initial_value: Start value of every Q entry, 1 (the largest reward)
            by default: optimistic, so every action is tried; ``None`` means
            the largest return :math:`1 / (1 - \\gamma)`.
        forgetting_default: Value forgotten entries decay to; ``None`` means
            the start value.
        allow_blind: Only warn (instead of raising) about a module that sees no ZMP.
    """

    actions_deg: tuple[float, ...] = (-1.0, 0.0, 1.0)
    offset_step_deg: float = 1.0
    max_offset_deg: float = 2.0
    acting: str = "one-per-axis"
    axes: Mapping[str, str] = field(default_factory=lambda: dict(DEFAULT_AXES))
    module_axes: Mapping[str, str] = field(default_factory=dict)
    offset_edges_deg: tuple[float, ...] = DEFAULT_OFFSET_EDGES
    zmp_edges: tuple[float, ...] = DEFAULT_ZMP_EDGES
    distance_edges: tuple[float, ...] = DEFAULT_DISTANCE_EDGES
    reward_alpha: float = 100.0
    reward_gap: str = "own-axis"
    learner: str = "forgetting"
    agent: AgentSettings = MODULE_AGENT_SETTINGS
    value_forgetting: float = 0.95
    initial_value: float | None = 1.0
    forgetting_default: float | None = None
    allow_blind: bool = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "axes", dict(self.axes))
        object.__setattr__(self, "module_axes", dict(self.module_axes))
        step = positive("offset_step_deg", self.offset_step_deg)
        positive("max_offset_deg", self.max_offset_deg)
        if not self.actions_deg or any(
            abs(a / step - round(a / step)) > 1e-9 for a in self.actions_deg
        ):
            raise InvalidParameterError(
                "actions_deg", self.actions_deg, f"non-empty multiples of {step} degree"
            )
        if self.acting not in ACTING:
            raise UnknownChoiceError("acting", self.acting, ACTING)
        for joint_axis, zmp_axis in self.axes.items():
            if joint_axis not in JOINT_AXES:
                raise UnknownChoiceError("joint axis", joint_axis, JOINT_AXES)
            if zmp_axis not in ZMP_AXES:
                raise UnknownChoiceError("ZMP axis", zmp_axis, ZMP_AXES)
        for zmp_axis in self.module_axes.values():
            if zmp_axis not in ZMP_AXES:
                raise UnknownChoiceError("ZMP axis", zmp_axis, ZMP_AXES)
        _edges("offset_edges_deg", self.offset_edges_deg)
        _edges("zmp_edges", self.zmp_edges)
        _edges("distance_edges", self.distance_edges)
        positive("reward_alpha", self.reward_alpha)
        if self.reward_gap not in REWARD_GAPS:
            raise UnknownChoiceError("reward gap", self.reward_gap, REWARD_GAPS)
        if self.learner not in LEARNERS:
            raise UnknownChoiceError("learner", self.learner, LEARNERS)
        in_range("value_forgetting", self.value_forgetting, 0.0, 1.0, closed_low=False)

    @property
    def offset_count(self) -> int:
        """Number of offset grid points in ``[-max, max]``."""
        return 2 * math.floor(self.max_offset_deg / self.offset_step_deg + 1e-9) + 1

    def zmp_axis(self, module: str, joint_axis: str) -> str:
        """The ZMP axis module ``module`` (rotating about ``joint_axis``) observes."""
        if module in self.module_axes:
            return self.module_axes[module]
        return self.axes.get(joint_axis, "none")

    def error_edges(self, zmp_axis: str) -> tuple[float, ...]:
        """Bin edges of the ZMP error on ``zmp_axis``, in m (empty for ``"none"``)."""
        if zmp_axis == "none":
            return ()
        return self.distance_edges if zmp_axis == "distance" else self.zmp_edges

    def initial_q(self) -> float:
        """Start value of the Q tables: ``initial_value``, or the largest return
        :math:`1 / (1 - \\gamma)` of a reward in (0, 1] (capped at 1e3)."""
        if self.initial_value is not None:
            return float(self.initial_value)
        return 1.0 / max(1.0 - self.agent.gamma, 1e-3)


@dataclass(frozen=True)
class TrialSettings:
    """Timing of one learning episode (a standing trial in the analytic plant).

    Attributes:
        duration: Simulated length of an episode, in s (13 s: the ramp, one
            observation period and eleven decisions, so that every module,
            acting in turns, gets about two turns per episode).
        decision_period: Time between two decisions of the modules, in s; the
            first period (after the ramp) only observes the initial ZMP.
        settle_time: Start of each decision period left out of the mean ZMP
            that makes the reward and the next state, in s. A CoM target shift
            first moves the ZMP the wrong way (to accelerate the CoM the ZMP
            must pass it: :math:`\\ddot c = \\omega^2 (c - p)`), for about
            0.5 s with the default DCM gain; rewarding that transient would
            punish the right action.
        ramp_time: At the start of an episode the offsets carried over from
            the previous one blend in from zero over this time, in s. The
            plant restarts at the reference posture: applying the learned
            CoM shift at once first swings the ZMP the wrong way (measured,
            10 kg on and both ankle pitches at +1 degree: least margin
            83.6 mm in the first second, 88.7 mm with a 1 s ramp).
        dt: Control and simulation period, in s (coarser than 1 kHz to keep
            episodes cheap; see docs/joint_modules.md for its validation).
        reset_offsets: Start every episode at zero offsets; by default the
            offsets carry over from one episode to the next (they are the
            learned gait), while the plant restarts at the reference posture.
    """

    duration: float = 13.0
    decision_period: float = 1.0
    settle_time: float = 0.5
    ramp_time: float = 1.0
    dt: float = 0.02
    reset_offsets: bool = False

    def __post_init__(self) -> None:
        positive("duration", self.duration)
        positive("decision_period", self.decision_period)
        positive("dt", self.dt)
        in_range("settle_time", self.settle_time, 0.0, self.decision_period - self.dt)
        in_range("ramp_time", self.ramp_time, 0.0, self.duration)
        if self.ticks_per_decision < 1 or self.decisions < 1:
            raise InvalidParameterError(
                "decision_period",
                self.decision_period,
                f"at least dt ({self.dt} s) and at most half the duration after the ramp "
                f"({self.duration} - {self.ramp_time} s)",
            )

    @property
    def ticks_per_decision(self) -> int:
        """Control ticks between two decisions."""
        return round(self.decision_period / self.dt)

    @property
    def settle_ticks(self) -> int:
        """Ticks at the start of a decision period left out of the reward."""
        return round(self.settle_time / self.dt)

    @property
    def ramp_ticks(self) -> int:
        """Ticks over which the carried-over offsets blend in."""
        return round(self.ramp_time / self.dt)

    @property
    def decisions(self) -> int:
        """Decision steps per episode (after the ramp and the observation period)."""
        return round((self.duration - self.ramp_time) / self.decision_period) - 1
