"""Figure layout shared by the plots: top views sized to what they show."""

from __future__ import annotations

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from numpy.typing import NDArray

WIDTH = 10.0
"""Width of a top-view figure, in inches."""


def top_view_figure(points_in_world: NDArray, pad: float = 0.15) -> tuple[Figure, Axes]:
    """A figure whose height follows the aspect ratio of a top view.

    Args:
        points_in_world: ``(n, 2)`` ground points the view must show, in m.
        pad: Margin around them, in m.

    Returns:
        The figure and its axes, equal aspect, legend room on the right.
    """
    finite = points_in_world[np.isfinite(points_in_world).all(axis=1)]
    low, high = finite.min(axis=0) - pad, finite.max(axis=0) + pad
    span = high - low  # [m]
    plot_width = 0.78 * WIDTH  # [in] the rest holds the legend
    height = float(np.clip(plot_width * span[1] / span[0], 1.2, 8.0)) + 1.0
    figure = Figure(figsize=(WIDTH, height), layout="constrained")
    ax = figure.add_subplot(1, 1, 1)
    ax.set_xlim(low[0], high[0])
    ax.set_ylim(low[1], high[1])
    ax.set_aspect("equal", adjustable="box")
    return figure, ax


def legend_outside(ax: Axes) -> None:
    """Put the legend to the right of the axes, where it hides no data."""
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, borderaxespad=0.0)
