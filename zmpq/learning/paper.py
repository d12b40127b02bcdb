"""The paper's three cases on the joint-angle task, and what to measure in them.

========  ==============  ==============  ===========================================
Case      Actions (deg)   Draw range      The paper's claim
========  ==============  ==============  ===========================================
I         0, +1           (0, 1)          reaches the goal (after 36 or 12 episodes)
II        0, +1           (0.4, 0.6)      stuck between start and goal, never reaches
III       -1, +1          (0, 1)          reaches the goal fast (8 episodes)
========  ==============  ==============  ===========================================

Every case uses the paper's numbers (Q = 0 initially, learning rate 0.9,
epsilon 0.5 decayed by 0.98 per episode, reward alpha 0.9); how its ambiguities
are resolved is documented in ``docs/paper.md``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import partial

import numpy as np
import pandas as pd

from zmpq.exceptions import UnknownChoiceError
from zmpq.learning.envs.joint_angle import JointAngleEnv
from zmpq.learning.exploration import Exploration
from zmpq.learning.forgetting_q_learning import PAPER_SETTINGS, ForgettingQLearning
from zmpq.learning.runner import Experiment, RunRecord
from zmpq.learning.statistics import mean_interval, proportion_interval


@dataclass(frozen=True)
class PaperCase:
    """One of the paper's cases.

    Attributes:
        name: ``"I"``, ``"II"`` or ``"III"``.
        actions_deg: Angle increment of each action, in degrees.
        draw_range: Range of the random number compared with epsilon.
        claim: What the paper reports.
    """

    name: str
    actions_deg: tuple[float, ...]
    draw_range: tuple[float, float]
    claim: str


CASES = {
    "I": PaperCase("I", (0.0, 1.0), (0.0, 1.0), "reaches the goal"),
    "II": PaperCase("II", (0.0, 1.0), (0.4, 0.6), "never reaches the goal"),
    "III": PaperCase("III", (-1.0, 1.0), (0.0, 1.0), "reaches the goal fast"),
}
"""The paper's cases by name."""


@dataclass(frozen=True)
class PaperSetup:
    """The choices the paper leaves open, with the defaults used here.

    Attributes:
        reading: Which comparison of the draw with epsilon explores.
        exploit: ``"most-chosen"`` (the paper) or ``"argmax-q"``.
        gamma: Discount; the paper gives none. Below
            :math:`1 - e^{-\\alpha}` (0.59) reaching the goal is optimal.
        start_deg: Start angle, in degrees.
        goal_deg: Goal angle, in degrees.
        max_steps: Iterations after which an episode is cut, a failure.
        value_forgetting: Value-forgetting factor (1: none, as in the paper).
        reward: ``"paper"`` or ``"step-cost"``.
    """

    reading: str = "explore-below-epsilon"
    exploit: str = "most-chosen"
    gamma: float = 0.5
    start_deg: float = 0.0
    goal_deg: float = 10.0
    max_steps: int = 200
    value_forgetting: float = 1.0
    reward: str = "paper"


def paper_case(name: str) -> PaperCase:
    """The case called ``name``.

    Raises:
        UnknownChoiceError: ``name`` is not I, II or III.
    """
    if name not in CASES:
        raise UnknownChoiceError("paper case", name, CASES)
    return CASES[name]


def _env_factory(case: PaperCase, setup: PaperSetup) -> partial[JointAngleEnv]:
    return partial(
        JointAngleEnv,
        start_deg=setup.start_deg,
        goal_deg=setup.goal_deg,
        actions_deg=case.actions_deg,
        reward=setup.reward,
        max_steps=setup.max_steps,
    )


def paper_env(name: str, setup: PaperSetup | None = None) -> JointAngleEnv:
    """The joint-angle task of one case."""
    return _env_factory(paper_case(name), setup if setup is not None else PaperSetup())()


def shortest_steps(setup: PaperSetup | None = None) -> int:
    """Iterations of the shortest path from start to goal (1-degree actions)."""
    setup = setup if setup is not None else PaperSetup()
    return round(abs(setup.goal_deg - setup.start_deg))


