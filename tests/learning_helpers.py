"""A minimal training loop for the agent tests, independent of zmpq.learning.runner."""

from __future__ import annotations

import gymnasium as gym

from zmpq.learning import TabularAgent, Transition


def play(agent: TabularAgent, env: gym.Env, episodes: int, seed: int = 0) -> list[int]:
    """Train ``agent`` for ``episodes`` episodes; return each episode's length."""
    lengths = []
    for episode in range(episodes):
        state, _ = env.reset(seed=seed if episode == 0 else None)
        steps, done = 0, False
        while not done:
            choice = agent.select_action(int(state))
            next_state, reward, terminated, truncated, _ = env.step(choice.action)
            agent.update(
                Transition(
                    int(state),
                    choice.action,
                    float(reward),
                    int(next_state),
                    terminated,
                )
            )
            state, steps, done = next_state, steps + 1, terminated or truncated
        agent.end_episode()
        lengths.append(steps)
    return lengths
