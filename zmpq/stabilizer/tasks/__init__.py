"""Weighted costs of the stabilizer QP, one class per module."""

from zmpq.stabilizer.tasks.com_task import CoMTask
from zmpq.stabilizer.tasks.force_regularization_task import ForceRegularizationTask
from zmpq.stabilizer.tasks.posture_task import PostureTask
from zmpq.stabilizer.tasks.swing_foot_task import SwingFootTask
from zmpq.stabilizer.tasks.task import Task
from zmpq.stabilizer.tasks.trunk_orientation_task import TrunkOrientationTask

__all__ = [
    "CoMTask",
    "ForceRegularizationTask",
    "PostureTask",
    "SwingFootTask",
    "Task",
    "TrunkOrientationTask",
]
