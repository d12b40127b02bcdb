"""Tests of zmpq.learning.q_learning (and the TabularAgent base it relies on)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from learning_helpers import play

from zmpq.exceptions import InvalidParameterError
from zmpq.learning import AgentSettings, Exploration, QLearning, Transition
from zmpq.learning.envs import JointAngleEnv


def test_update_rule_on_a_hand_computed_example() -> None:
    lr, gamma = 0.9, 0.8
    agent = QLearning(3, 2, AgentSettings(learning_rate=lr, gamma=gamma))
    agent.update(Transition(0, 1, 1.0, 1, False))
    q01 = lr * 1.0  # Q starts at 0, so the target is the reward alone
    agent.update(Transition(1, 0, 0.5, 0, False))
    q10 = lr * (0.5 + gamma * q01)
    agent.update(Transition(0, 1, 2.0, 2, True))  # terminal: no bootstrap
    q01 = q01 + lr * (2.0 - q01)
    expected = np.zeros((3, 2))
    expected[0, 1], expected[1, 0] = q01, q10
    np.testing.assert_allclose(agent.q_table, expected, rtol=0, atol=1e-15)


def test_random_behaviour_learns_the_closed_form_optimal_values() -> None:
    # Step cost -1 on a chain: Q*(s, +1) = -(1 - gamma^d) / (1 - gamma), d the
    # distance to the goal, and Q*(s, 0) = -1 + gamma * V*(s).
    gamma, goal = 0.9, 6
    env = JointAngleEnv(goal_deg=goal, reward="step-cost", max_steps=100)
    settings = AgentSettings(learning_rate=0.9, gamma=gamma, epsilon=1.0)
    agent = QLearning(7, 2, settings, seed=1)
    play(agent, env, episodes=400)
    distance = goal - np.arange(goal)
    v_star = -(1 - gamma**distance) / (1 - gamma)
    np.testing.assert_allclose(agent.q_table[:goal, 1], v_star, atol=1e-9)
    np.testing.assert_allclose(agent.q_table[:goal, 0], -1 + gamma * v_star, atol=1e-9)
    assert (agent.greedy_policy()[:goal] == 1).all()


def test_epsilon_schedule_multiplies_after_each_episode() -> None:
    agent = QLearning(2, 2, AgentSettings(epsilon=0.5, epsilon_decay=0.98))
    for _ in range(10):
        agent.end_episode()
    assert agent.episode == 10
    assert math.isclose(agent.epsilon, 0.5 * 0.98**10, rel_tol=1e-12)


def test_same_seed_same_tables_bit_for_bit() -> None:
    def train(seed: int) -> tuple[np.ndarray, list[int]]:
        agent = QLearning(11, 2, AgentSettings(epsilon=0.3), seed=seed)
        lengths = play(agent, JointAngleEnv(), episodes=30, seed=seed)
        return agent.q_table, lengths

    (q_a, lengths_a), (q_b, lengths_b), (q_c, _) = train(4), train(4), train(5)
    assert np.array_equal(q_a, q_b) and lengths_a == lengths_b
    assert not np.array_equal(q_a, q_c)


def test_action_counts_follow_selections() -> None:
    agent = QLearning(1, 3, AgentSettings(epsilon=1.0), seed=2)
    actions = [agent.select_action(0).action for _ in range(50)]
    np.testing.assert_array_equal(agent.counts[0], np.bincount(actions, minlength=3))


def test_exploit_policy_follows_the_exploit_rule() -> None:
    settings = AgentSettings(epsilon=1.0, exploration=Exploration.paper())
    agent = QLearning(2, 3, settings, seed=3)
    for _ in range(20):
        agent.select_action(0)
    agent.update(Transition(0, int(np.argmin(agent.counts[0])), 5.0, 1, True))
    assert agent.exploit_policy()[0] == np.argmax(agent.counts[0])
    assert agent.greedy_policy()[0] == np.argmin(agent.counts[0])


@pytest.mark.parametrize(
    ("name", "value"),
    [
        ("learning_rate", 0.0),
        ("learning_rate", 1.5),
        ("gamma", -0.1),
        ("gamma", 1.01),
        ("epsilon", 1.5),
        ("epsilon", float("nan")),
        ("epsilon_decay", 0.0),
        ("epsilon_decay", 1.2),
    ],
)
def test_out_of_range_settings_are_rejected(name: str, value: float) -> None:
    with pytest.raises(InvalidParameterError, match=f"`{name}` must be in") as error:
        AgentSettings(**{name: value})
    assert error.value.name == name


@pytest.mark.parametrize(("n_states", "n_actions"), [(0, 2), (3, 0), (2.5, 2)])
def test_bad_table_sizes_are_rejected(n_states: int, n_actions: int) -> None:
    with pytest.raises(InvalidParameterError, match="an integer >= 1"):
        QLearning(n_states, n_actions)


def test_non_finite_reward_is_rejected() -> None:
    with pytest.raises(InvalidParameterError, match="`reward` must be a finite"):
        QLearning(2, 2).update(Transition(0, 0, float("inf"), 1, False))


def test_an_optimistic_start_fills_the_table_and_rejects_nan() -> None:
    agent = QLearning(3, 2, AgentSettings(learning_rate=0.5, gamma=0.3))
    agent.start_values_at(1.0)
    np.testing.assert_array_equal(agent.q_table, np.ones((3, 2)))
    agent.update(Transition(0, 1, 0.2, 2, False))  # learning moves from the start value
    assert agent.q_table[0, 1] == pytest.approx(1.0 + 0.5 * (0.2 + 0.3 * 1.0 - 1.0))
    with pytest.raises(InvalidParameterError, match="initial value"):
        agent.start_values_at(math.nan)
