"""Sutton and Barto's changing mazes (2nd ed., Examples 8.2 and 8.3).

Both are 6 x 9 grids with the start at row 5, column 3 and the goal at row 0,
column 8 (row 0 at the top). A wall in row 3 changes after a number of steps
counted over the whole run (across episodes):

* blocking maze: the wall covers columns 0-7 (gap on the right), and after
  1000 steps columns 1-8 (gap on the left): the short path is blocked;
* shortcut maze: the wall covers columns 1-8 (gap on the left), and after 3000
  steps columns 1-7: a shorter path opens on the right.

Reward 1 on reaching the goal (terminated), 0 otherwise. Actions: up, down,
right, left; a move into a wall or off the grid leaves the agent in place.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable
from typing import Any

import gymnasium as gym
import numpy as np

from zmpq.exceptions import InvalidParameterError

MOVES = ((-1, 0), (1, 0), (0, 1), (0, -1))
"""Row and column change of the actions up, down, right, left."""

Cell = tuple[int, int]


class GridMaze(gym.Env[np.int64, np.int64]):
    """A grid maze whose walls change once after ``change_at_step`` steps.

    Args:
        rows: Number of rows.
        cols: Number of columns.
        start: Start cell (row, column).
        goal: Goal cell (row, column).
        walls: Wall cells before the change.
        walls_after: Wall cells after the change (``None``: no change).
        change_at_step: Total steps (over all episodes) after which
            ``walls_after`` applies.
        max_steps: Steps after which an episode is truncated (``None``: never).
    """

    def __init__(
        self,
        rows: int,
        cols: int,
        start: Cell,
        goal: Cell,
        walls: Iterable[Cell],
        walls_after: Iterable[Cell] | None = None,
        change_at_step: int | None = None,
        max_steps: int | None = None,
    ) -> None:
        self.rows, self.cols = rows, cols
        self.start, self.goal = start, goal
        self._layouts: tuple[frozenset[Cell], ...] = (frozenset(walls),)
        if walls_after is not None:
            if change_at_step is None or change_at_step < 0:
                raise InvalidParameterError(
                    "change_at_step", change_at_step, "an integer >= 0 with walls_after"
                )
            self._layouts += (frozenset(walls_after),)
        for layout in self._layouts:
            if start in layout or goal in layout:
                raise InvalidParameterError("walls", sorted(layout), "free of start/goal")
        self.change_at_step = change_at_step
        self.max_steps = max_steps
        self.observation_space = gym.spaces.Discrete(rows * cols)
        self.action_space = gym.spaces.Discrete(len(MOVES))
        self._distances = tuple(self._distances_to_goal(w) for w in self._layouts)
        self._cell = start
        self._total_steps = 0
        self._elapsed = 0

    @property
    def changed(self) -> bool:
        """Whether the walls have changed."""
        return self.change_at_step is not None and self._total_steps >= self.change_at_step

    @property
    def walls(self) -> frozenset[Cell]:
        """The current wall cells."""
        return self._layouts[1 if self.changed else 0]

    def shortest_path_length(self, after_change: bool | None = None) -> int:
        """Steps of the shortest path from start to goal (current layout by default)."""
        phase = self.changed if after_change is None else after_change
        return self._distances[1 if phase and len(self._layouts) > 1 else 0][self.start]

    def _distances_to_goal(self, walls: frozenset[Cell]) -> dict[Cell, int]:
        distances = {self.goal: 0}
        queue = deque([self.goal])
        while queue:
            cell = queue.popleft()
            for move in MOVES:
                near = self._moved(cell, move, walls)
                if near not in distances:
                    distances[near] = distances[cell] + 1
                    queue.append(near)
        return distances

    def _moved(self, cell: Cell, move: tuple[int, int], walls: frozenset[Cell]) -> Cell:
        row = min(max(cell[0] + move[0], 0), self.rows - 1)
        col = min(max(cell[1] + move[1], 0), self.cols - 1)
        return cell if (row, col) in walls else (row, col)

    def state_of(self, cell: Cell) -> int:
        """State index of a cell."""
        return cell[0] * self.cols + cell[1]

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.int64, dict[str, Any]]:
        """Put the agent on the start cell (the step count over the run is kept)."""
        super().reset(seed=seed)
        self._cell = self.start
        self._elapsed = 0
        return np.int64(self.state_of(self._cell)), self._info()

    def step(self, action: np.int64 | int) -> tuple[np.int64, float, bool, bool, dict[str, Any]]:
        """Move one cell, unless a wall or the border is in the way."""
        self._cell = self._moved(self._cell, MOVES[int(action)], self.walls)
        self._total_steps += 1
        self._elapsed += 1
        terminated = self._cell == self.goal
        truncated = (
            not terminated and self.max_steps is not None and self._elapsed >= self.max_steps
        )
        reward = 1.0 if terminated else 0.0
        return (
            np.int64(self.state_of(self._cell)),
            reward,
            terminated,
            truncated,
            self._info(),
        )

    def _info(self) -> dict[str, Any]:
        distance = self._distances[1 if self.changed else 0].get(self._cell, -1)
        return {"distance_to_goal": float(distance), "changed": self.changed}


def blocking_maze(change_at_step: int = 1000, max_steps: int | None = None) -> GridMaze:
    """Example 8.2: the short path on the right is blocked after 1000 steps."""
    return GridMaze(
        6,
        9,
        (5, 3),
        (0, 8),
        walls=[(3, col) for col in range(0, 8)],
        walls_after=[(3, col) for col in range(1, 9)],
        change_at_step=change_at_step,
        max_steps=max_steps,
    )


def shortcut_maze(change_at_step: int = 3000, max_steps: int | None = None) -> GridMaze:
    """Example 8.3: a shortcut opens on the right after 3000 steps."""
    return GridMaze(
        6,
        9,
        (5, 3),
        (0, 8),
        walls=[(3, col) for col in range(1, 9)],
        walls_after=[(3, col) for col in range(1, 8)],
        change_at_step=change_at_step,
        max_steps=max_steps,
    )
