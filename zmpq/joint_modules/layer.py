"""The gait-adjustment layer: twelve joint modules acting together on the gait offsets."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from zmpq.biped import Biped
from zmpq.joint_modules.joint_module import JointModule, zmp_error
from zmpq.joint_modules.settings import ModuleSettings
from zmpq.learning.agent import Transition
from zmpq.learning.exploration import Choice
from zmpq.stabilizer.gait_offsets import GaitOffsets, com_shift_jacobian


class JointModuleLayer:
    """One :class:`JointModule` per leg joint, in module order, named as in the TOML.

    Every decision step all modules observe, act, and learn from the same
    reward. The seeds of the twelve agents are drawn from ``seed`` through
    ``numpy.random.SeedSequence``, so one seed fixes the whole layer.

    Args:
        biped: Robot whose ``module_names`` and joint axes name the modules.
        settings: Settings shared by every module.
        seed: Seed of the layer.
    """

    def __init__(self, biped: Biped, settings: ModuleSettings, seed: int) -> None:
        self.biped = biped
        self.settings = settings
        children = np.random.SeedSequence(seed).spawn(len(biped.module_names))
        axes = {joint.module: joint.axis for joint in biped.description.joints}
        self.modules = [
            JointModule(name, axes[name], settings, int(child.generate_state(1)[0]))
            for name, child in zip(biped.module_names, children, strict=True)
        ]
        self._shift_jacobian = com_shift_jacobian(biped)

    @property
    def names(self) -> tuple[str, ...]:
        """Module names, in module order."""
        return tuple(module.name for module in self.modules)

    @property
    def epsilon(self) -> float:
        """Exploration rate of the current episode (the same for every module)."""
        return self.modules[0].agent.epsilon

    def reset(self) -> None:
        """Start an episode: every offset back to zero."""
        for module in self.modules:
            module.reset()

    def states(self, zmp_in_world: NDArray, centre_in_world: NDArray) -> list[int]:
        """Each module's state for a measured ZMP and the polygon centre (m)."""
        return [
            module.state(zmp_error(module.zmp_axis, zmp_in_world, centre_in_world))
            for module in self.modules
        ]

    def rewards(self, zmp_in_world: NDArray, centre_in_world: NDArray, fell: bool) -> list[float]:
        """Each module's reward :math:`e^{-\\alpha g}` (0 after a fall).

        The gap :math:`g` and :math:`\\alpha` are set in
        :mod:`zmpq.joint_modules.settings`.
        """
        if fell or not np.isfinite(zmp_in_world).all():
            return [0.0] * len(self.modules)
        alpha = self.settings.reward_alpha
        if self.settings.reward_gap == "distance":
            gap = zmp_error("distance", zmp_in_world, centre_in_world)
            return [math.exp(-alpha * gap)] * len(self.modules)
        return [
            math.exp(-alpha * abs(zmp_error(m.zmp_axis, zmp_in_world, centre_in_world)))
            for m in self.modules
        ]

    def act(self, states: Sequence[int]) -> list[Choice]:
        """Every module chooses an action and moves its offset."""
        return [module.act(state) for module, state in zip(self.modules, states, strict=True)]

    def learn(
        self,
        states: Sequence[int],
        choices: Sequence[Choice],
        rewards: Sequence[float],
        next_states: Sequence[int],
        terminated: bool,
    ) -> None:
        """Update every module from its reward."""
        for module, state, choice, reward, next_state in zip(
            self.modules, states, choices, rewards, next_states, strict=True
        ):
            module.learn(Transition(state, choice.action, reward, next_state, terminated))

    def end_episode(self) -> None:
        """Close the episode of every module."""
        for module in self.modules:
            module.end_episode()

    def offsets_deg(self) -> NDArray[np.float64]:
        """Current offsets, in degrees, module order."""
        return np.array([module.offset_deg for module in self.modules])

    def gait_offsets(self) -> GaitOffsets:
        """The current offsets as the stabilizer's :class:`GaitOffsets`."""
        angles = np.radians(self.offsets_deg())
        return GaitOffsets.from_angles(self.biped, angles, shift_jacobian=self._shift_jacobian)
