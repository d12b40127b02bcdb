"""Top-view figures are sized to the aspect ratio of what they show."""

from __future__ import annotations

import numpy as np

from zmpq.plots.layout import top_view_figure


def test_long_walk_gets_a_short_figure_and_a_square_one_a_tall_figure() -> None:
    long_walk, _ = top_view_figure(np.array([[0.0, -0.1], [4.0, 0.1]]), pad=0.1)
    square, _ = top_view_figure(np.array([[0.0, 0.0], [1.0, 1.0]]), pad=0.1)
    assert long_walk.get_figheight() < square.get_figheight()
    assert square.get_figheight() <= 9.0  # clipped, whatever the data


def test_non_finite_points_are_ignored() -> None:
    _, ax = top_view_figure(np.array([[0.0, 0.0], [1.0, 0.5], [np.nan, 2.0]]), pad=0.0)
    assert ax.get_xlim() == (0.0, 1.0)
    assert ax.get_ylim() == (0.0, 0.5)
