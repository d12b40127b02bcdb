"""Tests of zmpq.learning.envs.mazes: the layouts and change times of the book."""

from __future__ import annotations

import warnings

import pytest
from gymnasium.utils.env_checker import check_env

from zmpq.exceptions import InvalidParameterError
from zmpq.learning.envs import GridMaze, blocking_maze, shortcut_maze

START, GOAL = (5, 3), (0, 8)


def manhattan(a: tuple[int, int], b: tuple[int, int]) -> int:
    return abs(a[0] - b[0]) + abs(a[1] - b[1])


@pytest.mark.parametrize("factory", [blocking_maze, shortcut_maze])
def test_passes_the_gymnasium_env_checker(factory) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(factory(max_steps=50), skip_render_check=True)


def test_blocking_maze_blocks_the_short_path_after_1000_steps() -> None:
    maze = blocking_maze()
    right_gap, left_gap = (3, 8), (3, 0)
    assert maze.shortest_path_length() == manhattan(START, GOAL)
    after = manhattan(START, left_gap) + manhattan(left_gap, GOAL)
    assert maze.shortest_path_length(after_change=True) == after
    assert right_gap not in maze.walls and left_gap in maze.walls
    maze.reset(seed=0)
    changed = [maze.step(3)[4]["changed"] for _ in range(1001)]
    assert not any(changed[:999]) and all(changed[999:])
    assert right_gap in maze.walls and left_gap not in maze.walls


def test_shortcut_maze_opens_a_shorter_path_after_3000_steps() -> None:
    maze = shortcut_maze()
    assert maze.shortest_path_length() == manhattan(START, (3, 0)) + manhattan((3, 0), GOAL)
    assert maze.shortest_path_length(after_change=True) == manhattan(START, GOAL)
    assert maze.walls == {(3, col) for col in range(1, 9)}
    assert maze.change_at_step == 3000


def test_the_step_count_carries_over_episodes() -> None:
    maze = blocking_maze(change_at_step=10, max_steps=4)
    maze.reset(seed=0)
    for _ in range(3):
        for _ in range(4):
            maze.step(1)
        maze.reset()
    assert maze.changed  # 12 steps over three episodes


def test_walls_and_borders_stop_the_agent_and_the_goal_pays_one() -> None:
    maze = GridMaze(2, 2, (1, 0), (0, 1), walls=[(0, 0)])
    state, _ = maze.reset(seed=0)
    assert maze.step(0)[0] == state  # up into the wall
    assert maze.step(3)[0] == state  # left off the grid
    assert maze.step(2)[1:3] == (0.0, False)
    assert maze.step(0)[1:3] == (1.0, True)


def test_walls_on_the_start_are_rejected() -> None:
    with pytest.raises(InvalidParameterError, match="`walls` must be free"):
        GridMaze(3, 3, (0, 0), (2, 2), walls=[(0, 0)])


def test_a_change_without_a_time_is_rejected() -> None:
    with pytest.raises(InvalidParameterError, match="`change_at_step` must be"):
        GridMaze(3, 3, (0, 0), (2, 2), walls=[], walls_after=[(1, 1)])
