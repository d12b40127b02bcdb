"""Gymnasium environments with Discrete spaces for the tabular learners."""

from zmpq.learning.envs.joint_angle import JointAngleEnv
from zmpq.learning.envs.mazes import GridMaze, blocking_maze, shortcut_maze

__all__ = ["GridMaze", "JointAngleEnv", "blocking_maze", "shortcut_maze"]
