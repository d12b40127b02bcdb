"""Tests of zmpq.plots.learning: the figures are written as PNG files."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from zmpq.learning.paper import episode_statistics, paper_experiment
from zmpq.learning.runner import train
from zmpq.plots.learning import (
    plot_comparison,
    plot_episodes,
    plot_reward_curves,
    plot_seed_statistics,
)

PNG = b"\x89PNG\r\n\x1a\n"


def test_figures_are_png_files(tmp_path: Path) -> None:
    record = train(paper_experiment("I", episodes=4), seed=0)
    table = pd.DataFrame(
        {
            "method": ["a", "b", "a", "b"],
            "metric": [
                "cumulative_reward",
                "cumulative_reward",
                "recovery",
                "recovery",
            ],
            "estimate": [1.0, 2.0, 3.0, 4.0],
            "low": [0.5, 1.5, 2.0, 3.0],
            "high": [1.5, 2.5, 4.0, 5.0],
        }
    )
    paths = [
        plot_episodes(record.steps, record.episodes, tmp_path / "episodes.png"),
        plot_seed_statistics(episode_statistics([record]), tmp_path / "sub" / "seeds.png"),
        plot_comparison(table, tmp_path / "compare.png"),
        plot_reward_curves(
            pd.DataFrame(
                {
                    "method": ["a", "a"],
                    "step": [1, 2],
                    "mean": [0.0, 1.0],
                    "low": [0.0, 0.5],
                    "high": [0.0, 1.5],
                }
            ),
            tmp_path / "curves.png",
        ),
    ]
    for path in paths:
        assert path.read_bytes()[:8] == PNG
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "compare.png",
        "curves.png",
        "episodes.png",
        "sub",
    ]
