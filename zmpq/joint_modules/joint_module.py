r"""One joint module: a tabular agent that adjusts the gait offset of one leg joint.

The module's offset moves on a grid of ``offset_step_deg`` in
``[-max_offset_deg, max_offset_deg]``: each action adds one of ``actions_deg``
(clipped to the grid). Its Discrete state combines the bin :math:`i_\theta` of
its own offset (``offset_edges_deg``) and the bin :math:`i_e` of the ZMP error
on its axis:

.. math:: s = i_\theta \, n_e + i_e,

with :math:`n_e` the number of error bins.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
from numpy.typing import NDArray

from zmpq.joint_modules.settings import MissingZmpStateError, ModuleSettings
from zmpq.learning.agent import TabularAgent, Transition
from zmpq.learning.exploration import Choice
from zmpq.learning.forgetting_q_learning import ForgettingQLearning
from zmpq.learning.q_learning import QLearning


def zmp_error(zmp_axis: str, zmp_in_world: NDArray, centre_in_world: NDArray) -> float:
    """The ZMP error a module observes, in m.

    ``"x"`` and ``"y"``: signed ZMP minus centre on that axis; ``"distance"``:
    the Euclidean distance; ``"none"``: 0.
    """
    error = np.asarray(zmp_in_world, dtype=float) - np.asarray(centre_in_world, dtype=float)
    if zmp_axis == "x":
        return float(error[0])
    if zmp_axis == "y":
        return float(error[1])
    if zmp_axis == "distance":
        return float(np.hypot(error[0], error[1]))
    return 0.0


class JointModule:
    """A tabular learner for the offset of one leg joint.

    Args:
        name: Module name (``biped.module_names``).
        joint_axis: Rotation axis of the joint (``"yaw"``, ``"roll"``, ``"pitch"``).
        settings: Actions, bins and learner.
        seed: Seed of the agent.

    Raises:
        MissingZmpStateError: The module is assigned no ZMP axis and
            ``settings.allow_blind`` is false (with it, a ``UserWarning``).
    """

    def __init__(self, name: str, joint_axis: str, settings: ModuleSettings, seed: int) -> None:
        self.name = name
        self.joint_axis = joint_axis
        self.settings = settings
        self.zmp_axis = settings.zmp_axis(name, joint_axis)
        if self.zmp_axis == "none":
            error = MissingZmpStateError(name)
            if not settings.allow_blind:
                raise error
            warnings.warn(str(error), UserWarning, stacklevel=2)
        self._edges = np.asarray(settings.error_edges(self.zmp_axis))
        self._offset_edges = np.asarray(settings.offset_edges_deg)
        self._steps = np.round(np.asarray(settings.actions_deg) / settings.offset_step_deg)
        self._half = settings.offset_count // 2
        self.offset_index = 0
        self.agent = _make_agent(self.state_count, len(self._steps), settings, seed)

    @property
    def error_bins(self) -> int:
        """Number of ZMP error bins."""
        return len(self._edges) + 1

    @property
    def state_count(self) -> int:
        """Number of Discrete states."""
        return (len(self._offset_edges) + 1) * self.error_bins

    @property
    def offset_deg(self) -> float:
        """Current offset, in degrees."""
        return self.offset_index * self.settings.offset_step_deg

    @property
    def offset(self) -> float:
        """Current offset, in rad."""
        return math.radians(self.offset_deg)

    def reset(self) -> None:
        """Start an episode at zero offset."""
        self.offset_index = 0

    def state(self, error: float) -> int:
        """State index for the current offset and a ZMP error (m) on the module's axis."""
        error_bin = int(np.searchsorted(self._edges, error, side="right"))
        offset_bin = int(np.searchsorted(self._offset_edges, self.offset_deg, side="right"))
        return offset_bin * self.error_bins + error_bin

    def act(self, state: int) -> Choice:
        """Choose an action in ``state`` and move the offset by it (clipped)."""
        choice = self.agent.select_action(state)
        moved = self.offset_index + int(self._steps[choice.action])
        self.offset_index = int(np.clip(moved, -self._half, self._half))
        return choice

    def learn(self, transition: Transition) -> None:
        """Update the agent from one transition."""
        self.agent.update(transition)

    def end_episode(self) -> None:
        """Close an episode of the agent (epsilon schedule, forgetting)."""
        self.agent.end_episode()


def _make_agent(n_states: int, n_actions: int, settings: ModuleSettings, seed: int) -> TabularAgent:
    """The module's learner, its table started at ``settings.initial_q()``.

    Rewards are in (0, 1], so a zero start makes every untried action look
    worse than any tried one and greedy choices lock onto the first action
    tried; an optimistic start (Sutton and Barto, section 2.6) makes each
    action worth trying once.
    """
    initial = settings.initial_q()
    agent: TabularAgent
    if settings.learner == "plain":
        agent = QLearning(n_states, n_actions, settings.agent, seed)
    else:
        default = initial if settings.forgetting_default is None else settings.forgetting_default
        agent = ForgettingQLearning(
            n_states,
            n_actions,
            settings.agent,
            seed,
            value_forgetting=settings.value_forgetting,
            forgetting_default=default,
        )
    agent.start_values_at(initial)
    return agent
