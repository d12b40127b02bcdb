"""The learning layer: twelve joint modules adjust the gait on top of the stabilizer.

One tabular Q-learning agent per leg joint (:class:`JointModule`, grouped in a
:class:`JointModuleLayer`) moves its joint's gait offset; the stabilizer gets
the offsets through :class:`~zmpq.stabilizer.gait_offsets.GaitOffsets`. This
package imports the control stack below it; nothing below imports it.
"""

from zmpq.joint_modules.joint_module import JointModule
from zmpq.joint_modules.layer import JointModuleLayer
from zmpq.joint_modules.scenarios import SCENARIOS, Scenario
from zmpq.joint_modules.settings import (
    LEARNERS,
    MissingZmpStateError,
    ModuleSettings,
    TrialSettings,
)
from zmpq.joint_modules.training import METHODS, LearningConfig, TrainingRun, train, train_many

__all__ = [
    "LEARNERS",
    "METHODS",
    "SCENARIOS",
    "JointModule",
    "JointModuleLayer",
    "LearningConfig",
    "MissingZmpStateError",
    "ModuleSettings",
    "Scenario",
    "TrainingRun",
    "TrialSettings",
    "train",
    "train_many",
]
