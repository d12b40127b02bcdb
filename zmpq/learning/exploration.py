"""Exploration rules: when to explore, and which action to exploit.

Two decision rules are supported through one :class:`Exploration` setting:

* the paper's *draw-in-a-range* rule: a number :math:`u` is drawn uniformly in
  ``draw_range`` and compared with :math:`\\epsilon`. The paper states the
  comparison two ways, both available as named readings:

  - ``"explore-below-epsilon"`` (its parameter list: "epsilon to explore and
    1 - epsilon to exploit"): explore when :math:`u < \\epsilon`;
  - ``"exploit-below-epsilon"`` (its action-selection section, exploitation in
    :math:`(0, \\epsilon)`): exploit when :math:`u < \\epsilon`.

* standard epsilon-greedy, which is the range ``(0, 1)`` with the
  ``"explore-below-epsilon"`` reading and the ``"argmax-q"`` exploit rule.

Exploring picks an action uniformly at random. Exploiting picks either the
action of highest value (``"argmax-q"``) or the action chosen the most times so
far in that state (``"most-chosen"``, the paper's rule). Ties are broken
uniformly at random with the agent's seeded generator.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from zmpq.exceptions import InvalidParameterError, UnknownChoiceError

READINGS = ("explore-below-epsilon", "exploit-below-epsilon")
"""The two readings of the paper's comparison between the draw and epsilon."""

EXPLOIT_RULES = ("argmax-q", "most-chosen")
"""What exploiting means: highest action value, or most often chosen action."""


@dataclass(frozen=True)
class Exploration:
    """How an agent decides between exploring and exploiting.

    Attributes:
        draw_range: ``(low, high)`` of the uniform draw compared with epsilon;
            ``(0, 1)`` by default, ``(0.4, 0.6)`` in the paper's Case II.
        reading: One of :data:`READINGS`.
        exploit: One of :data:`EXPLOIT_RULES`.
    """

    draw_range: tuple[float, float] = (0.0, 1.0)
    reading: str = "explore-below-epsilon"
    exploit: str = "argmax-q"

    def __post_init__(self) -> None:
        low, high = (float(bound) for bound in self.draw_range)
        if not (0.0 <= low < high <= 1.0):
            raise InvalidParameterError(
                "draw_range", self.draw_range, "(low, high) with 0 <= low < high <= 1"
            )
        if self.reading not in READINGS:
            raise UnknownChoiceError("exploration reading", self.reading, READINGS)
        if self.exploit not in EXPLOIT_RULES:
            raise UnknownChoiceError("exploit rule", self.exploit, EXPLOIT_RULES)

    @classmethod
    def epsilon_greedy(cls) -> Exploration:
        """Standard epsilon-greedy: explore with probability epsilon, else argmax Q."""
        return cls()

    @classmethod
    def paper(
        cls,
        draw_range: tuple[float, float] = (0.0, 1.0),
        reading: str = "explore-below-epsilon",
    ) -> Exploration:
        """The paper's rule: a draw in ``draw_range``; exploit the most-chosen."""
        return cls(draw_range=draw_range, reading=reading, exploit="most-chosen")

    def explores(self, draw: float, epsilon: float) -> bool:
        """Whether the draw ``draw`` means exploring at exploration rate ``epsilon``."""
        below = draw < epsilon
        return below if self.reading == "explore-below-epsilon" else not below


class Choice(NamedTuple):
    """An action selected by an agent.

    Fields: ``action`` (index of the action), ``draw`` (the random number
    compared with epsilon) and ``explored`` (whether the action was drawn at
    random).
    """

    action: int
    draw: float
    explored: bool


def random_argmax(values: NDArray[np.float64], rng: np.random.Generator) -> int:
    """Index of the largest entry of ``values``, ties broken uniformly at random.

    The generator is only used when there is a tie, so a table without ties
    consumes no random numbers.
    """
    best = np.flatnonzero(values == values.max())
    if best.size == 1:
        return int(best[0])
    return int(best[rng.integers(best.size)])


def select_action(
    exploration: Exploration,
    q_row: NDArray[np.float64],
    count_row: NDArray[np.int64],
    epsilon: float,
    rng: np.random.Generator,
) -> Choice:
    """Choose an action in one state.

    Args:
        exploration: The decision and exploit rules.
        q_row: Action values of the state, shape ``(n_actions,)``.
        count_row: Times each action was chosen in the state, shape ``(n_actions,)``.
        epsilon: Exploration rate, in [0, 1].
        rng: The agent's generator; the draw is taken first, then the action.

    Returns:
        The chosen action, the draw and whether it explored.
    """
    low, high = exploration.draw_range
    draw = float(rng.uniform(low, high))
    if exploration.explores(draw, epsilon):
        return Choice(int(rng.integers(q_row.size)), draw, True)
    scores = q_row if exploration.exploit == "argmax-q" else count_row
    return Choice(random_argmax(scores.astype(np.float64), rng), draw, False)
