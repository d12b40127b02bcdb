"""Tests of zmpq.learning.compare: recovery counting, curves, scenarios."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from zmpq.exceptions import UnknownChoiceError
from zmpq.learning.compare import (
    SCENARIOS,
    episodes_to_recover,
    methods,
    reward_curve,
    scenario,
)
from zmpq.learning.envs import blocking_maze, shortcut_maze
from zmpq.learning.runner import RunRecord


def record(steps: list[int], reached: list[bool], changed: list[bool]) -> RunRecord:
    episodes = pd.DataFrame(
        {
            "episode": range(len(steps)),
            "steps": steps,
            "reached_goal": reached,
            "changed": changed,
        }
    )
    rewards = pd.DataFrame({"reward": np.ones(sum(steps))})
    return RunRecord(0, rewards, episodes, np.zeros((0, 1, 1)), np.zeros((0, 1), int))


def test_recovery_counts_from_the_first_changed_episode() -> None:
    run = record(
        steps=[10, 10, 40, 30, 14, 12],
        reached=[True, True, True, False, True, True],
        changed=[False, False, True, True, True, True],
    )
    assert episodes_to_recover(run, within_steps=15) == 2  # episode 4, two after 2
    assert episodes_to_recover(run, within_steps=40) == 0
    assert math.isnan(episodes_to_recover(run, within_steps=11))


def test_without_a_change_there_is_nothing_to_recover_from() -> None:
    assert math.isnan(episodes_to_recover(record([5], [True], [False]), 10))


def test_reward_curve_is_the_mean_cumulative_reward_with_a_t_interval() -> None:
    a = RunRecord(0, pd.DataFrame({"reward": [1.0, 0.0, 1.0, 1.0]}), None, None, None)  # type: ignore[arg-type]
    b = RunRecord(1, pd.DataFrame({"reward": [0.0, 0.0, 1.0]}), None, None, None)  # type: ignore[arg-type]
    curve = reward_curve([a, b])
    np.testing.assert_allclose(curve["mean"], [0.5, 0.5, 1.5])  # cut to 3 steps
    half = stats.t.ppf(0.975, 1) * np.std([[1, 1, 2], [0, 0, 1]], axis=0, ddof=1) / np.sqrt(2)
    np.testing.assert_allclose(curve["high"] - curve["mean"], half)


def test_scenarios_use_the_books_change_times_and_paths() -> None:
    blocking, shortcut = scenario("blocking-maze"), scenario("shortcut-maze")
    assert (blocking.total_steps, shortcut.total_steps) == (3000, 6000)
    assert blocking.shortest_after_change == blocking_maze().shortest_path_length(True)
    assert shortcut.shortest_after_change == shortcut_maze().shortest_path_length(True)


def test_every_scenario_compares_the_six_methods() -> None:
    for task in SCENARIOS.values():
        names = list(methods(task))
        assert names == [
            "Q-learning", "Q-learning, paper schedule", "forgetting Q",
            "forgetting Q, paper schedule", "Dyna-Q", "Dyna-Q+",
        ]  # fmt: skip
        agent = methods(task)["forgetting Q, paper schedule"](4, 2, seed=0)
        assert agent.settings.epsilon_decay == 0.98


def test_unknown_scenario_lists_the_choices() -> None:
    with pytest.raises(UnknownChoiceError, match="blocking-maze, shifting-goal"):
        scenario("maze")
