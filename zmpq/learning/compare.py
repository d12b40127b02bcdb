"""Forgetting Q-learning against plain Q-learning and Dyna-Q+ in changing tasks.

Each scenario changes once during a run:

* ``shifting-goal``: the joint-angle task from 10 degrees, actions -1 and +1
  degree, reward -1 per step (so the cumulative reward counts steps, which
  the paper's positive reward would not); the goal moves from 20 to 0 degrees
  at episode 50 of 100;
* ``blocking-maze`` and ``shortcut-maze``: Sutton and Barto's Examples 8.2 and
  8.3 (3000 steps changing at 1000, and 6000 steps changing at 3000).

Every method explores epsilon-greedily with argmax-Q exploitation, either with a
fixed epsilon of 0.1 or the paper's schedule (0.5, times 0.98 per episode).
Metrics per run, reported as means (or proportions) with 95% intervals over
seeds: the cumulative reward over the run, the episodes after the change until
the first episode that reaches the (new) goal within ``recovery_factor``
times the new shortest path, and the fraction of runs that never do.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from functools import partial

import gymnasium as gym
import numpy as np
import pandas as pd
from scipy import stats

from zmpq.exceptions import UnknownChoiceError
from zmpq.learning.agent import AgentSettings
from zmpq.learning.dyna_q_plus import DynaQPlus
from zmpq.learning.envs.joint_angle import JointAngleEnv
from zmpq.learning.envs.mazes import blocking_maze, shortcut_maze
from zmpq.learning.forgetting_q_learning import ForgettingQLearning
from zmpq.learning.q_learning import QLearning
from zmpq.learning.runner import AgentFactory, Experiment, RunRecord, train_seeds
from zmpq.learning.statistics import mean_interval, proportion_interval

METRICS = ("cumulative_reward", "episodes_to_recover", "never_recovered")
"""The reported metrics."""


@dataclass(frozen=True)
class Scenario:
    """A task that changes once, and how long to train on it.

    Attributes:
        name: Scenario name.
        make_env: Builds the environment.
        episodes: Episodes per run (an upper bound when ``total_steps`` is set).
        total_steps: Steps per run (``None``: run all episodes).
        shortest_after_change: Steps of the shortest path once changed.
        gamma: Discount of every method.
        learning_rate: Learning rate of every method.
        planning_steps: Planning updates per step of Dyna-Q and Dyna-Q+.
        kappa: Exploration bonus weight of Dyna-Q+.
    """

    name: str
    make_env: Callable[[], gym.Env]
    episodes: int
    total_steps: int | None
    shortest_after_change: int
    gamma: float = 0.95
    learning_rate: float = 1.0
    planning_steps: int = 10
    kappa: float = 1e-3


SCENARIOS = {
    "shifting-goal": Scenario(
        "shifting-goal",
        partial(
            JointAngleEnv, start_deg=10.0, goal_deg=20.0, actions_deg=(-1.0, 1.0),
            goal_change_episode=50, new_goal_deg=0.0, reward="step-cost",
        ),
        episodes=100, total_steps=None, shortest_after_change=10, learning_rate=0.9,
    ),
    "blocking-maze": Scenario(
        "blocking-maze", partial(blocking_maze), episodes=10_000, total_steps=3000,
        shortest_after_change=16,
    ),
    "shortcut-maze": Scenario(
        "shortcut-maze", partial(shortcut_maze), episodes=10_000, total_steps=6000,
        shortest_after_change=10, planning_steps=50,
    ),
}  # fmt: skip
"""The comparison scenarios by name."""

FIXED_EPSILON = 0.1
"""Exploration rate of the fixed-epsilon methods."""


def scenario(name: str) -> Scenario:
    """The scenario called ``name``.

    Raises:
        UnknownChoiceError: Unknown name.
    """
    if name not in SCENARIOS:
        raise UnknownChoiceError("comparison environment", name, SCENARIOS)
    return SCENARIOS[name]


def methods(task: Scenario, value_forgetting: float = 0.95) -> dict[str, AgentFactory]:
    """Agent factories of the compared methods, by name."""
    fixed = AgentSettings(learning_rate=task.learning_rate, gamma=task.gamma, epsilon=FIXED_EPSILON)
    schedule = replace(fixed, epsilon=0.5, epsilon_decay=0.98)
    forgetting = partial(ForgettingQLearning, value_forgetting=value_forgetting)
    dyna = partial(DynaQPlus, settings=fixed, planning_steps=task.planning_steps)
    return {
        "Q-learning": partial(QLearning, settings=fixed),
        "Q-learning, paper schedule": partial(QLearning, settings=schedule),
        "forgetting Q": partial(forgetting, settings=fixed),
        "forgetting Q, paper schedule": partial(forgetting, settings=schedule),
        "Dyna-Q": partial(dyna, kappa=0.0),
        "Dyna-Q+": partial(dyna, kappa=task.kappa),
    }


def episodes_to_recover(record: RunRecord, within_steps: int) -> float:
    """Episodes after the change until one reaches the goal within ``within_steps``.

    Counted from the first episode that starts in the changed task (0 when that
    very episode succeeds); NaN if no episode does.
    """
    episodes = record.episodes
    changed = episodes.index[episodes["changed"].to_numpy(dtype=bool)]
    if changed.size == 0:
        return math.nan
    after = episodes.loc[changed[0] :]
    success = (after["reached_goal"] & (after["steps"] <= within_steps)).to_numpy()
    return float(np.argmax(success)) if success.any() else math.nan


def run_metrics(
    records: list[RunRecord], task: Scenario, recovery_factor: float = 1.5
) -> pd.DataFrame:
    """Per-run metrics: seed, cumulative reward, episodes to recover."""
    within = math.ceil(recovery_factor * task.shortest_after_change)
    return pd.DataFrame(
        {
            "seed": [r.seed for r in records],
            "cumulative_reward": [float(r.steps["reward"].sum()) for r in records],
            "episodes_to_recover": [episodes_to_recover(r, within) for r in records],
        }
    )


def reward_curve(records: list[RunRecord], level: float = 0.95) -> pd.DataFrame:
    """Cumulative reward against the step index over the run, mean and interval.

    Runs of different lengths are cut to the shortest. Columns: ``step``,
    ``mean``, ``low``, ``high``.
    """
    length = min(len(r.steps) for r in records)
    cumulative = np.array([r.steps["reward"].to_numpy()[:length].cumsum() for r in records])
    mean = cumulative.mean(axis=0)
    if len(records) > 1:
        half = (
            stats.t.ppf((1 + level) / 2, len(records) - 1)
            * cumulative.std(axis=0, ddof=1)
            / np.sqrt(len(records))
        )
    else:
        half = np.zeros(length)
    return pd.DataFrame(
        {
            "step": np.arange(1, length + 1),
            "mean": mean,
            "low": mean - half,
            "high": mean + half,
        }
    )


def summarise(metrics: pd.DataFrame, method: str) -> list[dict[str, object]]:
    """Rows ``method, metric, estimate, low, high, samples`` of one method."""
    rows = []
    for metric in ("cumulative_reward", "episodes_to_recover"):
        interval = mean_interval(metrics[metric].to_numpy(dtype=float))
        rows.append({"method": method, "metric": metric, **interval._asdict()})
    never = int(metrics["episodes_to_recover"].isna().sum())
    interval = proportion_interval(never, len(metrics))
    rows.append({"method": method, "metric": "never_recovered", **interval._asdict()})
    return rows


@dataclass(frozen=True)
class Comparison:
    """What :func:`compare` measured.

    Attributes:
        table: ``method, metric, estimate, low, high, samples``.
        runs: Per-run metrics of every method (with a ``method`` column).
        curves: Cumulative reward per step of every method (see
            :func:`reward_curve`, with a ``method`` column).
    """

    table: pd.DataFrame
    runs: pd.DataFrame
    curves: pd.DataFrame


def compare(
    name: str,
    seeds: range | list[int],
    *,
    processes: int = 1,
    progress: bool | None = None,
    value_forgetting: float = 0.95,
) -> Comparison:
    """Run every method on a scenario over ``seeds``."""
    task = scenario(name)
    rows: list[dict[str, object]] = []
    runs, curves = [], []
    for method, make_agent in methods(task, value_forgetting).items():
        experiment = Experiment(task.make_env, make_agent, task.episodes, task.total_steps)
        records = train_seeds(
            experiment,
            seeds,
            processes=processes,
            progress=progress,
            description=method,
        )
        metrics = run_metrics(records, task)
        rows.extend(summarise(metrics, method))
        runs.append(metrics.assign(method=method))
        curves.append(reward_curve(records).assign(method=method))
    return Comparison(
        pd.DataFrame(rows),
        pd.concat(runs, ignore_index=True),
        pd.concat(curves, ignore_index=True),
    )


def format_table(table: pd.DataFrame) -> str:
    """The table with one line per method: ``estimate [low, high]`` per metric."""
    bounds = zip(table["estimate"], table["low"], table["high"], strict=True)
    cells = table.assign(text=[f"{e:.4g} [{lo:.4g}, {hi:.4g}]" for e, lo, hi in bounds])
    wide = cells.pivot(index="method", columns="metric", values="text")
    order = list(dict.fromkeys(table["method"]))
    return wide.loc[order, list(METRICS)].to_string()
