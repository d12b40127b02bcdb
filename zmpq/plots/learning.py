"""Per-episode figures of tabular learning runs and of method comparisons."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import pandas as pd


def plot_episodes(steps: pd.DataFrame, episodes: pd.DataFrame, path: str | Path) -> Path:
    """The paper's per-episode plots of one run, as one PNG.

    Panels: start and final state, the random values (dots) and their mean,
    final distance to goal, total reward, total time (in s) and epsilon.
    """
    figure, axes = plt.subplots(3, 2, figsize=(11, 9), sharex=True)
    number = episodes["episode"] + 1
    axes[0, 0].plot(number, episodes["start_state"], "o-", ms=3, label="start state")
    axes[0, 0].plot(number, episodes["final_state"], "s-", ms=3, label="next (final) state")
    axes[0, 0].set_ylabel("state")
    axes[0, 0].legend()
    axes[0, 1].plot(steps["episode"] + 1, steps["random_value"], ".", ms=1, alpha=0.3)
    axes[0, 1].plot(number, episodes["mean_random_value"], "k-", label="mean")
    axes[0, 1].set_ylabel("random value")
    axes[0, 1].legend()
    panels = [
        (axes[1, 0], "final_distance_to_goal", "distance to goal"),
        (axes[1, 1], "total_reward", "total reward"),
        (axes[2, 0], "total_time", "total time (s)"),
        (axes[2, 1], "epsilon", "epsilon"),
    ]
    for axis, column, label in panels:
        axis.plot(number, episodes[column], "o-", ms=3)
        axis.set_ylabel(label)
    for axis in axes[2]:
        axis.set_xlabel("episode")
    figure.tight_layout()
    return _save(figure, path)


def plot_seed_statistics(statistics: pd.DataFrame, path: str | Path) -> Path:
    """Reach fraction and mean iterations per episode over seeds, with 95% CIs."""
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    number = statistics["episode"] + 1
    top.plot(number, statistics["reach_fraction"], "o-", ms=3)
    top.fill_between(number, statistics["reach_low"], statistics["reach_high"], alpha=0.3)
    top.set_ylabel("fraction of seeds reaching the goal")
    bottom.plot(number, statistics["mean_iterations"], "o-", ms=3)
    bottom.fill_between(
        number, statistics["iterations_low"], statistics["iterations_high"], alpha=0.3
    )
    bottom.set_ylabel("iterations")
    bottom.set_xlabel("episode")
    figure.tight_layout()
    return _save(figure, path)


def plot_comparison(table: pd.DataFrame, path: str | Path) -> Path:
    """One bar panel per metric, one bar per method, with 95% CI error bars.

    ``table`` has columns ``method``, ``metric``, ``estimate``, ``low``, ``high``.
    """
    metrics = list(dict.fromkeys(table["metric"]))
    figure, axes = plt.subplots(1, len(metrics), figsize=(4.5 * len(metrics), 4.5), squeeze=False)
    for axis, metric in zip(axes[0], metrics, strict=True):
        rows = table[table["metric"] == metric]
        errors = [rows["estimate"] - rows["low"], rows["high"] - rows["estimate"]]
        axis.bar(range(len(rows)), rows["estimate"], yerr=errors, capsize=4)
        axis.set_xticks(range(len(rows)), rows["method"], rotation=35, ha="right")
        axis.set_title(metric.replace("_", " "))
    figure.tight_layout()
    return _save(figure, path)


def plot_reward_curves(curves: pd.DataFrame, path: str | Path) -> Path:
    """Cumulative reward against steps, one line and 95% band per method.

    ``curves`` has columns ``method``, ``step``, ``mean``, ``low``, ``high``.
    """
    figure, axis = plt.subplots(figsize=(9, 5.5))
    for method, curve in curves.groupby("method", sort=False):
        axis.plot(curve["step"], curve["mean"], label=str(method))
        axis.fill_between(curve["step"], curve["low"], curve["high"], alpha=0.2)
    axis.set_xlabel("time steps")
    axis.set_ylabel("cumulative reward")
    axis.legend()
    figure.tight_layout()
    return _save(figure, path)


def _save(figure: plt.Figure, path: str | Path) -> Path:
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    temporary = target.with_name(f".{target.name}.tmp.png")
    figure.savefig(temporary, dpi=110)
    plt.close(figure)
    temporary.replace(target)
    return target