def paper_experiment(name: str, episodes: int = 100, setup: PaperSetup | None = None) -> Experiment:
    """The experiment of one case: the joint-angle task and forgetting Q-learning."""
    case, setup = paper_case(name), setup if setup is not None else PaperSetup()
    exploration = Exploration(case.draw_range, setup.reading, setup.exploit)
    settings = replace(PAPER_SETTINGS, gamma=setup.gamma, exploration=exploration)
    return Experiment(
        make_env=_env_factory(case, setup),
        make_agent=partial(
            ForgettingQLearning,
            settings=settings,
            value_forgetting=setup.value_forgetting,
        ),
        episodes=episodes,
    )


def episodes_to_learn(reached: np.ndarray) -> float:
    """First episode from which every later episode reaches the goal (NaN: never)."""
    if reached.size == 0 or not reached[-1]:
        return float("nan")
    misses = np.flatnonzero(~reached)
    return float(misses[-1] + 1 if misses.size else 0)


def seed_summary(
    records: list[RunRecord], late_episodes: int = 20, shortest_steps: int = 10
) -> pd.DataFrame:
    """One row per seed: how often, how early and for how long the goal is reached.

    Columns: ``seed``, ``episodes_reaching``, ``first_reaching_episode``,
    ``last_reaching_episode`` (NaN: never), ``first_shortest_episode`` (first
    episode reaching the goal in ``shortest_steps`` iterations, the shortest
    path; NaN: never), ``late_reach_fraction`` (over the last
    ``late_episodes`` episodes), ``episodes_to_learn`` (first episode from
    which all reach, NaN: never) and ``mean_iterations``.
    """
    rows = []
    for record in records:
        reached = record.episodes["reached_goal"].to_numpy(dtype=bool)
        shortest = reached & (record.episodes["steps"].to_numpy() <= shortest_steps)
        hits, direct = np.flatnonzero(reached), np.flatnonzero(shortest)
        rows.append(
            {
                "seed": record.seed,
                "episodes_reaching": int(reached.sum()),
                "first_reaching_episode": float(hits[0]) if hits.size else np.nan,
                "last_reaching_episode": float(hits[-1]) if hits.size else np.nan,
                "first_shortest_episode": float(direct[0]) if direct.size else np.nan,
                "late_reach_fraction": float(reached[-late_episodes:].mean()),
                "episodes_to_learn": episodes_to_learn(reached),
                "mean_iterations": float(record.episodes["steps"].mean()),
            }
        )
    return pd.DataFrame(rows)


def summary_statistics(summary: pd.DataFrame) -> pd.DataFrame:
    """Mean and 95% interval over seeds of each column of :func:`seed_summary`.

    ``episodes_to_learn`` and the reaching episodes are averaged over the seeds
    where they exist; ``samples`` says how many.
    """
    rows = []
    for column in summary.columns.drop("seed"):
        interval = mean_interval(summary[column].to_numpy(dtype=float))
        rows.append({"quantity": column, **interval._asdict()})
    never = int(summary["episodes_to_learn"].isna().sum())
    interval = proportion_interval(never, len(summary))
    rows.append({"quantity": "fraction_never_learning", **interval._asdict()})
    return pd.DataFrame(rows)


def episode_statistics(records: list[RunRecord]) -> pd.DataFrame:
    """Per episode, over seeds: reach fraction and mean iterations, reward, draw."""
    episodes = pd.concat([r.episodes.assign(seed=r.seed) for r in records])
    rows = []
    for episode, group in episodes.groupby("episode", sort=True):
        reach = proportion_interval(int(group["reached_goal"].sum()), len(group))
        iterations = mean_interval(group["steps"])
        reward = mean_interval(group["total_reward"])
        rows.append(
            {
                "episode": episode,
                "epsilon": float(group["epsilon"].iloc[0]),
                "reach_fraction": reach.estimate,
                "reach_low": reach.low,
                "reach_high": reach.high,
                "mean_iterations": iterations.estimate,
                "iterations_low": iterations.low,
                "iterations_high": iterations.high,
                "mean_total_reward": reward.estimate,
                "total_reward_low": reward.low,
                "total_reward_high": reward.high,
                "mean_random_value": float(group["mean_random_value"].mean()),
            }
        )
    return pd.DataFrame(rows)
