"""Train a tabular agent on a Gymnasium environment over many seeds.

:func:`train` runs one seed and returns its per-step and per-episode records
as DataFrames; :func:`train_seeds` runs many seeds in parallel processes with
a progress bar. Each seed's run depends on nothing but the seed (the agent's
generator and the environment's first ``reset(seed=...)``), so the records are
the same bit for bit whatever the number of processes.
"""

from __future__ import annotations

import math
import multiprocessing
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np
import pandas as pd
from numpy.typing import NDArray
from tqdm import tqdm

from zmpq.exceptions import InvalidParameterError
from zmpq.learning.agent import TabularAgent, Transition

AgentFactory = Callable[..., TabularAgent]
"""Called as ``make_agent(n_states, n_actions, seed=seed)``."""

STEP_COLUMNS = (
    "episode", "step", "state", "action", "next_state", "reward", "random_value",
    "explored", "epsilon", "time", "distance_to_goal", "terminated", "truncated",
    "changed",
)  # fmt: skip
"""Columns of the per-step records: ``time`` in s since the episode start and
``distance_to_goal`` in the environment's unit (NaN when the environment does
not report them), ``changed`` whether the environment had changed."""


@dataclass(frozen=True)
class Experiment:
    """What to train. Factories must be picklable (classes or partials of them).

    Attributes:
        make_env: Builds the environment (Discrete observation and action spaces).
        make_agent: Builds the agent, called as ``(n_states, n_actions, seed=...)``.
        episodes: Number of episodes per seed.
        total_steps: Stop a run after this many steps over all episodes
            (``None``: no limit); the mazes of the book count steps.
        max_episode_steps: Truncate an episode after this many steps
            (``None``: leave truncation to the environment).
    """

    make_env: Callable[[], gym.Env]
    make_agent: AgentFactory
    episodes: int
    total_steps: int | None = None
    max_episode_steps: int | None = None

    def __post_init__(self) -> None:
        for name in ("episodes", "total_steps", "max_episode_steps"):
            value = getattr(self, name)
            if value is not None and (not isinstance(value, int) or value < 1):
                raise InvalidParameterError(name, value, "an integer >= 1")


@dataclass(frozen=True)
class RunRecord:
    """Everything one seed's run produced.

    Attributes:
        seed: The seed of the run.
        steps: One row per step, columns :data:`STEP_COLUMNS`.
        episodes: One row per episode (see :func:`episode_table`).
        q_tables: Q table at the end of each episode, shape
            ``(episodes, n_states, n_actions)``.
        exploit_policies: Action the exploit rule picks in each state at the
            end of each episode, shape ``(episodes, n_states)``.
    """

    seed: int
    steps: pd.DataFrame
    episodes: pd.DataFrame
    q_tables: NDArray[np.float64]
    exploit_policies: NDArray[np.int64]


def _spaces(env: gym.Env) -> tuple[int, int]:
    spaces = (env.observation_space, env.action_space)
    if not all(isinstance(space, gym.spaces.Discrete) for space in spaces):
        raise InvalidParameterError(
            "env", env, "an environment with Discrete observation and action spaces"
        )
    return int(env.observation_space.n), int(env.action_space.n)  # type: ignore[attr-defined]


def _play_episode(
    agent: TabularAgent, env: gym.Env, episode: int, seed: int | None, budget: float
) -> list[tuple[Any, ...]]:
    state, _ = env.reset(seed=seed)
    rows: list[tuple[Any, ...]] = []
    done = False
    while not done:
        epsilon = agent.epsilon
        choice = agent.select_action(int(state))
        next_state, reward, terminated, truncated, info = env.step(choice.action)
        agent.update(
            Transition(int(state), choice.action, float(reward), int(next_state), terminated)
        )
        truncated = truncated or len(rows) + 1 >= budget
        time, distance = (
            info.get("time", math.nan),
            info.get("distance_to_goal", math.nan),
        )
        changed = bool(info.get("changed", False))
        rows.append(
            (
                *(episode, len(rows), int(state), choice.action, int(next_state)),
                *(float(reward), choice.draw, choice.explored, epsilon, float(time)),
                *(float(distance), bool(terminated), bool(truncated), changed),
            )
        )
        state, done = next_state, terminated or truncated
    agent.end_episode()
    return rows


def train(experiment: Experiment, seed: int) -> RunRecord:
    """Train one agent for ``experiment.episodes`` episodes with ``seed``."""
    env = experiment.make_env()
    n_states, n_actions = _spaces(env)
    agent = experiment.make_agent(n_states, n_actions, seed=seed)
    left = experiment.total_steps if experiment.total_steps is not None else math.inf
    rows: list[tuple[Any, ...]] = []
    q_tables, policies = [], []
    for episode in range(experiment.episodes):
        if left <= 0:
            break
        budget = min(left, experiment.max_episode_steps or math.inf)
        episode_rows = _play_episode(agent, env, episode, seed if episode == 0 else None, budget)
        rows.extend(episode_rows)
        left -= len(episode_rows)
        q_tables.append(agent.q_table)
        policies.append(agent.exploit_policy())
    steps = pd.DataFrame(rows, columns=list(STEP_COLUMNS))
    return RunRecord(seed, steps, episode_table(steps), np.array(q_tables), np.array(policies))


def episode_table(steps: pd.DataFrame) -> pd.DataFrame:
    """Per-episode summary of per-step records.

    Columns: ``episode``, ``start_state``, ``final_state``, ``steps``,
    ``total_reward``, ``reached_goal`` (the episode terminated),
    ``mean_random_value``, ``epsilon``, ``total_time`` (in s),
    ``final_distance_to_goal`` and ``changed`` (the environment had changed).
    """
    groups = steps.groupby("episode", sort=True)
    return pd.DataFrame(
        {
            "start_state": groups["state"].first(),
            "final_state": groups["next_state"].last(),
            "steps": groups.size(),
            "total_reward": groups["reward"].sum(),
            "reached_goal": groups["terminated"].last(),
            "mean_random_value": groups["random_value"].mean(),
            "epsilon": groups["epsilon"].first(),
            "total_time": groups["time"].last(),
            "final_distance_to_goal": groups["distance_to_goal"].last(),
            "changed": groups["changed"].first(),
        }
    ).reset_index()


def _train_star(arguments: tuple[Experiment, int]) -> RunRecord:
    return train(*arguments)


def train_seeds(
    experiment: Experiment,
    seeds: Sequence[int],
    *,
    processes: int = 1,
    progress: bool | None = None,
    description: str = "seeds",
) -> list[RunRecord]:
    """Train one run per seed, in ``processes`` worker processes.

    Args:
        experiment: What to train.
        seeds: The seeds, one run each; the result keeps their order.
        processes: Worker processes (1 runs in this process).
        progress: Show a tqdm bar; ``None`` shows it when stderr is a terminal.
        description: Label of the progress bar.

    Returns:
        One :class:`RunRecord` per seed, identical for any ``processes``.
    """
    if not isinstance(processes, int) or processes < 1:
        raise InvalidParameterError("processes", processes, "an integer >= 1")
    show = sys.stderr.isatty() if progress is None else progress
    jobs = [(experiment, int(seed)) for seed in seeds]
    with tqdm(total=len(jobs), desc=description, disable=not show) as bar:
        if processes == 1 or len(jobs) <= 1:
            return [_advance(bar, train(*job)) for job in jobs]
        with multiprocessing.Pool(min(processes, len(jobs))) as pool:
            return [_advance(bar, r) for r in pool.imap(_train_star, jobs)]


def _advance(bar: tqdm, record: RunRecord) -> RunRecord:
    bar.update(1)
    return record
