r"""One learning episode: a fixed-length standing trial split into decision steps.

The plant starts at the reference posture, the modules with the offsets of
the previous episode (zero with ``TrialSettings.reset_offsets``), which
blend in from zero over ``ramp_time`` (smoothstep :math:`w = 3x^2 - 2x^3` of
the elapsed fraction :math:`x`). This ramp and one decision period only
observe the ZMP; then, every ``decision_period``, the modules whose turn it
is act (their offsets change, the stabilizer gets the new
:class:`~zmpq.stabilizer.gait_offsets.GaitOffsets`), the plant runs for the
period, and the rewards come from the mean measured ZMP :math:`\bar p` over
the period after its ``settle_time`` (each module's gap is set by
``ModuleSettings.reward_gap``). The step's own reward column is

.. math:: r = e^{-\alpha \lVert \bar p - p_c \rVert}

(0 and a terminal transition if the robot fell). With ``layer=None`` the same
trial runs with the fixed gait (no offsets, no learning).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from zmpq.biped import Biped
from zmpq.joint_modules.layer import JointModuleLayer
from zmpq.joint_modules.scenarios import Scenario
from zmpq.joint_modules.settings import TrialSettings
from zmpq.learning.exploration import Choice
from zmpq.plants.pinocchio_plant import PinocchioPlant
from zmpq.stabilizer.gait_offsets import GaitOffsets
from zmpq.stabilizer.settings import StabilizerSettings
from zmpq.stabilizer.stabilizer import Stabilizer
from zmpq.support import SupportPolygon
from zmpq.walk_plan import WalkPlan

STANCE = ("left", "right")
MODULE_FIELDS = (
    "state",
    "acted",
    "action",
    "offset_deg",
    "reward",
    "next_state",
    "draw",
    "explored",
)
"""Per-module columns of the transition table (``action`` and ``draw`` are
empty for a module that held its offset)."""


@dataclass(frozen=True)
class Window:
    """What the plant did over one decision period.

    Attributes:
        zmp_in_world: Mean measured ZMP after the settle time, in m (NaN if
            the robot fell before).
        mean_distance: Mean over every tick of the distance from the measured
            ZMP to the polygon centre, in m.
        min_margin: Least signed margin of the measured ZMP in the polygon, in m.
        fell: Whether the robot fell during the period.
    """

    zmp_in_world: NDArray
    mean_distance: float
    min_margin: float
    fell: bool


@dataclass(frozen=True)
class EpisodeResult:
    """Records of one episode.

    Attributes:
        transitions: One row per decision step; global columns then a column
            group per module (two-level columns ``(group, field)``).
        summary: Scalars of the episode (see :func:`run_episode`).
    """

    transitions: pd.DataFrame
    summary: dict[str, Any]


class _Trial:
    """The plant, the stabilizer and the standing plan of one episode."""

    def __init__(
        self,
        biped: Biped,
        plant: PinocchioPlant,
        settings: TrialSettings,
        stabilizer_settings: StabilizerSettings | None,
    ) -> None:
        q = biped.reference_configuration()
        feet = biped.foot_placements(q)
        self.plant = plant
        self.stabilizer = Stabilizer(biped, stabilizer_settings)
        self.plan = WalkPlan.standing(
            biped.com(q),
            feet["left"].translation,
            feet["right"].translation,
            settings.duration + settings.dt,
            dt=settings.dt,
        )
        self.polygon = SupportPolygon.from_soles(
            [feet[side] for side in STANCE], biped.sole_length, biped.sole_width
        )
        self.settings = settings
        self.tick = 0

    def observe(self, offsets: GaitOffsets) -> Window:
        """The first period of an episode: blend ``offsets`` in over the ramp,
        then run one decision period; summarise the measured ZMP."""
        ramp = self.settings.ramp_ticks
        if ramp == 0:
            self.stabilizer.set_gait_offsets(offsets)
        ticks = ramp + self.settings.ticks_per_decision
        return self._run(ticks, ramp + self.settings.settle_ticks, offsets)

    def run(self) -> Window:
        """Run one decision period and summarise the measured ZMP."""
        return self._run(self.settings.ticks_per_decision, self.settings.settle_ticks, None)

    def _run(self, ticks: int, settle_ticks: int, ramp_to: GaitOffsets | None) -> Window:
        zmps = np.full((ticks, 2), np.nan)
        for row in range(len(zmps)):
            if ramp_to is not None and row < self.settings.ramp_ticks:
                self.stabilizer.set_gait_offsets(
                    _blend(ramp_to, (row + 1) / self.settings.ramp_ticks)
                )
            plant = self.plant
            solution = self.stabilizer.step(plant.q, plant.v, self.plan, self.tick, plant.contacts)
            plant.step(solution.tau, self.plan.dt)
            self.tick += 1
            zmps[row] = plant.measured_zmp()
            if plant.fall() is not None:
                break
        measured = np.isfinite(zmps).all(axis=1)
        finite, settled = zmps[measured], zmps[settle_ticks:]
        settled = settled[np.isfinite(settled).all(axis=1)]
        margins = [self.polygon.margin(zmp) for zmp in finite]
        fell = self.plant.fall() is not None
        distances = np.linalg.norm(finite - self.polygon.centroid, axis=1)
        return Window(
            settled.mean(axis=0) if len(settled) else np.full(2, np.nan),
            float(distances.mean()) if len(finite) else math.inf,
            min(margins) if margins else -math.inf,
            fell,
        )


def run_episode(
    biped: Biped,
    layer: JointModuleLayer | None,
    scenario: Scenario,
    episode: int,
    settings: TrialSettings,
    reward_alpha: float,
    stabilizer_settings: StabilizerSettings | None = None,
) -> EpisodeResult:
    """Run one episode, the modules learning as it goes.

    Summary keys: ``episode``, ``changed``, ``decisions``, ``total_reward``,
    ``mean_reward``, ``mean_gap_m`` (mean over every tick of the distance
    from the measured ZMP to the polygon centre, the first observation period
    included), ``min_margin_m``, ``fell``, ``epsilon`` (of the
    episode), ``qp_failures``, ``sim_time_s``, ``wall_time_s`` and
    ``offset_<module>_deg`` (offsets at the end).

    Args:
        biped: Robot (the controller's model).
        layer: The modules, or ``None`` for the fixed gait.
        scenario: Environment; decides the plant of ``episode``.
        episode: Episode index (from 0).
        settings: Timing of the trial.
        reward_alpha: :math:`\\alpha` of the reward, in 1/m.
        stabilizer_settings: Settings of the stabilizer.
    """
    start = time.perf_counter()
    trial = _Trial(
        biped, scenario.plant(biped, episode, settings.duration), settings, stabilizer_settings
    )
    centre = trial.polygon.centroid
    epsilon = layer.epsilon if layer is not None else 0.0
    if layer is not None and settings.reset_offsets:
        layer.reset()
    window = trial.observe(layer.gait_offsets() if layer is not None else GaitOffsets.zeros())
    windows = [window]
    rows: list[dict[tuple[str, str], Any]] = []
    states = layer.states(window.zmp_in_world, centre) if layer is not None else []
    for step in range(settings.decisions):
        if window.fell:
            break
        choices = layer.act(states) if layer is not None else []
        if layer is not None:
            trial.stabilizer.set_gait_offsets(layer.gait_offsets())
        window = trial.run()
        windows.append(window)
        gap = _gap(window, centre)
        reward = 0.0 if window.fell else math.exp(-reward_alpha * gap)
        row = _global_row(step, trial, window, gap, reward)
        if layer is not None:
            next_states = states if window.fell else layer.states(window.zmp_in_world, centre)
            rewards = layer.rewards(window.zmp_in_world, centre, window.fell)
            layer.learn(states, choices, rewards, next_states, window.fell)
            row.update(_module_columns(layer, states, choices, rewards, next_states))
            states = next_states
        rows.append(row)
    if layer is not None:
        layer.end_episode()
    summary = _summary(episode, scenario, layer, trial, windows, rows, epsilon)
    summary["wall_time_s"] = time.perf_counter() - start
    return EpisodeResult(_transition_frame(rows), summary)


def _blend(offsets: GaitOffsets, fraction: float) -> GaitOffsets:
    """``offsets`` scaled by the smoothstep of ``fraction`` in [0, 1]."""
    weight = fraction * fraction * (3.0 - 2.0 * fraction)
    return GaitOffsets(weight * offsets.angles, weight * offsets.com_shift_in_world)


def _gap(window: Window, centre: NDArray) -> float:
    if not np.isfinite(window.zmp_in_world).all():
        return math.inf
    return float(np.linalg.norm(window.zmp_in_world - centre))


def _global_row(
    step: int, trial: _Trial, window: Window, gap: float, reward: float
) -> dict[tuple[str, str], Any]:
    return {
        ("step", "index"): step,
        ("step", "time_s"): trial.tick * trial.settings.dt,
        ("zmp", "x_m"): float(window.zmp_in_world[0]),
        ("zmp", "y_m"): float(window.zmp_in_world[1]),
        ("zmp", "gap_m"): gap,
        ("zmp", "min_margin_m"): window.min_margin,
        ("step", "reward"): reward,
        ("step", "fell"): window.fell,
    }


def _module_columns(
    layer: JointModuleLayer,
    states: list[int],
    choices: list[Choice | None],
    rewards: list[float],
    next_states: list[int],
) -> dict[tuple[str, str], Any]:
    columns: dict[tuple[str, str], Any] = {}
    for module, state, choice, reward, next_state in zip(
        layer.modules, states, choices, rewards, next_states, strict=True
    ):
        values = (
            state,
            choice is not None,
            math.nan if choice is None else choice.action,
            module.offset_deg,
            reward,
            next_state,
            math.nan if choice is None else choice.draw,
            False if choice is None else choice.explored,
        )
        columns.update(
            {(module.name, name): v for name, v in zip(MODULE_FIELDS, values, strict=True)}
        )
    return columns


def _transition_frame(rows: list[dict[tuple[str, str], Any]]) -> pd.DataFrame:
    frame = pd.DataFrame(rows)
    if len(frame.columns):
        frame.columns = pd.MultiIndex.from_tuples(list(rows[0]))
    return frame


def _summary(
    episode: int,
    scenario: Scenario,
    layer: JointModuleLayer | None,
    trial: _Trial,
    windows: list[Window],
    rows: list[dict[tuple[str, str], Any]],
    epsilon: float,
) -> dict[str, Any]:
    gaps = [window.mean_distance for window in windows]
    rewards = [row[("step", "reward")] for row in rows]
    offsets = layer.offsets_deg() if layer is not None else np.zeros(12)
    names = trial.stabilizer.biped.module_names
    summary: dict[str, Any] = {
        "episode": episode,
        "changed": scenario.changed(episode),
        "decisions": len(rows),
        "total_reward": float(np.sum(rewards)),
        "mean_reward": float(np.mean(rewards)) if rewards else 0.0,
        "mean_gap_m": float(np.mean(gaps)),
        "min_margin_m": float(min(window.min_margin for window in windows)),
        "fell": any(window.fell for window in windows),
        "epsilon": epsilon,
        "qp_failures": trial.stabilizer.failures,
        "sim_time_s": trial.tick * trial.settings.dt,
    }
    summary.update({f"offset_{n}_deg": float(o) for n, o in zip(names, offsets, strict=True)})
    return summary
