"""The paper's joint-angle navigation task as a Gymnasium environment.

A joint angle moves on a grid of angles ``step_deg`` apart, from a start angle
towards a goal angle, by one of a few increments per step (``(0, +1)`` degrees
in the paper's Cases I and II, ``(-1, +1)`` in Case III). The episode ends
(``terminated``) on reaching the goal and is truncated after ``max_steps``.

Two rewards are available:

* ``"paper"``: :math:`r = e^{-\\alpha |\\theta_g - \\theta'|}` with the angle
  gap in degrees and :math:`\\alpha = 0.9`. The paper writes
  :math:`e^{-\\alpha(\\theta_g - \\theta)}`; the absolute value keeps an
  overshoot from being rewarded more than the goal itself.
* ``"step-cost"``: :math:`r = -1` per step, so the return counts the steps.

The goal may change once, at the start of episode ``goal_change_episode``
(episodes are counted by :meth:`JointAngleEnv.reset` calls), to test how a
learner adapts.
"""

from __future__ import annotations

import math
from typing import Any

import gymnasium as gym
import numpy as np

from zmpq.exceptions import InvalidParameterError, UnknownChoiceError
from zmpq.validation import finite, positive

REWARDS = ("paper", "step-cost")
"""Reward functions of :class:`JointAngleEnv`."""


class JointAngleEnv(gym.Env[np.int64, np.int64]):
    """Move a joint angle from a start to a goal on a grid of angles.

    Args:
        start_deg: Start angle, in degrees.
        goal_deg: Goal angle, in degrees; a whole number of steps from the start.
        actions_deg: Angle increment of each action, in degrees (multiples of
            ``step_deg``).
        step_deg: Grid spacing of the states, in degrees.
        reward: One of :data:`REWARDS`.
        alpha: Reward sharpness :math:`\\alpha`, in 1/degree.
        max_steps: Steps after which an episode is truncated.
        step_duration: Simulated duration of one step, in s.
        goal_change_episode: Episode index from which ``new_goal_deg`` is the
            goal; ``None`` keeps the goal fixed.
        new_goal_deg: The goal after the change, in degrees.
    """

    def __init__(
        self,
        start_deg: float = 0.0,
        goal_deg: float = 10.0,
        actions_deg: tuple[float, ...] = (0.0, 1.0),
        step_deg: float = 1.0,
        reward: str = "paper",
        alpha: float = 0.9,
        max_steps: int = 200,
        step_duration: float = 0.01,
        goal_change_episode: int | None = None,
        new_goal_deg: float | None = None,
    ) -> None:
        if reward not in REWARDS:
            raise UnknownChoiceError("reward", reward, REWARDS)
        if not isinstance(max_steps, int) or max_steps < 1:
            raise InvalidParameterError("max_steps", max_steps, "an integer >= 1")
        self._step = positive("step_deg", step_deg)
        self._start = finite("start_deg", start_deg)
        self._goals: tuple[float, ...] = (finite("goal_deg", goal_deg),)
        if goal_change_episode is not None:
            if new_goal_deg is None or goal_change_episode < 0:
                raise InvalidParameterError(
                    "goal_change_episode",
                    goal_change_episode,
                    "an episode index >= 0 together with new_goal_deg",
                )
            self._goals += (finite("new_goal_deg", new_goal_deg),)
        self._moves = tuple(self._grid_steps("actions_deg", a) for a in actions_deg)
        if not self._moves:
            raise InvalidParameterError("actions_deg", actions_deg, "at least one action")
        angles = (self._start, *self._goals)
        self._low = min(angles)
        for goal in self._goals:
            if self._grid_steps("goal_deg", goal - self._start) == 0:
                raise InvalidParameterError("goal_deg", goal, "different from start_deg")
        n_states = self._grid_steps("goal_deg", max(angles) - self._low) + 1
        self.reward_kind = reward
        self.alpha = positive("alpha", alpha)
        self.max_steps = max_steps
        self.step_duration = positive("step_duration", step_duration)
        self.goal_change_episode = goal_change_episode
        self.actions_deg = tuple(float(a) for a in actions_deg)
        self._n_states = n_states
        self.observation_space = gym.spaces.Discrete(n_states)
        self.action_space = gym.spaces.Discrete(len(self._moves))
        self._index = self.state_of(self._start)
        self._goal_index = self.state_of(self._goals[0])
        self._episode = -1
        self._elapsed = 0

    def _grid_steps(self, name: str, angle_deg: float) -> int:
        steps = round(float(angle_deg) / self._step)
        if not math.isclose(steps * self._step, float(angle_deg), abs_tol=1e-9):
            raise InvalidParameterError(
                name, angle_deg, f"a multiple of step_deg={self._step} from the start"
            )
        return steps

    def state_of(self, angle_deg: float) -> int:
        """State index of an angle on the grid, in degrees."""
        return self._grid_steps("angle_deg", angle_deg - self._low)

    def angle_of(self, state: int) -> float:
        """Angle of a state index, in degrees."""
        return self._low + state * self._step

    @property
    def goal_deg(self) -> float:
        """The current goal angle, in degrees."""
        return self.angle_of(self._goal_index)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.int64, dict[str, Any]]:
        """Start an episode at the start angle (the task is deterministic)."""
        super().reset(seed=seed)
        self._episode += 1
        changed = self.goal_change_episode is not None and self._episode >= self.goal_change_episode
        self._goal_index = self.state_of(self._goals[1] if changed else self._goals[0])
        self._index = self.state_of(self._start)
        self._elapsed = 0
        return np.int64(self._index), self._info()

    def step(self, action: np.int64 | int) -> tuple[np.int64, float, bool, bool, dict[str, Any]]:
        """Move the angle by the action's increment, clipped to the grid."""
        move = self._moves[int(action)]
        last = self._n_states - 1
        self._index = min(max(self._index + move, 0), last)
        self._elapsed += 1
        terminated = self._index == self._goal_index
        truncated = not terminated and self._elapsed >= self.max_steps
        return (
            np.int64(self._index),
            self._reward(),
            terminated,
            truncated,
            self._info(),
        )

    def _reward(self) -> float:
        if self.reward_kind == "step-cost":
            return -1.0
        return math.exp(-self.alpha * self._distance())

    def _distance(self) -> float:
        return abs(self._goal_index - self._index) * self._step

    def _info(self) -> dict[str, Any]:
        return {
            "angle_deg": self.angle_of(self._index),
            "goal_deg": self.goal_deg,
            "distance_to_goal": self._distance(),
            "time": self._elapsed * self.step_duration,
            "changed": self._goal_index != self.state_of(self._goals[0]),
        }
