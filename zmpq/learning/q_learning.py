"""Plain Watkins Q-learning."""

from __future__ import annotations

from zmpq.learning.agent import TabularAgent, Transition


class QLearning(TabularAgent):
    """Watkins' one-step Q-learning (Sutton and Barto, eq. 6.8).

    .. math::
        Q(s, a) \\leftarrow Q(s, a) + \\eta \\left[r + \\gamma
        \\max_{a'} Q(s', a') - Q(s, a)\\right]

    with learning rate :math:`\\eta` (``settings.learning_rate``), discount
    :math:`\\gamma` and :math:`Q` initialised to zero.
    """

    def update(self, transition: Transition) -> None:
        """Apply the one-step update to the visited entry."""
        self._td_update(transition)
