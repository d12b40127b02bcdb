"""Plots of a planned walk (PNG, matplotlib's Agg canvas, no global state).

- :func:`plot_zmp_and_com`: ZMP reference, planned ZMP and CoM along x and y
  over time, the single-support phases shaded;
- :func:`plot_footprints`: the footprints seen from above with the ZMP
  reference, the planned ZMP and the CoM paths.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Polygon
from numpy.typing import NDArray

from zmpq.footsteps import Footstep
from zmpq.plots.layout import legend_outside, top_view_figure
from zmpq.walk_plan import WalkPlan

PHASE_COLORS = {"left": "tab:blue", "right": "tab:red"}


def save_figure(figure: Figure, path: str | Path) -> Path:
    """Write ``figure`` as a PNG through a temporary file and a rename."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    FigureCanvasAgg(figure)
    handle, temporary = tempfile.mkstemp(dir=target.parent, suffix=".png.tmp")
    os.close(handle)
    try:
        figure.savefig(temporary, format="png", dpi=120)
        os.replace(temporary, target)
    finally:
        if os.path.exists(temporary):
            os.remove(temporary)
    return target


def zmp_and_com_figure(plan: WalkPlan) -> Figure:
    """Figure of x and y over time: ZMP reference, planned ZMP, CoM."""
    figure = Figure(figsize=(10, 6), layout="constrained")
    axes = figure.subplots(2, 1, sharex=True)
    for axis_index, (ax, label) in enumerate(zip(axes, "xy", strict=True)):
        _shade_single_support(ax, plan)
        ax.plot(plan.time, plan.zmp_reference[:, axis_index], "k--", lw=1.2, label="ZMP reference")
        ax.plot(
            plan.time, plan.zmp_planned[:, axis_index], "tab:orange", lw=1.2, label="planned ZMP"
        )
        ax.plot(plan.time, plan.com_position[:, axis_index], "tab:green", lw=1.8, label="CoM")
        ax.set_ylabel(f"{label} (m)")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper left", ncols=3)
    axes[-1].set_xlabel("time (s)")
    axes[0].set_title("Planned walk: ZMP and CoM (shaded: single support, blue left, red right)")
    return figure


def _shade_single_support(ax: object, plan: WalkPlan) -> None:
    contact = plan.contact
    edges = np.flatnonzero(contact[1:] != contact[:-1]) + 1
    starts = np.concatenate([[0], edges])
    ends = np.concatenate([edges, [len(contact)]])
    for start, end in zip(starts, ends, strict=True):
        phase = str(contact[start])
        if phase in PHASE_COLORS:
            ax.axvspan(  # type: ignore[attr-defined]
                plan.time[start],
                plan.time[end - 1] + plan.dt,
                color=PHASE_COLORS[phase],
                alpha=0.08,
            )


def footprints(plan: WalkPlan) -> list[Footstep]:
    """The distinct placements where each foot stands during the plan."""
    found: list[Footstep] = []
    for side in ("left", "right"):
        foot = plan.foot(side)
        on_ground = np.array([side in plan.support_sides(i) for i in range(len(plan))])
        keys = np.column_stack([foot.position[:, :2], foot.yaw])[on_ground].round(6)
        for key in np.unique(keys, axis=0):
            found.append(Footstep(side, np.array([key[0], key[1], 0.0]), float(key[2])))
    return found


def footprints_figure(plan: WalkPlan, sole_length: float, sole_width: float) -> Figure:
    """Top view: sole rectangles, ZMP reference, planned ZMP and CoM paths.

    Args:
        plan: The walk plan.
        sole_length: Sole length, in m.
        sole_width: Sole width, in m.
    """
    points = np.vstack([plan.left_foot.position[:, :2], plan.right_foot.position[:, :2]])
    figure, ax = top_view_figure(points, pad=max(sole_length, sole_width))
    for step in footprints(plan):
        corners: NDArray = step.corners(sole_length, sole_width)
        ax.add_patch(
            Polygon(corners, closed=True, fill=True, alpha=0.15, color=PHASE_COLORS[step.side])
        )
        ax.add_patch(Polygon(corners, closed=True, fill=False, color=PHASE_COLORS[step.side]))
    ax.plot(*plan.zmp_reference.T, "k--", lw=1.0, label="ZMP reference")
    ax.plot(*plan.zmp_planned.T, color="tab:orange", lw=1.2, label="planned ZMP")
    ax.plot(*plan.com_position[:, :2].T, color="tab:green", lw=1.8, label="CoM")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(alpha=0.3)
    legend_outside(ax)
    ax.set_title("Footprints seen from above (blue left, red right)")
    return figure


def plot_zmp_and_com(plan: WalkPlan, path: str | Path) -> Path:
    """Save :func:`zmp_and_com_figure` as a PNG at ``path``."""
    return save_figure(zmp_and_com_figure(plan), path)


def plot_footprints(
    plan: WalkPlan, path: str | Path, sole_length: float, sole_width: float
) -> Path:
    """Save :func:`footprints_figure` as a PNG at ``path``."""
    return save_figure(footprints_figure(plan, sole_length, sole_width), path)
