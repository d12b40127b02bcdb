r"""The gait-adjustment layer: twelve joint modules taking turns on the gait offsets.

Independent learners that all step at once move the CoM by the sum of their
steps: with 1-degree actions the six pitch modules of Talos shift it by up to
26 mm in one decision, twice what a 10 kg payload does, and the ZMP
oscillates. By default (``ModuleSettings.acting = "one-per-axis"``) the
modules are grouped by the ZMP axis they observe (pitch joints: ``x``, roll
joints: ``y``, yaw joints: ``distance``) and, at decision :math:`k`, module
:math:`k \bmod n_g` of each group of :math:`n_g` modules acts while the others
hold their offsets, so one decision moves the CoM by at most one joint's
share on each axis (6.7 mm per degree for an ankle). The decision counter
runs on across episodes, so every module gets the same number of turns.
Only the modules that acted learn from a decision.
"""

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

    Every decision step all modules observe; the modules whose turn it is
    (:meth:`acting`) act and learn from the reward. The seeds of the twelve
    agents are drawn from ``seed`` through ``numpy.random.SeedSequence``, so
    one seed fixes the whole layer.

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
        self._groups = _turn_groups(self.modules, settings.acting)
        self.decision = 0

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

    def acting(self) -> list[bool]:
        """Whether each module (module order) acts at the current decision."""
        chosen = {group[self.decision % len(group)] for group in self._groups}
        return [index in chosen for index in range(len(self.modules))]

    def act(self, states: Sequence[int]) -> list[Choice | None]:
        """The acting modules choose an action and move their offset; ``None``
        for the modules that hold. Advances the decision counter."""
        acting = self.acting()
        self.decision += 1
        return [
            module.act(state) if acts else None
            for module, state, acts in zip(self.modules, states, acting, strict=True)
        ]

    def learn(
        self,
        states: Sequence[int],
        choices: Sequence[Choice | None],
        rewards: Sequence[float],
        next_states: Sequence[int],
        terminated: bool,
    ) -> None:
        """Update every module that acted from its reward."""
        for module, state, choice, reward, next_state in zip(
            self.modules, states, choices, rewards, next_states, strict=True
        ):
            if choice is not None:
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


def _turn_groups(modules: Sequence[JointModule], acting: str) -> list[list[int]]:
    """Indices of the modules that take turns, one group per module acting at once."""
    if acting == "all":
        return [[index] for index in range(len(modules))]
    if acting == "one":
        return [list(range(len(modules)))]
    groups: dict[str, list[int]] = {}
    for index, module in enumerate(modules):
        groups.setdefault(module.zmp_axis, []).append(index)
    return list(groups.values())
