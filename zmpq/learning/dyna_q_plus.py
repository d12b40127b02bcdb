"""Dyna-Q and Dyna-Q+ (Sutton and Barto, 2nd ed., sections 8.2 and 8.3).

After each real step the agent applies the Q-learning update, records the
transition in a deterministic model and performs ``planning_steps`` simulated
updates on transitions drawn from the model. Dyna-Q+ adds an exploration bonus
to simulated rewards,

.. math:: r + \\kappa \\sqrt{\\tau},

where :math:`\\tau` is the number of real steps since the pair was last tried,
and, as in the book's footnote, lets planning consider actions never tried from
a visited state, modelled as leading back to the same state with reward 0.
``kappa = 0`` is plain Dyna-Q.
"""

from __future__ import annotations

import math

import numpy as np

from zmpq.exceptions import InvalidParameterError
from zmpq.learning.agent import AgentSettings, TabularAgent, Transition
from zmpq.validation import finite


class DynaQPlus(TabularAgent):
    """Dyna-Q+ (``kappa > 0``) or Dyna-Q (``kappa = 0``).

    Args:
        n_states: Number of Discrete states.
        n_actions: Number of Discrete actions.
        settings: Hyper-parameters (epsilon-greedy by default).
        seed: Seed of the agent's generator (exploration, ties and planning).
        planning_steps: Simulated updates per real step, an integer >= 0.
        kappa: Weight :math:`\\kappa` >= 0 of the exploration bonus.
    """

    def __init__(
        self,
        n_states: int,
        n_actions: int,
        settings: AgentSettings | None = None,
        seed: int = 0,
        *,
        planning_steps: int = 10,
        kappa: float = 1e-3,
    ) -> None:
        super().__init__(n_states, n_actions, settings, seed)
        if isinstance(planning_steps, bool) or not isinstance(planning_steps, int):
            raise InvalidParameterError("planning_steps", planning_steps, "an integer >= 0")
        if planning_steps < 0:
            raise InvalidParameterError("planning_steps", planning_steps, "an integer >= 0")
        if not finite("kappa", kappa) >= 0.0:
            raise InvalidParameterError("kappa", kappa, "a finite number >= 0")
        self._planning_steps = planning_steps
        self._kappa = float(kappa)
        self._time = 0
        self._last_tried = np.zeros(self._q.shape, dtype=np.int64)
        self._model_reward = np.zeros(self._q.shape)
        self._model_next = np.tile(np.arange(n_states)[:, None], (1, n_actions))
        self._model_terminal = np.zeros(self._q.shape, dtype=bool)
        self._known_pairs: list[tuple[int, int]] = []
        self._known_states: list[int] = []
        self._state_seen = np.zeros(n_states, dtype=bool)
        self._pair_seen = np.zeros(self._q.shape, dtype=bool)

    @property
    def planning_steps(self) -> int:
        """Simulated updates per real step."""
        return self._planning_steps

    @property
    def kappa(self) -> float:
        """Weight of the exploration bonus (0 for Dyna-Q)."""
        return self._kappa

    def update(self, transition: Transition) -> None:
        """Direct update, model learning, then planning."""
        self._td_update(transition)
        self._time += 1
        self._remember(transition)
        for _ in range(self._planning_steps):
            self._td_update(self._simulated_transition())

    def _remember(self, transition: Transition) -> None:
        state, action = transition.state, transition.action
        self._model_reward[state, action] = transition.reward
        self._model_next[state, action] = transition.next_state
        self._model_terminal[state, action] = transition.terminated
        self._last_tried[state, action] = self._time
        if not self._pair_seen[state, action]:
            self._pair_seen[state, action] = True
            self._known_pairs.append((state, action))
        if not self._state_seen[state]:
            self._state_seen[state] = True
            self._known_states.append(state)

    def _simulated_transition(self) -> Transition:
        if self._kappa == 0.0:
            state, action = self._known_pairs[self._rng.integers(len(self._known_pairs))]
            bonus = 0.0
        else:
            state = self._known_states[self._rng.integers(len(self._known_states))]
            action = int(self._rng.integers(self._q.shape[1]))
            bonus = self._kappa * math.sqrt(self._time - self._last_tried[state, action])
        return Transition(
            state,
            action,
            float(self._model_reward[state, action]) + bonus,
            int(self._model_next[state, action]),
            bool(self._model_terminal[state, action]),
        )
