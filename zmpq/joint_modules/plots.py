"""PNG plots of training runs, with the episode of the environment change marked."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from zmpq.joint_modules.training import TrainingRun

PLOTS = ("reward", "zmp", "epsilon", "offsets")
"""Stems of the plots written by :func:`plot_runs`."""


def _save(figure: plt.Figure, path: Path) -> None:
    figure.tight_layout()
    tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp.png")
    figure.savefig(tmp, dpi=110)
    plt.close(figure)
    os.replace(tmp, path)


def _mark_change(axes: plt.Axes, change_episode: int) -> None:
    axes.axvline(change_episode + 1, color="crimson", linestyle="--", label="change")


def _per_episode(runs: Sequence[TrainingRun], column: str) -> pd.DataFrame:
    return pd.DataFrame({run.seed: run.episodes[column].to_numpy() for run in runs})


def _band(axes: plt.Axes, values: pd.DataFrame, label: str, scale: float = 1.0) -> None:
    episodes = np.arange(1, len(values) + 1)
    mean = values.mean(axis=1).to_numpy() * scale
    axes.plot(episodes, mean, label=label)
    if values.shape[1] > 1:
        low = values.min(axis=1).to_numpy() * scale
        high = values.max(axis=1).to_numpy() * scale
        axes.fill_between(episodes, low, high, alpha=0.2)


def plot_runs(
    runs: Sequence[TrainingRun], change_episode: int, directory: str | Path
) -> dict[str, Path]:
    """Reward, ZMP gap and margin, epsilon and offsets per episode (mean and range over seeds).

    Returns:
        The PNG paths keyed by :data:`PLOTS`.
    """
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    paths = {stem: out / f"{stem}.png" for stem in PLOTS}
    figure, axes = plt.subplots(figsize=(7, 4))
    _band(axes, _per_episode(runs, "mean_reward"), "mean reward per decision")
    _finish(axes, change_episode, "reward", "reward per episode")
    _save(figure, paths["reward"])
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    _band(top, _per_episode(runs, "mean_gap_m"), "mean ZMP distance to centre", 1000.0)
    _finish(top, change_episode, "distance, mm", "ZMP distance to the polygon centre")
    _band(bottom, _per_episode(runs, "min_margin_m"), "least ZMP margin", 1000.0)
    _finish(bottom, change_episode, "margin, mm", "least margin of the measured ZMP")
    _save(figure, paths["zmp"])
    figure, axes = plt.subplots(figsize=(7, 4))
    _band(axes, _per_episode(runs, "epsilon"), "epsilon")
    _finish(axes, change_episode, "epsilon", "exploration rate")
    _save(figure, paths["epsilon"])
    figure, axes = plt.subplots(figsize=(8, 5))
    names = runs[0].module_names
    for index, name in enumerate(names):
        axes.plot(
            np.arange(1, len(runs[0].episodes) + 1),
            _per_episode(runs, f"offset_{name}_deg").mean(axis=1),
            label=name,
            color=f"C{index % (len(names) // 2)}",
            linestyle="-" if index < len(names) // 2 else "--",
        )
    _finish(axes, change_episode, "offset at episode end, deg", "module offsets (mean over seeds)")
    axes.legend(fontsize=6, ncol=3)
    _save(figure, paths["offsets"])
    return paths


def _finish(axes: plt.Axes, change_episode: int, ylabel: str, title: str) -> None:
    _mark_change(axes, change_episode)
    axes.set_xlabel("episode")
    axes.set_ylabel(ylabel)
    axes.set_title(title)
    axes.grid(alpha=0.3)
    axes.legend(fontsize=7)
