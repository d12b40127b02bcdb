"""Tests of zmpq.learning.runner: records, budgets, parallel reproducibility."""

from __future__ import annotations

from functools import partial

import gymnasium as gym
import numpy as np
import pandas as pd
import pytest

from zmpq.exceptions import InvalidParameterError
from zmpq.learning import AgentSettings, QLearning
from zmpq.learning.envs import JointAngleEnv, blocking_maze
from zmpq.learning.runner import STEP_COLUMNS, Experiment, train, train_seeds

CLIFF = "CliffWalking-v1"


def joint_experiment(episodes: int = 20) -> Experiment:
    return Experiment(
        make_env=partial(JointAngleEnv, goal_deg=6.0, max_steps=50),
        make_agent=partial(QLearning, settings=AgentSettings(epsilon=0.3)),
        episodes=episodes,
    )


def greedy_return(env: gym.Env, policy: np.ndarray, limit: int = 200) -> float:
    state, _ = env.reset(seed=0)
    total = 0.0
    for _ in range(limit):
        state, reward, terminated, truncated, _ = env.step(int(policy[int(state)]))
        total += float(reward)
        if terminated or truncated:
            break
    return total


def test_q_learning_finds_the_optimal_cliff_walking_path() -> None:
    # The shortest path along the cliff edge: 13 steps of reward -1.
    settings = AgentSettings(learning_rate=0.5, gamma=1.0, epsilon=0.1)
    experiment = Experiment(
        make_env=partial(gym.make, CLIFF),
        make_agent=partial(QLearning, settings=settings),
        episodes=300,
    )
    record = train(experiment, seed=0)
    assert greedy_return(gym.make(CLIFF), record.q_tables[-1].argmax(axis=1)) == -13.0


def test_records_are_consistent_with_each_other() -> None:
    record = train(joint_experiment(), seed=3)
    steps, episodes = record.steps, record.episodes
    assert tuple(steps.columns) == STEP_COLUMNS
    assert len(episodes) == 20 and episodes["steps"].sum() == len(steps)
    for _, group in steps.groupby("episode"):
        assert list(group["step"]) == list(range(len(group)))
        # each step starts where the previous one ended
        assert (group["state"].to_numpy()[1:] == group["next_state"].to_numpy()[:-1]).all()
        assert group["terminated"].iloc[-1] or group["truncated"].iloc[-1]
    reached = episodes["reached_goal"].to_numpy()
    assert (episodes.loc[reached, "final_distance_to_goal"] == 0).all()
    np.testing.assert_allclose(episodes["total_time"], episodes["steps"] * 0.01)
    assert record.q_tables.shape == (20, 7, 2) and record.exploit_policies.shape == (
        20,
        7,
    )


def test_epsilon_column_follows_the_schedule() -> None:
    settings = AgentSettings(epsilon=0.5, epsilon_decay=0.9)
    experiment = Experiment(
        partial(JointAngleEnv, goal_deg=3.0), partial(QLearning, settings=settings), 5
    )
    epsilons = train(experiment, seed=0).episodes["epsilon"].to_numpy()
    np.testing.assert_allclose(epsilons, 0.5 * 0.9 ** np.arange(5), rtol=1e-12)


def test_total_step_budget_cuts_the_run() -> None:
    experiment = Experiment(
        partial(blocking_maze),
        partial(QLearning, settings=AgentSettings(epsilon=0.1)),
        episodes=10_000,
        total_steps=1500,
    )
    steps = train(experiment, seed=1).steps
    assert len(steps) == 1500
    assert steps["changed"].to_numpy().argmax() == 999  # the wall moves at 1000


def test_same_seeds_same_records_whatever_the_process_count() -> None:
    experiment, seeds = joint_experiment(), [0, 1, 2, 3]
    serial = train_seeds(experiment, seeds, processes=1, progress=False)
    parallel = train_seeds(experiment, seeds, processes=2, progress=False)
    for a, b in zip(serial, parallel, strict=True):
        assert a.seed == b.seed
        pd.testing.assert_frame_equal(a.steps, b.steps)
        assert np.array_equal(a.q_tables, b.q_tables)
    assert not serial[0].steps.equals(serial[1].steps)


def test_non_discrete_environments_are_rejected() -> None:
    experiment = Experiment(partial(gym.make, "CartPole-v1"), partial(QLearning), 1)
    with pytest.raises(InvalidParameterError, match="Discrete observation"):
        train(experiment, seed=0)


@pytest.mark.parametrize("field", ["episodes", "total_steps", "max_episode_steps"])
def test_bad_counts_are_rejected(field: str) -> None:
    kwargs = {"episodes": 5, field: 0}
    with pytest.raises(InvalidParameterError, match=f"`{field}` must be an integer"):
        Experiment(partial(JointAngleEnv), partial(QLearning), **kwargs)


def test_bad_process_count_is_rejected() -> None:
    with pytest.raises(InvalidParameterError, match="`processes`"):
        train_seeds(joint_experiment(), [0], processes=0)
