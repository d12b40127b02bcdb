"""Plots of a simulated walk (PNG through matplotlib's Agg canvas).

- ``zmp.png``: commanded and measured ZMP along x and y over time, inside the
  extent of the support polygon;
- ``top_view.png``: footprints seen from above with the CoM and ZMP paths;
- ``margin.png``: support-polygon margin of the commanded and measured ZMP;
- ``qp_time.png``: histogram of the QP solve times.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pandas as pd
import pinocchio as pin
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Polygon

from zmpq.plots.layout import legend_outside, top_view_figure
from zmpq.support import sole_corners
from zmpq.walk_plan import WalkPlan


def plot_walk(
    log: pd.DataFrame,
    plan: WalkPlan,
    sole_length: float,
    sole_width: float,
    out_dir: str | Path,
) -> dict[str, Path]:
    """Write the four PNG plots of a run into ``out_dir``.

    Args:
        log: The log of :func:`zmpq.simulation.simulate`.
        plan: The plan that was tracked (for the footprints).
        sole_length: Sole length, in m.
        sole_width: Sole width, in m.
        out_dir: Output directory (created if missing).

    Returns:
        Paths keyed ``"zmp"``, ``"top_view"``, ``"margin"``, ``"qp_time"``.
    """
    directory = Path(out_dir)
    directory.mkdir(parents=True, exist_ok=True)
    figures = {
        "zmp": _zmp_figure(log),
        "top_view": _top_view_figure(log, plan, sole_length, sole_width),
        "margin": _margin_figure(log),
        "qp_time": _qp_time_figure(log),
    }
    return {name: _save(figure, directory / f"{name}.png") for name, figure in figures.items()}


def _save(figure: Figure, path: Path) -> Path:
    FigureCanvasAgg(figure)
    tmp = path.with_name(f".{path.stem}.tmp.png")
    figure.savefig(tmp, dpi=110)
    os.replace(tmp, path)
    return path


def _zmp_figure(log: pd.DataFrame) -> Figure:
    figure = Figure(figsize=(10, 6), layout="constrained")
    time = log["time_s"]
    for row, axis in enumerate("xy"):
        ax = figure.add_subplot(2, 1, row + 1)
        ax.fill_between(
            time,
            log[f"support_{axis}_min_m"],
            log[f"support_{axis}_max_m"],
            color="0.85",
            label="support polygon extent",
        )
        ax.plot(time, log[f"zmp_planned_{axis}_m"], "k:", lw=1, label="planned")
        ax.plot(time, log[f"zmp_commanded_{axis}_m"], lw=1.2, label="commanded (QP)")
        ax.plot(time, log[f"zmp_measured_{axis}_m"], "--", lw=1, label="measured (plant)")
        ax.set_ylabel(f"ZMP {axis} [m]")
        ax.grid(alpha=0.3)
    ax.set_xlabel("time [s]")
    ax.legend(loc="best", fontsize=8)
    return figure


def _top_view_figure(
    log: pd.DataFrame, plan: WalkPlan, sole_length: float, sole_width: float
) -> Figure:
    points = np.vstack([plan.left_foot.position[:, :2], plan.right_foot.position[:, :2]])
    figure, ax = top_view_figure(points, pad=max(sole_length, sole_width))
    colors = {"left": "tab:blue", "right": "tab:red"}
    for side in ("left", "right"):
        foot = plan.foot(side)
        down = np.array([side in plan.support_sides(i) for i in range(len(plan))])
        starts = np.flatnonzero(down & ~np.r_[False, down[:-1]])
        for i in starts:
            placement = pin.SE3(pin.utils.rpyToMatrix(0.0, 0.0, foot.yaw[i]), foot.position[i])
            corners = sole_corners(placement, sole_length, sole_width)
            ax.add_patch(Polygon(corners, closed=True, fill=False, color=colors[side]))
    ax.plot(log["com_x_m"], log["com_y_m"], "k-", lw=1, label="CoM")
    ax.plot(log["zmp_commanded_x_m"], log["zmp_commanded_y_m"], lw=0.8, label="commanded ZMP")
    ax.plot(log["zmp_measured_x_m"], log["zmp_measured_y_m"], "--", lw=0.8, label="measured ZMP")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    legend_outside(ax)
    ax.grid(alpha=0.3)
    return figure


def _margin_figure(log: pd.DataFrame) -> Figure:
    figure = Figure(figsize=(10, 3.5), layout="constrained")
    ax = figure.add_subplot(1, 1, 1)
    ax.plot(log["time_s"], 1000 * log["margin_commanded_m"], label="commanded ZMP")
    ax.plot(log["time_s"], 1000 * log["margin_measured_m"], "--", label="measured ZMP")
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("support margin [mm]")
    ax.legend(loc="best", fontsize=8)
    ax.grid(alpha=0.3)
    return figure


def _qp_time_figure(log: pd.DataFrame) -> Figure:
    figure = Figure(figsize=(6, 3.5), layout="constrained")
    ax = figure.add_subplot(1, 1, 1)
    times = 1e6 * log["qp_solve_time_s"].to_numpy()
    ax.hist(times, bins=np.linspace(0.0, np.percentile(times, 99.5), 60).tolist())
    median = float(np.median(times))
    ax.axvline(median, color="k", ls="--", label=f"median {median:.0f} us")
    ax.set_xlabel("QP solve time [us]")
    ax.set_ylabel("ticks")
    ax.legend(loc="best", fontsize=8)
    return figure
