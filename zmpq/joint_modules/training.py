"""Training runs: many episodes of one method on one scenario, seeds in parallel processes.

A run is fully determined by its :class:`LearningConfig` and its seed: every
seed runs in one process from scratch (robot loaded, layer seeded through
``numpy.random.SeedSequence``), so the results are bit for bit the same
whatever the number of processes.
"""

from __future__ import annotations

import multiprocessing
import sys
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field, replace

import numpy as np
import pandas as pd
from numpy.typing import NDArray
from tqdm import tqdm

from zmpq.biped import Biped
from zmpq.exceptions import InvalidParameterError, UnknownChoiceError
from zmpq.joint_modules.layer import JointModuleLayer
from zmpq.joint_modules.scenarios import Scenario
from zmpq.joint_modules.settings import ModuleSettings, TrialSettings
from zmpq.joint_modules.trial import run_episode
from zmpq.stabilizer.settings import StabilizerSettings

METHODS = ("fixed", "plain", "forgetting")
"""What adjusts the gait: nothing (the fixed gait), plain or forgetting Q-learning modules."""


@dataclass(frozen=True)
class LearningConfig:
    """Everything a training run depends on, except its seed.

    Attributes:
        robot: Robot name or TOML path.
        scenario: The changing environment.
        episodes: Number of episodes.
        method: One of :data:`METHODS`.
        modules: Settings of the modules (their ``learner`` is set by ``method``).
        trial: Timing of each episode.
        stabilizer: Settings of the stabilizer.
    """

    robot: str
    scenario: Scenario
    episodes: int
    method: str = "forgetting"
    modules: ModuleSettings = field(default_factory=ModuleSettings)
    trial: TrialSettings = field(default_factory=TrialSettings)
    stabilizer: StabilizerSettings = field(default_factory=StabilizerSettings)

    def __post_init__(self) -> None:
        if self.method not in METHODS:
            raise UnknownChoiceError("method", self.method, METHODS)
        if isinstance(self.episodes, bool) or not isinstance(self.episodes, int):
            raise InvalidParameterError("episodes", self.episodes, "an integer >= 1")
        if self.episodes < 1:
            raise InvalidParameterError("episodes", self.episodes, "an integer >= 1")
        if self.scenario.change_episode >= self.episodes:
            raise InvalidParameterError(
                "change_episode",
                self.scenario.change_episode,
                f"less than the number of episodes ({self.episodes})",
            )


@dataclass(frozen=True)
class TrainingRun:
    """What one seed of a training run produced.

    Attributes:
        seed: The seed.
        method: The method.
        module_names: Names of the modules, in module order.
        episodes: One row per episode (the summary of :func:`run_episode`).
        transitions: Per episode, one row per decision step.
        q_tables: Per episode, the Q table of each module at its end
            (empty for the fixed gait).
    """

    seed: int
    method: str
    module_names: tuple[str, ...]
    episodes: pd.DataFrame
    transitions: list[pd.DataFrame]
    q_tables: list[dict[str, NDArray[np.float64]]]


def train(
    config: LearningConfig, seed: int, progress: Callable[[], None] | None = None
) -> TrainingRun:
    """Run every episode of ``config`` with ``seed``.

    Args:
        config: The run.
        seed: Seed of the modules.
        progress: Called after each episode (for a progress bar).
    """
    biped = Biped.load(config.robot)
    layer = None
    if config.method != "fixed":
        layer = JointModuleLayer(biped, replace(config.modules, learner=config.method), seed)
    summaries, transitions, q_tables = [], [], []
    for episode in range(config.episodes):
        result = run_episode(
            biped,
            layer,
            config.scenario,
            episode,
            config.trial,
            config.modules.reward_alpha,
            config.stabilizer,
        )
        summaries.append({"seed": seed, **result.summary})
        transitions.append(result.transitions)
        q_tables.append(
            {m.name: m.agent.q_table for m in layer.modules} if layer is not None else {}
        )
        if progress is not None:
            progress()
    return TrainingRun(
        seed, config.method, biped.module_names, pd.DataFrame(summaries), transitions, q_tables
    )


def _train_job(job: tuple[LearningConfig, int]) -> TrainingRun:
    return train(*job)


def train_many(
    jobs: Sequence[tuple[LearningConfig, int]],
    processes: int = 1,
    show_progress: bool | None = None,
) -> list[TrainingRun]:
    """Run ``(config, seed)`` jobs, in parallel processes if ``processes`` > 1.

    Results come back in the order of ``jobs`` and do not depend on
    ``processes``. The progress bar counts finished runs (default: shown
    when stderr is a terminal).
    """
    if isinstance(processes, bool) or not isinstance(processes, int) or processes < 1:
        raise InvalidParameterError("processes", processes, "an integer >= 1")
    show = sys.stderr.isatty() if show_progress is None else show_progress
    bar = tqdm(total=len(jobs), disable=not show, desc="learn", unit="run")
    runs: list[TrainingRun] = []
    if processes == 1:
        for job in jobs:
            runs.append(_train_job(job))
            bar.update()
    else:
        context = multiprocessing.get_context("spawn")
        with ProcessPoolExecutor(processes, mp_context=context) as pool:
            for run in pool.map(_train_job, jobs):
                runs.append(run)
                bar.update()
    bar.close()
    return runs
