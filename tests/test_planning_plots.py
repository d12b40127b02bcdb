"""Planning plots: the footprints they draw are the planned footsteps."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from zmpq.biped import Biped
from zmpq.footsteps import WalkParameters
from zmpq.pattern import robot_footsteps
from zmpq.planners.preview_planner import PreviewPlanner
from zmpq.plots.planning import (
    footprints,
    footprints_figure,
    plot_footprints,
    plot_zmp_and_com,
    zmp_and_com_figure,
)
from zmpq.walk_plan import WalkPlan


@pytest.fixture(scope="module")
def walk(talos: Biped) -> tuple[WalkPlan, object]:
    steps = robot_footsteps(talos, WalkParameters(steps=5, step_yaw=0.1))
    plan = PreviewPlanner().plan(steps, talos.com(talos.reference_configuration()), 0.01)
    return plan, steps


def test_footprints_are_the_initial_and_landing_footsteps(walk: tuple) -> None:
    plan, steps = walk
    drawn = sorted(
        (s.side, *np.round(s.position[:2], 6), round(s.yaw, 6)) for s in footprints(plan)
    )
    planned = [*steps.initial.values(), *steps.steps]
    expected = sorted({(s.side, *np.round(s.position[:2], 6), round(s.yaw, 6)) for s in planned})
    assert drawn == expected


def test_figures_have_the_curves(walk: tuple) -> None:
    plan, _ = walk
    figure = zmp_and_com_figure(plan)
    assert [len(ax.lines) for ax in figure.axes] == [3, 3]
    top = footprints_figure(plan, 0.2, 0.1)
    assert len(top.axes[0].patches) == 2 * len(footprints(plan))


def test_plots_are_written_as_png(walk: tuple, tmp_path: Path) -> None:
    plan, _ = walk
    for path in (
        plot_zmp_and_com(plan, tmp_path / "a" / "zmp.png"),
        plot_footprints(plan, tmp_path / "b.png", 0.2, 0.1),
    ):
        assert path.read_bytes()[:4] == b"\x89PNG"
    assert not list(tmp_path.rglob("*.tmp"))
