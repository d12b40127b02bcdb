"""Forgetting Q-learning: the paper's learner.

Two distinct mechanisms carry the word "forgetting":

* the paper's *epsilon schedule*, :math:`\\epsilon \\leftarrow 0.98\\,\\epsilon`
  after each episode (the paper calls 0.98 "the forgetting factor"); here it is
  ``AgentSettings.epsilon_decay``;
* the *value forgetting* of the paper's conclusion ("a decay factor which helps
  in reducing unvisited state values"): after each episode, every state-action
  pair that was not updated during the episode decays towards a default value
  :math:`Q_0` by the factor :math:`f` = ``value_forgetting``:

  .. math:: Q(s, a) \\leftarrow Q_0 + f \\, [Q(s, a) - Q_0]

With :math:`f = 1` the learner is plain Q-learning, bit for bit.
"""

from __future__ import annotations

import numpy as np

from zmpq.learning.agent import AgentSettings, TabularAgent, Transition
from zmpq.learning.exploration import Exploration
from zmpq.validation import finite, in_range

PAPER_SETTINGS = AgentSettings(
    learning_rate=0.9,
    gamma=0.5,
    epsilon=0.5,
    epsilon_decay=0.98,
    exploration=Exploration.paper(),
)
"""The paper's hyper-parameters (gamma is not given by the paper; see docs/paper.md)."""


class ForgettingQLearning(TabularAgent):
    """Q-learning with the paper's epsilon schedule and value forgetting.

    Args:
        n_states: Number of Discrete states.
        n_actions: Number of Discrete actions.
        settings: Hyper-parameters; :data:`PAPER_SETTINGS` by default.
        seed: Seed of the agent's generator.
        value_forgetting: Factor :math:`f` in (0, 1] by which the values of
            pairs not updated in an episode move towards ``forgetting_default``
            at the end of the episode; 1 disables forgetting.
        forgetting_default: The value :math:`Q_0` forgotten values decay to.
    """

    def __init__(
        self,
        n_states: int,
        n_actions: int,
        settings: AgentSettings | None = None,
        seed: int = 0,
        *,
        value_forgetting: float = 1.0,
        forgetting_default: float = 0.0,
    ) -> None:
        super().__init__(
            n_states,
            n_actions,
            settings if settings is not None else PAPER_SETTINGS,
            seed,
        )
        self._forgetting = in_range(
            "value_forgetting", value_forgetting, 0.0, 1.0, closed_low=False
        )
        self._default = finite("forgetting_default", forgetting_default)
        self._visited = np.zeros(self._q.shape, dtype=bool)

    @property
    def value_forgetting(self) -> float:
        """The value-forgetting factor :math:`f`."""
        return self._forgetting

    @property
    def forgetting_default(self) -> float:
        """The value :math:`Q_0` unvisited values decay to."""
        return self._default

    def update(self, transition: Transition) -> None:
        """Apply the one-step Q-learning update and mark the pair as visited."""
        self._td_update(transition)
        self._visited[transition.state, transition.action] = True

    def end_episode(self) -> None:
        """Decay epsilon, then forget the values of the pairs not visited."""
        super().end_episode()
        if self._forgetting < 1.0:
            forgotten = ~self._visited
            self._q[forgotten] = self._default + self._forgetting * (
                self._q[forgotten] - self._default
            )
        self._visited[:] = False
