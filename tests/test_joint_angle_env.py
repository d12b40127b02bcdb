"""Tests of zmpq.learning.envs.joint_angle."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from zmpq.exceptions import InvalidParameterError, UnknownChoiceError
from zmpq.learning.envs import JointAngleEnv


@pytest.mark.parametrize(
    "env",
    [
        JointAngleEnv(),
        JointAngleEnv(actions_deg=(-1.0, 1.0), reward="step-cost"),
        JointAngleEnv(goal_change_episode=2, new_goal_deg=-5.0, actions_deg=(-1.0, 1.0)),
    ],
)
def test_passes_the_gymnasium_env_checker(env: JointAngleEnv) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env, skip_render_check=True)


def test_states_are_one_degree_apart_from_start_to_goal() -> None:
    env = JointAngleEnv(start_deg=10.0, goal_deg=25.0)
    assert env.observation_space.n == 25 - 10 + 1
    assert [env.angle_of(s) for s in (0, 1, 15)] == [10.0, 11.0, 25.0]
    state, info = env.reset(seed=0)
    assert env.angle_of(int(state)) == 10.0 and info["distance_to_goal"] == 15.0


def test_paper_reward_is_exp_of_minus_alpha_times_the_gap() -> None:
    env = JointAngleEnv(start_deg=0.0, goal_deg=10.0, alpha=0.9)
    env.reset(seed=0)
    for k in range(1, 11):
        _, reward, terminated, truncated, info = env.step(1)
        assert math.isclose(reward, math.exp(-0.9 * (10 - k)), rel_tol=1e-15)
        assert info["distance_to_goal"] == 10 - k
    assert terminated and not truncated and reward == 1.0


def test_being_past_the_goal_is_not_rewarded_more_than_the_goal() -> None:
    # Start above the goal: the paper's exp(-alpha (goal - present)) would pay
    # exp(+1.8) > 1 here; the absolute gap pays what a gap of 2 below pays.
    above = JointAngleEnv(start_deg=6.0, goal_deg=4.0, actions_deg=(0.0, -1.0))
    below = JointAngleEnv(start_deg=2.0, goal_deg=4.0)
    above.reset(seed=0), below.reset(seed=0)
    past_goal, short_of_goal = above.step(0)[1], below.step(0)[1]
    assert past_goal == short_of_goal == math.exp(-0.9 * 2) < 1.0


def test_zero_action_stays_and_moves_are_clipped_to_the_grid() -> None:
    env = JointAngleEnv(goal_deg=3.0, actions_deg=(-1.0, 0.0, 1.0))
    state, _ = env.reset(seed=0)
    assert env.step(0)[0] == state  # -1 at the start edge
    assert env.step(1)[0] == state  # the 0 action
    assert env.step(2)[0] == state + 1


def test_truncates_after_max_steps_without_reaching_the_goal() -> None:
    env = JointAngleEnv(goal_deg=10.0, max_steps=7)
    env.reset(seed=0)
    flags = [env.step(0)[2:4] for _ in range(7)]
    assert flags[:-1] == [(False, False)] * 6 and flags[-1] == (False, True)


def test_step_cost_reward_counts_steps() -> None:
    env = JointAngleEnv(goal_deg=4.0, reward="step-cost")
    env.reset(seed=0)
    assert sum(env.step(1)[1] for _ in range(4)) == -4.0


def test_goal_changes_at_the_given_episode() -> None:
    env = JointAngleEnv(start_deg=10.0, goal_deg=20.0, goal_change_episode=3, new_goal_deg=0.0)
    goals = []
    for _ in range(5):
        goals.append(env.reset()[1]["goal_deg"])
    assert goals == [20.0, 20.0, 20.0, 0.0, 0.0]
    assert env.observation_space.n == 21


def test_time_is_steps_times_the_step_duration() -> None:
    env = JointAngleEnv(step_duration=0.02)
    env.reset(seed=0)
    for _ in range(3):
        info = env.step(0)[4]
    assert np.isclose(info["time"], 0.06)


def test_unknown_reward_lists_the_choices() -> None:
    with pytest.raises(UnknownChoiceError, match="paper, step-cost"):
        JointAngleEnv(reward="gaussian")


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"goal_deg": 10.5}, "goal_deg"),
        ({"goal_deg": 0.0}, "goal_deg"),
        ({"actions_deg": (0.5, 1.0)}, "actions_deg"),
        ({"actions_deg": ()}, "actions_deg"),
        ({"max_steps": 0}, "max_steps"),
        ({"step_deg": -1.0}, "step_deg"),
        ({"goal_change_episode": 2}, "goal_change_episode"),
    ],
)
def test_bad_parameters_are_rejected(kwargs: dict, name: str) -> None:
    with pytest.raises(InvalidParameterError, match=f"`{name}` must be"):
        JointAngleEnv(**kwargs)
