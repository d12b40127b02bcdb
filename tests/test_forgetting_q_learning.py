"""Tests of zmpq.learning.forgetting_q_learning."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from learning_helpers import play

from zmpq.exceptions import InvalidParameterError
from zmpq.learning import (
    PAPER_SETTINGS,
    AgentSettings,
    Exploration,
    ForgettingQLearning,
    QLearning,
    Transition,
)
from zmpq.learning.envs import JointAngleEnv


@pytest.mark.parametrize("actions_deg", [(0.0, 1.0), (-1.0, 1.0)])
def test_factor_one_is_plain_q_learning_bit_for_bit(actions_deg: tuple) -> None:
    env_a, env_b = (
        JointAngleEnv(actions_deg=actions_deg),
        JointAngleEnv(actions_deg=actions_deg),
    )
    forgetting = ForgettingQLearning(11, 2, PAPER_SETTINGS, seed=7, value_forgetting=1.0)
    plain = QLearning(11, 2, PAPER_SETTINGS, seed=7)
    lengths_f = play(forgetting, env_a, episodes=60, seed=7)
    lengths_p = play(plain, env_b, episodes=60, seed=7)
    assert lengths_f == lengths_p
    assert np.array_equal(forgetting.q_table, plain.q_table)
    assert np.array_equal(forgetting.counts, plain.counts)
    assert forgetting.epsilon == plain.epsilon
    assert np.isclose(plain.epsilon, 0.5 * 0.98**60, rtol=1e-12)


def test_unvisited_pairs_decay_towards_the_default_visited_ones_do_not() -> None:
    factor, default, lr = 0.5, 0.2, PAPER_SETTINGS.learning_rate
    agent = ForgettingQLearning(2, 2, seed=0, value_forgetting=factor, forgetting_default=default)
    agent.update(Transition(0, 0, 1.0, 1, True))
    agent.update(Transition(0, 1, 2.0, 1, True))
    agent.end_episode()  # all of state 1 is unvisited: 0 -> default + f (0 - default)
    first = np.array([[lr * 1.0, lr * 2.0], [default * (1 - factor)] * 2])
    np.testing.assert_allclose(agent.q_table, first, rtol=0, atol=1e-15)
    agent.update(Transition(0, 1, 2.0, 1, True))
    agent.end_episode()  # (0, 0) and state 1 now forgotten, (0, 1) learned again
    q00 = default + factor * (lr * 1.0 - default)
    q01 = lr * 2.0 + lr * (2.0 - lr * 2.0)
    q1 = default + factor * (default * (1 - factor) - default)
    np.testing.assert_allclose(agent.q_table, [[q00, q01], [q1, q1]], rtol=0, atol=1e-15)


def test_repeated_forgetting_is_geometric() -> None:
    factor, default = 0.9, -1.0
    agent = ForgettingQLearning(1, 1, value_forgetting=factor, forgetting_default=default)
    agent.update(Transition(0, 0, 3.0, 0, True))
    agent.end_episode()  # visited in this episode: kept
    start = agent.q_table[0, 0]
    assert start == PAPER_SETTINGS.learning_rate * 3.0
    for _ in range(25):
        agent.end_episode()
    expected = default + factor**25 * (start - default)
    assert np.isclose(agent.q_table[0, 0], expected, rtol=1e-12)


def test_paper_settings_are_the_papers_numbers() -> None:
    agent = ForgettingQLearning(3, 2)
    assert agent.settings.learning_rate == 0.9
    assert agent.settings.epsilon == 0.5
    assert agent.settings.epsilon_decay == 0.98
    assert agent.settings.exploration.exploit == "most-chosen"
    assert agent.value_forgetting == 1.0 and agent.forgetting_default == 0.0


@pytest.mark.parametrize("factor", [0.0, -0.5, 1.01, float("nan")])
def test_bad_forgetting_factor_is_rejected(factor: float) -> None:
    with pytest.raises(InvalidParameterError, match="`value_forgetting` must be in"):
        ForgettingQLearning(2, 2, value_forgetting=factor)


def test_bad_forgetting_default_is_rejected() -> None:
    with pytest.raises(InvalidParameterError, match="`forgetting_default` must be a finite"):
        ForgettingQLearning(2, 2, forgetting_default=float("inf"))


@settings(max_examples=15, deadline=None)
@given(
    seed=st.integers(0, 2**31),
    learning_rate=st.floats(0.05, 1.0),
    gamma=st.floats(0.0, 0.99),
    epsilon=st.floats(0.0, 1.0),
    decay=st.floats(0.5, 1.0),
)
def test_factor_one_matches_q_learning_for_any_settings(
    seed: int, learning_rate: float, gamma: float, epsilon: float, decay: float
) -> None:
    settings = AgentSettings(learning_rate, gamma, epsilon, decay, Exploration.paper())
    forgetting = ForgettingQLearning(6, 2, settings, seed=seed, value_forgetting=1.0)
    plain = QLearning(6, 2, settings, seed=seed)
    env_a, env_b = (
        JointAngleEnv(goal_deg=5.0, max_steps=30),
        JointAngleEnv(goal_deg=5.0, max_steps=30),
    )
    assert play(forgetting, env_a, 8, seed=seed) == play(plain, env_b, 8, seed=seed)
    assert np.array_equal(forgetting.q_table, plain.q_table)
