"""Tabular reinforcement learning: the paper's forgetting Q-learning and baselines.

The learning layer sits on top of the control stack and imports nothing from it.
"""

from zmpq.learning.agent import AgentSettings, TabularAgent, Transition
from zmpq.learning.dyna_q_plus import DynaQPlus
from zmpq.learning.exploration import EXPLOIT_RULES, READINGS, Choice, Exploration
from zmpq.learning.forgetting_q_learning import PAPER_SETTINGS, ForgettingQLearning
from zmpq.learning.q_learning import QLearning

__all__ = [
    "EXPLOIT_RULES",
    "PAPER_SETTINGS",
    "READINGS",
    "AgentSettings",
    "Choice",
    "DynaQPlus",
    "Exploration",
    "ForgettingQLearning",
    "QLearning",
    "TabularAgent",
    "Transition",
]
