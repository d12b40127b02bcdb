"""The tabular agent interface shared by every learner of :mod:`zmpq.learning`.

A tabular agent owns a table of action values :math:`Q(s, a)` over Discrete
states and actions, a table of how often each action was chosen in each state,
an exploration rate :math:`\\epsilon` with a per-episode schedule and a seeded
random generator. Training code calls, per step, :meth:`TabularAgent.select_action`
then :meth:`TabularAgent.update`, and :meth:`TabularAgent.end_episode` after
each episode.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from zmpq.exceptions import InvalidParameterError
from zmpq.learning.exploration import Choice, Exploration, select_action
from zmpq.validation import finite, in_range


class Transition(NamedTuple):
    """One step of experience.

    Fields: ``state`` (state index before the step), ``action`` (action index
    taken), ``reward``, ``next_state`` (state index after the step) and
    ``terminated`` (whether ``next_state`` is terminal: no bootstrapping from it).
    """

    state: int
    action: int
    reward: float
    next_state: int
    terminated: bool


@dataclass(frozen=True)
class AgentSettings:
    """Hyper-parameters common to every tabular agent.

    The exploration rate of episode :math:`k` (counted from 0) is

    .. math:: \\epsilon_k = \\epsilon_0 \\, d^k

    with :math:`d` = ``epsilon_decay`` (1 keeps epsilon fixed; the paper uses 0.98).

    Attributes:
        learning_rate: Step size :math:`\\eta` of the value update, in (0, 1]
            (the paper uses 0.9). Not the reward's ``alpha``.
        gamma: Discount factor :math:`\\gamma`, in [0, 1].
        epsilon: Initial exploration rate :math:`\\epsilon_0`, in [0, 1].
        epsilon_decay: Factor :math:`d` applied to epsilon after each episode,
            in (0, 1].
        exploration: The explore/exploit decision and exploit rules.
    """

    learning_rate: float = 0.9
    gamma: float = 0.9
    epsilon: float = 0.1
    epsilon_decay: float = 1.0
    exploration: Exploration = field(default_factory=Exploration)

    def __post_init__(self) -> None:
        in_range("learning_rate", self.learning_rate, 0.0, 1.0, closed_low=False)
        in_range("gamma", self.gamma, 0.0, 1.0)
        in_range("epsilon", self.epsilon, 0.0, 1.0)
        in_range("epsilon_decay", self.epsilon_decay, 0.0, 1.0, closed_low=False)


def _table_size(name: str, value: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise InvalidParameterError(name, value, "an integer >= 1")
    return int(value)


class TabularAgent(ABC):
    """Abstract tabular learner: a Q table, action counts, epsilon and a seed.

    Args:
        n_states: Number of Discrete states.
        n_actions: Number of Discrete actions.
        settings: Hyper-parameters.
        seed: Seed of the agent's generator (exploration and tie-breaking).
    """

    def __init__(
        self,
        n_states: int,
        n_actions: int,
        settings: AgentSettings | None = None,
        seed: int = 0,
    ) -> None:
        shape = (_table_size("n_states", n_states), _table_size("n_actions", n_actions))
        self._settings = settings if settings is not None else AgentSettings()
        self._seed = int(seed)
        self._rng = np.random.default_rng(self._seed)
        self._q = np.zeros(shape)
        self._counts = np.zeros(shape, dtype=np.int64)
        self._epsilon = self._settings.epsilon
        self._episode = 0

    @property
    def settings(self) -> AgentSettings:
        """The agent's hyper-parameters."""
        return self._settings

    @property
    def seed(self) -> int:
        """Seed of the agent's random generator."""
        return self._seed

    @property
    def epsilon(self) -> float:
        """Exploration rate of the current episode."""
        return self._epsilon

    @property
    def episode(self) -> int:
        """Number of episodes ended so far."""
        return self._episode

    @property
    def q_table(self) -> NDArray[np.float64]:
        """A copy of the action values, shape ``(n_states, n_actions)``."""
        return self._q.copy()

    def start_values_at(self, value: float) -> None:
        """Set every action value to ``value`` (an optimistic start, before learning)."""
        self._q[:] = finite("initial value", value)

    @property
    def counts(self) -> NDArray[np.int64]:
        """A copy of how often each action was chosen in each state."""
        return self._counts.copy()

    def select_action(self, state: int) -> Choice:
        """Choose an action in ``state`` and count it as chosen."""
        choice = select_action(
            self._settings.exploration,
            self._q[state],
            self._counts[state],
            self._epsilon,
            self._rng,
        )
        self._counts[state, choice.action] += 1
        return choice

    @abstractmethod
    def update(self, transition: Transition) -> None:
        """Learn from one transition."""

    def end_episode(self) -> None:
        """Close an episode: apply the epsilon schedule (and subclass hooks)."""
        self._episode += 1
        self._epsilon *= self._settings.epsilon_decay

    def greedy_policy(self) -> NDArray[np.int64]:
        """Action of highest value in each state (lowest index on ties)."""
        return np.argmax(self._q, axis=1).astype(np.int64)

    def exploit_policy(self) -> NDArray[np.int64]:
        """Action the exploit rule picks in each state (lowest index on ties)."""
        if self._settings.exploration.exploit == "most-chosen":
            return np.argmax(self._counts, axis=1).astype(np.int64)
        return self.greedy_policy()

    def _td_update(self, transition: Transition) -> None:
        """Watkins' update of one entry towards the one-step target.

        .. math::
            Q(s, a) \\leftarrow Q(s, a) + \\eta \\left[r + \\gamma
            \\max_{a'} Q(s', a') - Q(s, a)\\right]

        with no bootstrap term when :math:`s'` is terminal.
        """
        state, action, reward, next_state, terminated = transition
        if not math.isfinite(reward):
            raise InvalidParameterError("reward", reward, "a finite number")
        bootstrap = 0.0 if terminated else self._settings.gamma * self._q[next_state].max()
        error = reward + bootstrap - self._q[state, action]
        self._q[state, action] += self._settings.learning_rate * error
