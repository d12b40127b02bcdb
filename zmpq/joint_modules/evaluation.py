r"""Evaluation: the fixed gait against plain and forgetting Q-learning modules, over seeds.

Per run (one method, one seed) the metrics are, with :math:`c` the change
episode and :math:`w` = ``window`` episodes:

* ``gap_before_mm`` / ``gap_after_mm``: mean ZMP distance to the polygon
  centre over the last :math:`w` episodes before the change / of the run;
* ``margin_before_mm`` / ``margin_after_mm``: the least measured-ZMP margin
  over the same episodes;
* ``falls``: episodes that ended in a fall (whole run);
* ``recovery_episodes``: episodes after the change until the mean gap of
  :math:`w` consecutive episodes first comes back within ``tolerance`` (m) of
  the gap before the change; runs that never recover count the episodes left
  (censored) and are also counted in ``recovered`` = 0.

Each metric is reported as the mean over seeds with a 95% confidence
interval :math:`\bar x \pm t_{0.975, n-1}\, s / \sqrt{n}` (Student's t).
The fixed gait does not depend on the seed (the scenarios are deterministic),
so it is simulated once and its interval has zero width.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, replace
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from scipy import stats

from zmpq.joint_modules.training import METHODS, LearningConfig, TrainingRun, train_many

METRICS = (
    "gap_before_mm",
    "gap_after_mm",
    "margin_before_mm",
    "margin_after_mm",
    "falls",
    "recovery_episodes",
    "recovered",
)
"""Columns of the per-run metrics."""


@dataclass(frozen=True)
class Evaluation:
    """What :func:`evaluate` measured.

    Attributes:
        metrics: One row per (method, seed), columns :data:`METRICS`.
        table: Per method and metric: ``mean``, ``ci_low``, ``ci_high``.
        curves: Mean gap per episode (mm), one column per method.
        change_episode: Episode of the environment change.
    """

    metrics: pd.DataFrame
    table: pd.DataFrame
    curves: pd.DataFrame
    change_episode: int


def run_metrics(
    episodes: pd.DataFrame, change_episode: int, window: int, tolerance: float
) -> dict[str, float]:
    """The metrics of one run from its per-episode summary (see the module docstring)."""
    gaps = episodes["mean_gap_m"].to_numpy()
    margins = episodes["min_margin_m"].to_numpy()
    before = slice(max(change_episode - window, 0), change_episode)
    after = slice(max(len(gaps) - window, change_episode), len(gaps))
    level = float(np.mean(gaps[before]))
    recovery, recovered = len(gaps) - change_episode, 0.0
    for start in range(change_episode, len(gaps) - window + 1):
        if np.mean(gaps[start : start + window]) <= level + tolerance:
            recovery, recovered = start - change_episode, 1.0
            break
    return {
        "gap_before_mm": 1000.0 * level,
        "gap_after_mm": 1000.0 * float(np.mean(gaps[after])),
        "margin_before_mm": 1000.0 * float(np.min(margins[before])),
        "margin_after_mm": 1000.0 * float(np.min(margins[after])),
        "falls": float(episodes["fell"].sum()),
        "recovery_episodes": float(recovery),
        "recovered": recovered,
    }


def confidence_interval(values: np.ndarray, level: float = 0.95) -> tuple[float, float, float]:
    """Mean and Student-t confidence interval of ``values``."""
    mean = float(np.mean(values))
    if len(values) < 2 or float(np.std(values)) == 0.0:
        return mean, mean, mean
    half = (
        float(stats.t.ppf(0.5 + level / 2, len(values) - 1))
        * float(np.std(values, ddof=1))
        / math.sqrt(len(values))
    )
    return mean, mean - half, mean + half


def evaluate(
    config: LearningConfig,
    seeds: int,
    processes: int = 1,
    window: int = 5,
    tolerance: float = 0.001,
    show_progress: bool | None = None,
) -> Evaluation:
    """Train every method of :data:`METHODS` on ``config`` over ``seeds`` seeds and compare.

    Args:
        config: The run (its ``method`` is replaced by each method in turn).
        seeds: Number of seeds (0 .. seeds - 1) of each learning method.
        processes: Parallel processes.
        window: Episodes averaged before and after the change, and for recovery.
        tolerance: Gap above the pre-change level still counted as recovered, in m.
        show_progress: Progress bar (default: when stderr is a terminal).
    """
    jobs = [(replace(config, method="fixed"), 0)]
    jobs += [(replace(config, method=m), s) for m in METHODS[1:] for s in range(seeds)]
    runs = train_many(jobs, processes, show_progress)
    change = config.scenario.change_episode
    rows, curves = [], {}
    for method in METHODS:
        chosen = [run for run in runs if run.method == method]
        if method == "fixed":
            chosen = [replace(chosen[0], seed=seed) for seed in range(seeds)]
        for run in chosen:
            rows.append(
                {
                    "method": method,
                    "seed": run.seed,
                    **run_metrics(run.episodes, change, window, tolerance),
                }
            )
        curves[method] = 1000.0 * _mean_gap_curve(chosen)
    metrics = pd.DataFrame(rows)
    return Evaluation(metrics, summary_table(metrics), pd.DataFrame(curves), change)


def _mean_gap_curve(runs: list[TrainingRun]) -> np.ndarray:
    return np.mean([run.episodes["mean_gap_m"].to_numpy() for run in runs], axis=0)


def summary_table(metrics: pd.DataFrame) -> pd.DataFrame:
    """Mean and 95% interval of each metric per method (rows: method, metric)."""
    rows = []
    for method, group in metrics.groupby("method", sort=False):
        for metric in METRICS:
            mean, low, high = confidence_interval(group[metric].to_numpy())
            rows.append(
                {"method": method, "metric": metric, "mean": mean, "ci_low": low, "ci_high": high}
            )
    return pd.DataFrame(rows)


def format_table(table: pd.DataFrame) -> str:
    """The summary table as text: one row per metric, one column per method."""
    methods = list(dict.fromkeys(table["method"]))
    lines = [f"{'metric':<20}" + "".join(f"{m:>26}" for m in methods)]
    for metric in METRICS:
        cells = []
        for method in methods:
            row = table[(table["method"] == method) & (table["metric"] == metric)].iloc[0]
            cells.append(f"{row['mean']:8.2f} [{row['ci_low']:7.2f}, {row['ci_high']:7.2f}]")
        lines.append(f"{metric:<20}" + "".join(f"{c:>26}" for c in cells))
    return "\n".join(lines)


def save_evaluation(evaluation: Evaluation, directory: str | Path) -> dict[str, Path]:
    """Write the metrics and table (CSV) and the comparison plot (PNG) atomically."""
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    paths = {
        "metrics": out / "evaluation_runs.csv",
        "table": out / "evaluation.csv",
        "curves": out / "evaluation_curves.csv",
        "plot": out / "evaluation.png",
    }
    for key, frame in (
        ("metrics", evaluation.metrics),
        ("table", evaluation.table),
        ("curves", evaluation.curves),
    ):
        tmp = paths[key].with_name(f".{paths[key].name}.{os.getpid()}.tmp")
        frame.to_csv(tmp, index=key == "curves", index_label="episode")
        os.replace(tmp, paths[key])
    _plot(evaluation, paths["plot"])
    return paths


def _plot(evaluation: Evaluation, path: Path) -> None:
    figure, (left, right) = plt.subplots(1, 2, figsize=(11, 4))
    episodes = np.arange(1, len(evaluation.curves) + 1)
    for method in evaluation.curves.columns:
        left.plot(episodes, evaluation.curves[method], label=method)
    left.axvline(evaluation.change_episode + 1, color="crimson", linestyle="--", label="change")
    left.set(
        xlabel="episode",
        ylabel="mean ZMP distance to centre, mm",
        title="gap per episode (mean over seeds)",
    )
    left.legend(fontsize=7)
    table = evaluation.table
    methods = list(dict.fromkeys(table["method"]))
    for offset, metric in enumerate(("gap_before_mm", "gap_after_mm")):
        rows = table[table["metric"] == metric].set_index("method").loc[methods]
        x = np.arange(len(methods)) + 0.35 * offset
        error = [rows["mean"] - rows["ci_low"], rows["ci_high"] - rows["mean"]]
        right.bar(x, rows["mean"], 0.35, yerr=error, capsize=4, label=metric)
    right.set_xticks(np.arange(len(methods)) + 0.175, methods)
    right.set(ylabel="mm", title="ZMP distance to centre, 95% CI")
    right.legend(fontsize=7)
    figure.tight_layout()
    tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp.png")
    figure.savefig(tmp, dpi=110)
    plt.close(figure)
    os.replace(tmp, path)
