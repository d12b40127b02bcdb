"""Tests of zmpq.learning.paper: the paper's qualitative findings over 30 seeds.

The documented reading (docs/paper.md) is "explore when the draw is below
epsilon" with the paper's exploit rule, the most-chosen action. Under it
Case II livelocks on the 0-degree action once epsilon falls below the draw
range, and Case I keeps reaching the goal. Case III's claim does not hold
under the paper's exploit rule (the -1 action livelocks too); it holds with
argmax-Q. These tests pin what was measured.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from zmpq.exceptions import UnknownChoiceError
from zmpq.learning.paper import (
    CASES,
    PaperSetup,
    episodes_to_learn,
    paper_env,
    paper_experiment,
    seed_summary,
)
from zmpq.learning.runner import RunRecord, train_seeds

SEEDS = range(30)


def run(case: str, episodes: int = 100, **setup: object) -> list[RunRecord]:
    experiment = paper_experiment(case, episodes, PaperSetup(**setup))  # type: ignore[arg-type]
    return train_seeds(experiment, SEEDS, processes=2, progress=False)


@pytest.fixture(scope="module")
def case_one() -> list[RunRecord]:
    return run("I")


def test_case_two_livelocks_on_the_zero_action_once_exploration_dies() -> None:
    records = run("II", episodes=40)
    # Draws lie in (0.4, 0.6): from the first episode with epsilon < 0.4 on,
    # the agent never explores again.
    silent = math.ceil(math.log(0.4 / 0.5) / math.log(0.98))
    for record in records:
        episodes = record.episodes
        assert episodes["reached_goal"].iloc[:silent].any()
        late = episodes.iloc[silent:]
        assert not late["reached_goal"].any()
        assert (late["final_state"] < 10).all()  # at or after the start, short of it
        steps = record.steps[record.steps["episode"] >= silent]
        assert not steps["explored"].any()
        tail = steps.groupby("episode").tail(100)  # stuck: the 0-degree action only
        assert (tail["action"] == 0).all() and (tail["state"] == tail["next_state"]).all()


def test_the_other_reading_of_epsilon_does_not_livelock_in_case_two() -> None:
    # With "exploit when the draw is below epsilon", epsilon < 0.4 means
    # always exploring: a random walk that always reaches the goal.
    summary = seed_summary(run("II", episodes=40, reading="exploit-below-epsilon"))
    assert (summary["late_reach_fraction"] == 1.0).all()


def test_case_one_keeps_reaching_the_goal(case_one: list[RunRecord]) -> None:
    summary = seed_summary(case_one)
    assert (summary["episodes_reaching"] > 50).all()
    assert summary["late_reach_fraction"].mean() > 0.5
    assert (summary["last_reaching_episode"] >= 80).all()


def test_case_three_needs_argmax_q_to_reach_the_goal(case_one: list[RunRecord]) -> None:
    paper_rule = seed_summary(run("III"))
    argmax = seed_summary(run("III", exploit="argmax-q"))
    one = seed_summary(case_one)
    # Measured, contrary to the paper: with the most-chosen rule the -1 action
    # livelocks as the 0 action does, and Case III reaches less than Case I.
    assert paper_rule["late_reach_fraction"].mean() < one["late_reach_fraction"].mean()
    assert paper_rule["episodes_reaching"].mean() < one["episodes_reaching"].mean()
    # With argmax-Q every seed reaches the goal in every late episode.
    assert (argmax["late_reach_fraction"] == 1.0).all()


def test_episodes_to_learn_is_the_first_episode_of_the_final_streak() -> None:
    assert episodes_to_learn(np.array([False, True, False, True, True])) == 3
    assert episodes_to_learn(np.array([True, True])) == 0
    assert math.isnan(episodes_to_learn(np.array([True, False])))


def test_cases_use_the_papers_actions_and_draw_ranges() -> None:
    assert CASES["I"].actions_deg == CASES["II"].actions_deg == (0.0, 1.0)
    assert CASES["III"].actions_deg == (-1.0, 1.0)
    assert CASES["II"].draw_range == (0.4, 0.6) and CASES["I"].draw_range == (0.0, 1.0)
    agent = paper_experiment("II").make_agent(11, 2, seed=0)
    assert agent.settings.exploration.draw_range == (0.4, 0.6)
    assert (agent.settings.learning_rate, agent.settings.epsilon) == (0.9, 0.5)
    assert agent.settings.epsilon_decay == 0.98


def test_unknown_case_lists_the_cases() -> None:
    with pytest.raises(UnknownChoiceError, match="I, II, III"):
        paper_experiment("IV")


def optimal_actions(gamma: float, case: str = "I") -> np.ndarray:
    """Value iteration on the case's task, the env replayed as its own model."""
    env = paper_env(case)
    n_states, n_actions = int(env.observation_space.n), int(env.action_space.n)
    model = {}
    for state in range(n_states - 1):
        for action in range(n_actions):
            env.reset(seed=0)
            for _ in range(state):
                env.step(n_actions - 1)  # +1 degree
            next_state, reward, terminated, *_ = env.step(action)
            model[state, action] = (int(next_state), reward, terminated)
    values = np.zeros(n_states)
    for _ in range(200):  # gamma <= 0.6: converged to 1e-44
        q = np.array(
            [
                [r + (0.0 if done else gamma * values[s2]) for s2, r, done in
                 (model[s, a] for a in range(n_actions))]
                for s in range(n_states - 1)
            ]
        )  # fmt: skip
        values[:-1] = q.max(axis=1)
    return q.argmax(axis=1)


def test_the_positive_reward_makes_stopping_short_optimal_above_a_discount() -> None:
    # Staying one degree short forever is worth exp(-alpha) / (1 - gamma)
    # against 1 for stepping onto the goal: the goal is optimal only for
    # gamma < 1 - exp(-alpha) = 0.593, hence gamma = 0.5 by default.
    threshold = 1 - math.exp(-0.9)
    assert (optimal_actions(PaperSetup().gamma) == 1).all()
    assert (optimal_actions(threshold - 0.01) == 1).all()
    above = optimal_actions(threshold + 0.01)
    assert above[-1] == 0 and (above[:-1] == 1).all()
