"""Tests of zmpq.learning.dyna_q_plus."""

from __future__ import annotations

from functools import partial

import numpy as np
import pytest
from learning_helpers import play

from zmpq.exceptions import InvalidParameterError
from zmpq.learning import AgentSettings, DynaQPlus, QLearning, Transition
from zmpq.learning.compare import run_metrics, scenario, summarise
from zmpq.learning.envs import JointAngleEnv, blocking_maze
from zmpq.learning.runner import Experiment, train_seeds


def test_without_planning_it_is_q_learning_bit_for_bit() -> None:
    settings = AgentSettings(epsilon=0.3)
    dyna = DynaQPlus(11, 2, settings, seed=4, planning_steps=0)
    plain = QLearning(11, 2, settings, seed=4)
    assert play(dyna, JointAngleEnv(), 30, seed=4) == play(plain, JointAngleEnv(), 30, seed=4)
    assert np.array_equal(dyna.q_table, plain.q_table)


def test_planning_replays_the_model_by_hand() -> None:
    lr = 0.5
    agent = DynaQPlus(2, 1, AgentSettings(learning_rate=lr), planning_steps=2, kappa=0.0)
    agent.update(Transition(0, 0, 1.0, 1, True))
    q = lr * 1.0  # the real step
    for _ in range(2):  # the only known pair is replayed twice
        q += lr * (1.0 - q)
    assert agent.q_table[0, 0] == q


def test_the_bonus_makes_untried_actions_worth_trying() -> None:
    settings = AgentSettings(learning_rate=0.5, gamma=0.9)
    plus = DynaQPlus(1, 2, settings, planning_steps=20, kappa=0.1)
    plain = DynaQPlus(1, 2, settings, planning_steps=20, kappa=0.0)
    for agent in (plus, plain):
        for _ in range(5):
            agent.update(Transition(0, 0, 0.0, 0, False))
    assert plain.q_table[0, 1] == 0.0  # Dyna-Q never plans an untried action
    assert plus.q_table[0, 1] > 0.0


def test_dyna_q_plus_recovers_in_the_blocking_maze_and_beats_dyna_q() -> None:
    # Sutton and Barto, Figure 8.4: after the short path is blocked at step
    # 1000, Dyna-Q+ finds the new path sooner and collects more reward.
    task = scenario("blocking-maze")
    settings = AgentSettings(learning_rate=1.0, gamma=0.95, epsilon=0.1)
    results = {}
    for kappa in (0.0, task.kappa):
        agent = partial(DynaQPlus, settings=settings, planning_steps=10, kappa=kappa)
        experiment = Experiment(partial(blocking_maze), agent, 10_000, total_steps=3000)
        records = train_seeds(experiment, range(10), processes=2, progress=False)
        table = summarise(run_metrics(records, task), f"kappa {kappa}")
        results[kappa] = {row["metric"]: row for row in table}
        late = [r.steps["reward"].to_numpy()[2000:].sum() for r in records]
        results[kappa]["late_goals"] = min(late)
    plus, dyna = results[task.kappa], results[0.0]
    assert plus["never_recovered"]["estimate"] == 0.0
    assert plus["late_goals"] > 0  # every seed reaches the goal after the change
    assert plus["cumulative_reward"]["low"] > dyna["cumulative_reward"]["high"]


@pytest.mark.parametrize(("name", "value"), [("planning_steps", -1), ("planning_steps", 1.5)])
def test_bad_planning_steps_are_rejected(name: str, value: float) -> None:
    with pytest.raises(InvalidParameterError, match="`planning_steps` must be an integer"):
        DynaQPlus(2, 2, planning_steps=value)  # type: ignore[arg-type]


def test_negative_kappa_is_rejected() -> None:
    with pytest.raises(InvalidParameterError, match="`kappa` must be a finite number >= 0"):
        DynaQPlus(2, 2, kappa=-0.1)
